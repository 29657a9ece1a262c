//! The dweets the runtime carries, one file each, each with its JavaScript beside its Rust port.
//!
//! `default` is dwitter's sample; the others are the project's own, which together use every
//! feature of the 2D context (see `tests/canvas/dweets.rs` for which uses what).

use crate::registry::Entry;

pub mod blinds;
pub mod bubbles;
pub mod comb;
pub mod default;
pub mod glow;
pub mod photon;
pub mod porthole;
pub mod rain;
pub mod seismo;
pub mod squares;
pub mod star;
pub mod tangles;
pub mod tiles;
pub mod vortex;

/// The registry's entries, in `dweet list` order.
pub static ALL: &[Entry] = &[
    photon::ENTRY,
    default::ENTRY,
    vortex::ENTRY,
    seismo::ENTRY,
    star::ENTRY,
    squares::ENTRY,
    porthole::ENTRY,
    glow::ENTRY,
    tiles::ENTRY,
    comb::ENTRY,
    bubbles::ENTRY,
    blinds::ENTRY,
    rain::ENTRY,
    tangles::ENTRY,
];
