//! `dweet verify NAME`: the dweet's JavaScript (kept in its file under `dweets/`, or given with
//! `--js`/`--code`) in the engine against its Rust port, frame by frame (see [`dweet::verify`]).
//! This module owns the flags, the table and the exit code.

use super::args::JsFlags;
use anyhow::Result;
use clap::Args as ClapArgs;
use std::process::ExitCode;

/// `dweet verify`.
#[derive(Debug, Clone, ClapArgs)]
pub struct VerifyArgs {
    /// The dweet (see `dweet list`).
    pub name: String,
    /// Frames to compare: numbers and ranges (0,1,30 or 0..=120).
    #[arg(long, value_name = "LIST")]
    #[cfg_attr(feature = "js", arg(default_value = dweet::verify::DEFAULT_FRAMES))]
    pub frames: Option<String>,
    /// Pass frames at this PSNR in dB or more instead of requiring identical canvases (an
    /// opt-out for ports that knowingly round differently).
    #[arg(long, value_name = "DB")]
    pub min_psnr: Option<f64>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Compare the port against this JavaScript instead of the JS kept in its file.
    #[command(flatten)]
    pub js: JsFlags,
}

/// Runs `dweet verify`.
#[cfg(not(feature = "js"))]
pub fn run(_a: VerifyArgs) -> Result<ExitCode> {
    anyhow::bail!("this build cannot run JavaScript (built without the `js` feature); rebuild with `cargo build --features js`")
}

/// Runs `dweet verify`: prints the table (or JSON) and exits 1 if a frame fails.
#[cfg(feature = "js")]
pub fn run(a: VerifyArgs) -> Result<ExitCode> {
    use dweet::verify::{frames, verify, verify_dweet, VerifyConfig, VerifyOptions};
    use std::io::Write;
    if let Some(db) = a.min_psnr {
        if !(db.is_finite() && db > 0.0) {
            anyhow::bail!("--min-psnr must be a positive number of dB, not {db}");
        }
    }
    let frames = frames(a.frames.as_deref())?;
    let r = match super::js::source(&a.js)? {
        Some(src) => {
            let port = dweet::registry::build(&a.name, &dweet::Settings::new())?;
            let opts = VerifyOptions {
                frames,
                min_psnr: a.min_psnr,
                seed: a.js.seed.unwrap_or(0),
                ..VerifyOptions::default()
            };
            verify_dweet(&a.name, port, &src.code, &opts)?
        }
        None => verify(&VerifyConfig {
            name: a.name.clone(),
            frames,
            min_psnr: a.min_psnr,
            settings: dweet::Settings::new(),
        })?,
    };
    let mut out = std::io::stdout().lock();
    if a.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&r)?)?;
    } else {
        write!(out, "{}", format_report(&r))?;
    }
    out.flush()?;
    Ok(if r.passed() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The report as the table `dweet verify` prints.
#[cfg(feature = "js")]
pub fn format_report(r: &dweet::verify::VerifyReport) -> String {
    let rule = match r.min_psnr {
        None => "identical canvases required".to_string(),
        Some(db) => format!("threshold {db} dB"),
    };
    let mut s = format!(
        "{}: the Rust port against its JavaScript ({rule}; raw canvas, then the site's view)\n{:>7}  {:>9}  {:>8}  {:>9}  {:>9}  {:>9}  result\n",
        r.name, "frame", "PSNR dB", "max diff", "pixels", "site dB", "site px"
    );
    let db = |p: Option<f64>| p.map_or("identical".to_string(), |p| format!("{p:.2}"));
    for f in &r.frames {
        let psnr = if f.size_mismatch.is_some() {
            "size".to_string()
        } else {
            db(f.psnr)
        };
        let (site_db, site_px) = f.site.map_or(("-".into(), "-".into()), |v| {
            (db(v.psnr), v.differing_pixels.to_string())
        });
        let mut line = format!(
            "{:>7}  {:>9}  {:>8}  {:>9}  {:>9}  {:>9}  {}",
            f.frame,
            psnr,
            f.max_diff,
            f.differing_pixels,
            site_db,
            site_px,
            if f.pass { "ok" } else { "FAIL" }
        );
        if let Some(((aw, ah), (bw, bh))) = f.size_mismatch {
            line += &format!(" (port {aw}x{ah}, JavaScript {bw}x{bh})");
        }
        if let Some(m) = &f.map {
            line += &format!(
                " (map: {} cells in JavaScript, {} in the port, {} differ; {} landings)",
                m.js_cells, m.port_cells, m.differing, m.js_total
            );
        }
        if let Some(e) = &f.js_error {
            line += &format!(" (JavaScript threw: {e})");
        }
        s += &line;
        s.push('\n');
    }
    s += if r.passed() {
        "every frame passes\n"
    } else {
        "some frames fail\n"
    };
    s
}
