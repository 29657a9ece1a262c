//! `dweet record NAME|--js FILE|--code '...' --seconds S --out FILE.gif|FILE.png`: an animated
//! GIF or APNG of a dweet ([`dweet::record`]), with a progress bar on stderr.

use super::args::{DweetFlags, JsFlags};
use anyhow::Result;
use clap::Args as ClapArgs;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// `dweet record`.
#[derive(Debug, Clone, ClapArgs)]
pub struct RecordArgs {
    /// The dweet to record (see `dweet list`); not with --js or --code.
    #[arg(required_unless_present_any = ["js", "code"], conflicts_with_all = ["js", "code"])]
    pub name: Option<String>,
    /// Seconds of the site's clock to record.
    #[arg(long, value_name = "S", default_value_t = 3.0)]
    pub seconds: f64,
    /// The file: .gif for an animated GIF, .png or .apng for an animated PNG. Its folder must exist.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Frames a second in the file (default: 60 for APNG, 50 for GIF; the dweet's clock stays 60 Hz).
    #[arg(long, value_name = "N")]
    pub fps: Option<u32>,
    /// Frame width in pixels (16 to 1920; 1920 is `dweet capture`'s full view). Height is 9/16 of it.
    #[arg(long, value_name = "PX", default_value_t = 640)]
    pub width: u32,
    /// Settings for the dweet.
    #[command(flatten)]
    pub dweet: DweetFlags,
    /// JavaScript to record instead of a registered dweet.
    #[command(flatten)]
    pub js: JsFlags,
}

/// Runs `dweet record`: prints the file's path when it is written.
pub fn run(a: RecordArgs) -> Result<ExitCode> {
    use dweet::record::{record_file, Format, RecordOptions};
    let format = Format::from_path(&a.out)?;
    let opts = RecordOptions {
        format,
        seconds: a.seconds,
        fps: a.fps,
        width: a.width,
    };
    opts.check()?;
    let (name, dweet) = match super::js::build(&a.js)? {
        Some(js) => js,
        None => {
            let name = a.name.clone().unwrap_or_default();
            let d = dweet::registry::build(&name, &a.dweet.settings())?;
            (name, d)
        }
    };
    let mut runner = dweet::Runner::new(dweet);
    let mut bar =
        super::progress::Progress::new(opts.frames().len() as u64, &format!("recording {name}"));
    let r = record_file(&mut runner, &opts, &a.out, |done, _| bar.set(done));
    bar.finish();
    let s = r?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "{} ({} frames, {}x{}, {} fps)",
        a.out.display(),
        s.frames,
        s.width,
        s.height,
        opts.fps()
    )?;
    Ok(ExitCode::SUCCESS)
}
