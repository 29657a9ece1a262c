//! The live window host (winit + softbuffer). Placeholder until the host lands.

use crate::settings::Settings;

/// How to run a dweet in a window.
#[derive(Debug, Clone)]
pub struct WindowOptions {
    /// The dweet's registry name.
    pub name: String,
    /// Settings for the dweet.
    pub settings: Settings,
    /// Quit after this many shown frames.
    pub frames: Option<u64>,
    /// Start paused.
    pub paused: bool,
}

/// Runs a dweet in a window until it is closed.
pub fn run(opts: WindowOptions) -> anyhow::Result<()> {
    let _ = crate::registry::find(&opts.name)?;
    anyhow::bail!("the window host is not built yet")
}
