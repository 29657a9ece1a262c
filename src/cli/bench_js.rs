//! `dweet bench --js FILE | --code CODE`: a dweet's JavaScript timed headless, with the frame's
//! split into interpreter, bindings and raster ([`dweet::js::bench`]). Prints a table, or
//! `--json` with every figure.

use super::bench::BenchArgs;
use anyhow::Result;
use std::process::ExitCode;

/// Runs `dweet bench` for the JavaScript the flags give.
#[cfg(feature = "js")]
pub fn run(a: &BenchArgs) -> Result<ExitCode> {
    use std::io::Write;
    let src = crate::cli::js::source(&a.js)?.ok_or_else(|| anyhow::anyhow!("no JavaScript"))?;
    let seconds = a.seconds.unwrap_or(3.0);
    if !(seconds > 0.0 && seconds.is_finite()) {
        anyhow::bail!("--seconds must be a number of seconds above 0, not {seconds}");
    }
    let frames = a.frames.unwrap_or(600);
    if frames == 0 {
        anyhow::bail!("--frames must be at least 1");
    }
    let cfg = dweet::js::bench::JsBenchConfig {
        frames: frames as u64,
        seconds,
        opts: dweet::js::JsOptions {
            seed: a.js.seed.unwrap_or(0),
            memory: a.js.memory.unwrap_or(dweet::budget::DEFAULT_MEMORY),
            ..Default::default()
        },
    };
    let r = dweet::js::bench::run(&src.code, &cfg)?;
    let mut out = std::io::stdout().lock();
    if a.json {
        let mut v = serde_json::to_value(&r)?;
        v["name"] = src.name.clone().into();
        v["load_average"] = dweet::photon::bench::load_average().into();
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
    } else {
        write_table(&mut out, &src.name, &r)?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Without the `js` feature: a one-line error.
#[cfg(not(feature = "js"))]
pub fn run(_a: &BenchArgs) -> Result<ExitCode> {
    anyhow::bail!("this build cannot run JavaScript (built without the `js` feature); rebuild with `cargo build --features js`")
}

/// The table `dweet bench --js` prints.
#[cfg(feature = "js")]
pub fn write_table(
    out: &mut impl std::io::Write,
    name: &str,
    r: &dweet::js::bench::JsBenchResult,
) -> std::io::Result<()> {
    let s = &r.split;
    writeln!(
        out,
        "{name}: {} frames  median {:.3} ms  p95 {:.3} ms  mean {:.3} ms  {:.1} u calls/s  {:.0}% of frames within 16.7 ms",
        r.frames,
        r.ms_median,
        r.ms_p95,
        r.ms_mean,
        r.calls_per_second,
        r.share_60fps * 100.0
    )?;
    writeln!(
        out,
        "split (mean frame, {} frames profiled): interpreter {:.3} ms ({:.0}%)  bindings {:.3} ms ({:.0}%)  raster {:.3} ms ({:.0}%)",
        r.split_frames,
        s.interpreter_ms,
        s.interpreter_share * 100.0,
        s.bindings_ms,
        s.bindings_share * 100.0,
        s.raster_ms,
        s.raster_share * 100.0
    )?;
    writeln!(
        out,
        "native calls per frame: {:.0} methods, {:.0} setters, {:.0} Math  (per call: {:.0} ns, {:.0} ns, {:.0} ns)",
        s.method_calls,
        s.setter_calls,
        s.math_calls,
        r.calibration.method_ns,
        r.calibration.setter_ns,
        r.calibration.math_ns
    )?;
    if r.timed_out {
        writeln!(out, "timed out: {}", dweet::js::TIMED_OUT)?;
    }
    if let Some(e) = &r.first_error {
        writeln!(out, "{} frames threw; the first: {e}", r.error_frames)?;
    }
    Ok(())
}
