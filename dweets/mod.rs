//! The dweets the runtime carries, one file each, each with its JavaScript beside its Rust port.

use crate::registry::Entry;

pub mod default;
pub mod photon;

/// The registry's entries, in `dweet list` order.
pub static ALL: &[Entry] = &[photon::ENTRY, default::ENTRY];
