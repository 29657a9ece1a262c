//! `dweet verify NAME`: the dweet's JavaScript (kept in its file under `dweets/`) in the engine
//! against its Rust port, frame by frame (see [`dweet::verify`]).

use anyhow::Result;
use clap::Args as ClapArgs;
use std::process::ExitCode;

/// `dweet verify`.
#[derive(Debug, Clone, ClapArgs)]
pub struct VerifyArgs {
    /// The dweet (see `dweet list`).
    pub name: String,
    /// Frames to compare: numbers and ranges (0,1,30 or 0..=120). Default 0,1,30,60,120.
    #[arg(long, value_name = "LIST")]
    pub frames: Option<String>,
    /// The PSNR every compared frame needs, in dB.
    #[arg(long, value_name = "DB", default_value_t = 40.0)]
    pub min_psnr: f64,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `dweet verify`.
#[cfg(not(feature = "js"))]
pub fn run(_a: VerifyArgs) -> Result<ExitCode> {
    anyhow::bail!("this build cannot run JavaScript (built without the `js` feature); rebuild with `cargo build --features js`")
}

/// Runs `dweet verify`: prints the table (or JSON) and exits 1 if a frame fails.
#[cfg(feature = "js")]
pub fn run(a: VerifyArgs) -> Result<ExitCode> {
    use dweet::verify::{format_report, frames, verify, VerifyConfig};
    if !(a.min_psnr.is_finite() && a.min_psnr > 0.0) {
        anyhow::bail!(
            "--min-psnr must be a positive number of dB, not {}",
            a.min_psnr
        );
    }
    let cfg = VerifyConfig {
        name: a.name.clone(),
        frames: frames(a.frames.as_deref())?,
        min_psnr: a.min_psnr,
        settings: dweet::Settings::new(),
    };
    let r = verify(&cfg)?;
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        print!("{}", format_report(&r));
    }
    Ok(if r.passed() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
