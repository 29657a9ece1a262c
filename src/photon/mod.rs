//! The photon-mapping dweet, ported: photons forward-traced from a light by random marching,
//! counted into a map of unit cells, and read back through a camera.
//!
//! The parts, top-down:
//! - [`PhotonDweet`] (`photon_dweet.rs`): the [`Dweet`]; [`Config`] (`config.rs`): its settings;
//! - [`scene`]: the room, block, light and camera, and the dweet's bitwise solid test;
//! - [`march`]: the kernel, one photon's flight with rattles and absorption;
//! - [`models`]: how a step is chosen ([`ModelKind`] lists them);
//! - `batches.rs`: how photons are cut into tasks for the thread pool ([`BATCH`] a task);
//! - [`crate::jsmath`]: V8's `Math.sin`, bit for bit, for the replay's PRNG;
//! - [`map`]: the counts of every cell, in a dense grid or a hash map; [`VisibleMap`]
//!   (`visible.rs`): the counts of only the cells the camera reads, the default for every
//!   model but the JavaScript-exact replay;
//! - [`CameraTable`] (`camera.rs`): the pixel → cell table, marched once;
//! - [`tone`]: count → grey → ink;
//! - [`brdf`]: the instrument that measures what a flat surface does with photons;
//! - [`error`], [`reference`](mod@reference), [`converge`]: how good an image is against a
//!   cached reference after a given run time, and the cheap estimate the window title shows;
//!   [`feedback`]: what the feedback PRNG's clock does to the image;
//! - [`bench`](mod@bench): the speed measurements of `dweet bench photon`; [`si`]
//!   (`format.rs`): numbers for people.
//!
//! The public namespaces are the instruments and the kernels that tests, benches and the CLI
//! drive directly; the dweet's own plumbing (camera, visible map, batches, config, format) is
//! private behind the `pub use` list below.
//!
//! Headless runs give the same pixels for any thread count: the parallel models seed each
//! photon from its index (or deal photons to a fixed set of chains), and counts are integers
//! added in any order.

mod batches;
pub mod bench;
pub mod brdf;
mod camera;
mod config;
pub mod converge;
pub mod error;
pub mod feedback;
mod format;
pub mod map;
pub mod march;
pub mod models;
mod photon_dweet;
pub mod reference;
pub mod scene;
pub mod tone;
mod visible;

pub use batches::BATCH;
pub use camera::{CameraTable, MAX_RAY_STEPS};
pub use config::{
    scale_for_width, Config, MapChoice, SettingError, DEFAULT_PHOTONS, LIVE_DEFAULTS, MAX_PHOTONS,
};
pub use format::si;
pub use models::ModelKind;
pub use photon_dweet::PhotonDweet;
pub use visible::{VisibleMap, NO_SLOT};

use crate::program::Dweet;
use crate::settings::Settings;
use anyhow::Result;

/// Builds the dweet for the registry. Why its map is what it is, when that is worth saying,
/// comes back from [`Dweet::take_notes`] for the host to show.
pub fn build(settings: &Settings) -> Result<Box<dyn Dweet>> {
    Ok(Box::new(PhotonDweet::new(Config::from_settings(
        settings,
    )?)?))
}
