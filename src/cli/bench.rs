//! `dweet bench photon`: the photon dweet's speed on this machine (see [`dweet::photon::bench`]);
//! `dweet bench --js FILE | --code CODE`: a dweet's JavaScript, headless (see
//! [`dweet::js::bench`](../../dweet/js/bench/index.html)). Prints a short table, or `--json`
//! with every figure.

use anyhow::{bail, Result};
use clap::Args as ClapArgs;
use dweet::photon::bench::{self, BenchConfig, BenchResult};
use std::io::Write;
use std::process::ExitCode;

/// `dweet bench`.
#[derive(Debug, Clone, ClapArgs)]
pub struct BenchArgs {
    /// What to measure: `photon`, or nothing with --js/--code.
    #[arg(required_unless_present_any = ["js", "code"], conflicts_with_all = ["js", "code"])]
    pub name: Option<String>,
    /// Seconds of tracing, over all repeats (photon; default 3); with --js/--code, the most
    /// seconds each pass runs (default 3).
    #[arg(long, value_name = "S")]
    pub seconds: Option<f64>,
    /// Photon model.
    #[arg(long, value_name = "MODEL", value_enum, default_value = "fast")]
    pub model: crate::cli::model_arg::ModelArg,
    /// Worker threads (default: all cores; at most 256; the replay model is sequential).
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = crate::cli::args::threads)]
    pub threads: usize,
    /// Scene scale in cells per unit (15: a 1920-wide canvas).
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub scale: u32,
    /// Repeats of each measurement; the figures are medians.
    #[arg(long, value_name = "N", default_value_t = 5)]
    pub repeats: u32,
    /// Headless frames (u(t) calls from frame 0) timed (photon: for frame_ms, default 30;
    /// --js/--code: the most frames each pass runs, default 600).
    #[arg(long, value_name = "N")]
    pub frames: Option<u32>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// A dweet's JavaScript to measure instead of the photon dweet.
    #[command(flatten)]
    pub js: crate::cli::args::JsFlags,
}

impl BenchArgs {
    /// The measurement's settings, checked.
    pub fn config(&self) -> Result<BenchConfig> {
        if self.name.as_deref() != Some("photon") {
            bail!(
                "dweet bench measures the photon dweet (`dweet bench photon`) or JavaScript \
                 (`dweet bench --js FILE` or `--code CODE`), not {:?}",
                self.name.as_deref().unwrap_or("")
            );
        }
        // The scale checked as the dweet checks it, with its whole message.
        dweet::photon::Config::from_settings(&dweet::Settings::new().with("scale", self.scale))?;
        Ok(BenchConfig {
            model: self.model.0,
            seconds: self.seconds.unwrap_or(3.0),
            threads: self.threads,
            scale: self.scale,
            repeats: self.repeats,
            frames: self.frames.unwrap_or(30),
            scalar: crate::cli::args::fast_scalar_from_env(),
        })
    }
}

/// Runs `dweet bench`.
pub fn run(a: BenchArgs) -> Result<ExitCode> {
    if a.js.given() {
        return crate::cli::bench_js::run(&a);
    }
    let cfg = a.config()?;
    let r = with_progress(cfg.seconds, || bench::run(&cfg))?;
    let mut out = std::io::stdout().lock();
    if a.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&r)?)?;
    } else {
        write_table(&mut out, &r)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Runs `f` with a progress bar on stderr that follows the wall clock against the `seconds`
/// of tracing asked for (shown after a second, on a terminal only: [`crate::progress`]).
pub fn with_progress<R>(seconds: f64, f: impl FnOnce() -> R) -> R {
    use std::sync::atomic::{AtomicBool, Ordering};
    use std::sync::Arc;
    let done = Arc::new(AtomicBool::new(false));
    let ticker = {
        let done = done.clone();
        let len = (seconds * 1000.0).ceil().max(1.0) as u64;
        std::thread::spawn(move || {
            let started = std::time::Instant::now();
            let mut p = crate::cli::progress::Progress::new(len, "bench photon (ms of tracing)");
            while !done.load(Ordering::Relaxed) {
                p.set((started.elapsed().as_millis() as u64).min(len));
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
            p.finish();
        })
    };
    let r = f();
    done.store(true, Ordering::Relaxed);
    let _ = ticker.join();
    r
}

/// The table `dweet bench photon` prints.
pub fn write_table(out: &mut impl Write, r: &BenchResult) -> std::io::Result<()> {
    use dweet::photon::si;
    writeln!(
        out,
        "model {}  kernel {}  threads {}  scale {}  medians of {} repeats  ({})",
        r.model,
        r.kernel,
        r.threads,
        r.scale,
        r.repeats,
        r.target_features.join(" ")
    )?;
    writeln!(
        out,
        "march steps/s {}  photons/s {}  steps/photon {:.1}",
        si(r.steps_per_second),
        si(r.photons_per_second),
        r.steps_per_photon
    )?;
    if let Some(c) = r.steps_per_cpu_second {
        writeln!(
            out,
            "march steps per CPU second {}  (load average {:.2})",
            si(c),
            r.load_average.unwrap_or(f64::NAN)
        )?;
    }
    writeln!(
        out,
        "headless frame {:.2} ms (median of frames 0..{}, default photons)",
        r.frame_ms, r.frames
    )?;
    writeln!(
        out,
        "display {:.2} ms/frame (pixel pass {:.2} ms + 1920x1080 display pass){}",
        r.display_ms,
        r.pixels_ms,
        r.display_cpu_ms
            .map(|c| format!(", {c:.2} CPU ms"))
            .unwrap_or_default()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::args::{Args, Command};
    use clap::Parser;
    use dweet::photon::models::ModelKind;

    fn parse(v: &[&str]) -> Result<BenchArgs, clap::Error> {
        let mut all = vec!["dweet", "bench"];
        all.extend_from_slice(v);
        Args::try_parse_from(all).map(|a| match a.command {
            Some(Command::Bench(b)) => b,
            other => panic!("bench expected, got {other:?}"),
        })
    }

    #[test]
    fn flags_and_checks() {
        let c = parse(&[
            "photon",
            "--seconds",
            "0.5",
            "--model",
            "cube",
            "--threads",
            "2",
            "--json",
        ])
        .unwrap();
        assert!(c.json);
        let c = c.config().unwrap();
        assert_eq!(
            (c.model, c.seconds, c.threads, c.scale),
            (ModelKind::Cube, 0.5, 2, 1)
        );
        assert_eq!(
            parse(&["photon"]).unwrap().config().unwrap().model,
            ModelKind::Fast
        );
        let e = parse(&["default"]).unwrap().config().unwrap_err();
        assert!(e.to_string().contains("photon"), "{e}");
        assert!(parse(&["photon", "--model", "x"]).is_err());
        let c = parse(&["photon", "--model", "dweet"])
            .unwrap()
            .config()
            .unwrap();
        assert_eq!(c.model, ModelKind::Replay, "the old name is an alias");
        assert!(parse(&[]).is_err());
    }
}
