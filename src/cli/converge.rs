//! `dweet converge photon`: error against run time (see [`dweet::photon::converge`]). Builds or
//! loads the cached reference, runs the dweet headless, and prints a table (or `--json`), with
//! `--csv` and a log-log `--plot` of the error against seconds.

use crate::cli::plot::{Plot, Scale, Series};
use anyhow::{bail, Context as _, Result};
use clap::Args as ClapArgs;
use dweet::photon::converge::{self, ConvergeConfig, Report, Row};
use dweet::photon::reference::{self, RefKey, Reference};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The default reference size: 2^26 photons (about a minute to build on two cores, once).
pub const DEFAULT_REF_PHOTONS: u64 = 1 << 26;

/// `dweet converge`.
#[derive(Debug, Clone, ClapArgs)]
pub struct ConvergeArgs {
    /// The dweet to measure (only `photon` has an error to measure).
    pub name: String,
    /// Stop after this many wall seconds of `u(t)` calls.
    #[arg(long, value_name = "S")]
    pub seconds: f64,
    /// Photon model.
    #[arg(long, value_name = "MODEL", value_enum, default_value = "replay")]
    pub model: crate::cli::model_arg::ModelArg,
    /// Worker threads (default: all cores; at most 256). The rows' errors do not depend on it.
    #[arg(long, value_name = "N", default_value_t = 0, value_parser = crate::cli::args::threads)]
    pub threads: usize,
    /// Photons per u(t) call (the dweet's own is 8320, one per pixel).
    #[arg(long, value_name = "N", default_value_t = dweet::photon::DEFAULT_PHOTONS)]
    pub photons: u64,
    /// Scene scale in cells per unit.
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub scale: u32,
    /// Also stop once this many photons have been emitted.
    #[arg(long, value_name = "N")]
    pub max_photons: Option<u64>,
    /// Photons in the reference (two halves of independent randomness).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_REF_PHOTONS)]
    pub ref_photons: u64,
    /// Judge against this model's reference instead of the run's own (e.g. the dweet model
    /// against ideal, to measure its bias).
    #[arg(long, value_name = "MODEL", value_enum)]
    pub against: Option<crate::cli::model_arg::ModelArg>,
    /// Where references are cached (default: $DWEET_CACHE_DIR, $XDG_CACHE_HOME/dweet,
    /// ~/.cache/dweet, or target/dweet-cache).
    #[arg(long, value_name = "DIR")]
    pub cache_dir: Option<PathBuf>,
    /// Report when the error (reference noise removed) reaches this relative RMSE, or when
    /// the fit predicts it would.
    #[arg(long, value_name = "E")]
    pub target: Option<f64>,
    /// The run's seed (cube, ideal).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// Write the rows as CSV to this file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Draw the error against seconds, log-log, with the 1/√photons slope, as a PNG.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

impl ConvergeArgs {
    /// The run's settings and the reference's key, checked.
    pub fn config(&self) -> Result<(ConvergeConfig, RefKey)> {
        if self.name != "photon" {
            dweet::registry::find(&self.name)?;
            bail!(
                "dweet {:?} has no error to measure: only photon does",
                self.name
            );
        }
        if !(self.seconds.is_finite() && self.seconds >= 0.0) {
            bail!(
                "--seconds must be a number of seconds, not {}",
                self.seconds
            );
        }
        if !(1..=dweet::photon::MAX_PHOTONS).contains(&self.photons) {
            bail!(
                "--photons must be 1 to {} per call, not {}",
                dweet::photon::MAX_PHOTONS,
                self.photons
            );
        }
        if let Some(t) = self.target {
            if !(t.is_finite() && t > 0.0) {
                bail!("--target must be a positive relative RMSE such as 0.02, not {t}");
            }
        }
        if let Some(p) = &self.plot {
            let png = p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png"));
            if !png {
                bail!(
                    "--plot {}: the plot is a PNG; name it FILE.png",
                    p.display()
                );
            }
            check_writable(p).context("--plot")?;
        }
        if let Some(p) = &self.csv {
            check_writable(p).context("--csv")?;
        }
        let model = self.model.0;
        let against = self.against.map_or(model, |m| m.0);
        let cfg = ConvergeConfig {
            model,
            scale: self.scale,
            per_call: self.photons,
            threads: self.threads,
            seconds: self.seconds,
            max_photons: self.max_photons,
            seed: self.seed,
        };
        // Check the scale (and the rest) the way the dweet does.
        dweet::photon::Config::from_settings(
            &dweet::Settings::new()
                .with("scale", self.scale)
                .with("photons", self.photons),
        )
        .map_err(|e| anyhow::anyhow!("{}", crate::cli::with_flags(&e)))?;
        let key = RefKey::new(against, self.scale, self.photons, self.ref_photons)?;
        Ok((cfg, key))
    }
}

/// Checks, before a long run, that a file can be written at `p`: its directory exists and `p`
/// is not a directory.
pub fn check_writable(p: &Path) -> Result<()> {
    if p.is_dir() {
        bail!("{} is a directory", p.display());
    }
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        bail!(
            "{}: the directory {} does not exist",
            p.display(),
            dir.display()
        );
    }
    let md = std::fs::metadata(dir).with_context(|| format!("reading {}", dir.display()))?;
    if md.permissions().readonly() {
        bail!(
            "{}: the directory {} is read-only",
            p.display(),
            dir.display()
        );
    }
    Ok(())
}

/// Runs `dweet converge`.
pub fn run(a: ConvergeArgs) -> Result<ExitCode> {
    let (cfg, key) = a.config()?;
    let dir = a.cache_dir.clone().unwrap_or_else(cache_dir);
    let started = std::time::Instant::now();
    let mut bar = crate::cli::progress::Progress::new(
        2 * key.calls_per_half(),
        &format!(
            "building the {} reference ({} photons)",
            key.model,
            dweet::photon::si(key.photons as f64)
        ),
    );
    let r = reference::load_or_build(key, &dir, cfg.threads, |done, _| bar.set(done))?;
    bar.finish();
    let ref_secs = started.elapsed().as_secs_f64();
    let mut out = std::io::stdout().lock();
    if !a.json {
        write_reference(&mut out, &r, ref_secs)?;
        writeln!(out, "{}", HEADER)?;
    }
    let mut print_err = None;
    let len = (cfg.seconds * 1000.0).ceil().max(1.0) as u64;
    let mut progress = crate::cli::progress::Progress::new(len, "converge photon (ms)");
    let report = converge::run(&cfg, &r, a.target, |row| {
        progress.set(((row.seconds * 1000.0) as u64).min(len));
        if !a.json {
            if let Err(e) = writeln!(out, "{}", table_line(row)) {
                print_err.get_or_insert(e);
            }
        }
    })?;
    progress.finish();
    if let Some(e) = print_err {
        return Err(e.into());
    }
    if a.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&report)?)?;
    } else {
        write_summary(&mut out, &report)?;
    }
    if let Some(p) = &a.csv {
        let mut f = Vec::new();
        write_csv(&mut f, &report)?;
        std::fs::write(p, f).with_context(|| format!("writing {}", p.display()))?;
    }
    if let Some(p) = &a.plot {
        plot(&report, p).with_context(|| format!("drawing {}", p.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The table's column heads.
pub const HEADER: &str =
    "  seconds   frames     photons        steps  rel_rmse       net  psnr_db  estimate  est/net  fit";

/// One row of the table.
pub fn table_line(r: &Row) -> String {
    format!(
        "{:9.3} {:8} {:11} {:12} {:9.5} {:9.5} {:8.2} {:9.5} {:8.3}  {}",
        r.seconds,
        r.frames,
        r.photons,
        r.steps,
        r.rel_rmse,
        r.rel_rmse_net,
        r.psnr,
        r.estimate,
        r.estimate / r.rel_rmse_net,
        if r.fitted { "*" } else { "" }
    )
}

fn write_reference(out: &mut impl Write, r: &Reference, secs: f64) -> std::io::Result<()> {
    writeln!(
        out,
        "reference: model {}, scale {}, {} photons per call, {} photons in two halves ({} in {:.1} s)",
        r.key.model,
        r.key.scale,
        r.key.per_call,
        r.photons(),
        if r.loaded { "loaded" } else { "built" },
        secs
    )?;
    if let Some(p) = &r.path {
        writeln!(out, "  cached at {}", p.display())?;
    }
    writeln!(
        out,
        "  its own noise (from its halves): rel RMSE {:.5}; half against half {:.5} (twice that if independent)",
        r.noise(),
        r.halves_rel_rmse()
    )
}

/// The lines after the table: the fit, the reference's share, the target.
pub fn write_summary(out: &mut impl Write, rep: &Report) -> std::io::Result<()> {
    let fitted: Vec<&Row> = rep.rows.iter().filter(|r| r.fitted).collect();
    writeln!(
        out,
        "fitted slope of ln(net rel RMSE) on ln(photons): {:.4} over {} rows marked * (reference noise {:.5} at most {:.0}% of their error); 1/sqrt(photons) is -0.5",
        rep.slope,
        fitted.len(),
        rep.ref_noise,
        100.0 * converge::MAX_REF_SHARE
    )?;
    let mut ratios: Vec<f64> = rep
        .rows
        .iter()
        .map(|r| r.estimate / r.rel_rmse_net)
        .filter(|v| v.is_finite())
        .collect();
    ratios.sort_by(f64::total_cmp);
    if !ratios.is_empty() {
        writeln!(
            out,
            "window estimate / net error: median {:.3} (range {:.3} to {:.3}) over {} rows",
            ratios[ratios.len() / 2],
            ratios[0],
            ratios[ratios.len() - 1],
            ratios.len()
        )?;
    }
    writeln!(
        out,
        "{} photons per second over the run",
        dweet::photon::si(rep.photons_per_second)
    )?;
    if let Some(last) = rep.rows.last() {
        writeln!(
            out,
            "last row: brightness {:.4} of the reference's; error with the brightness divided out {:.5}",
            last.brightness, last.rel_rmse_shape
        )?;
    }
    if let Some(t) = &rep.target {
        match (t.reached_seconds, t.reached_photons) {
            (Some(s), Some(p)) => writeln!(
                out,
                "target rel RMSE {}: reached at {s:.3} s, {p} photons",
                t.rel_rmse
            )?,
            _ => writeln!(
                out,
                "target rel RMSE {}: not reached in the run",
                t.rel_rmse
            )?,
        }
        writeln!(
            out,
            "  the fit predicts {:.4e} photons, {:.3} s at this rate",
            t.predicted_photons, t.predicted_seconds
        )?;
    }
    Ok(())
}

/// The rows as CSV.
pub fn write_csv(out: &mut impl Write, rep: &Report) -> std::io::Result<()> {
    writeln!(
        out,
        "seconds,frames,photons,steps,rel_rmse,rel_rmse_net,psnr,estimate,fitted,brightness,rel_rmse_shape"
    )?;
    for r in &rep.rows {
        writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r.seconds,
            r.frames,
            r.photons,
            r.steps,
            r.rel_rmse,
            r.rel_rmse_net,
            r.psnr,
            r.estimate,
            r.fitted,
            r.brightness,
            r.rel_rmse_shape
        )?;
    }
    Ok(())
}

/// The plot: measured error (and the window's estimate) against seconds, log-log, with the
/// 1/√photons line through the first fitted row and the reference's own noise level.
pub fn plot(rep: &Report, path: &Path) -> Result<()> {
    let pts = |f: &dyn Fn(&Row) -> f64| -> Vec<(f64, f64)> {
        rep.rows.iter().map(|r| (r.seconds, f(r))).collect()
    };
    let mut series = vec![Series {
        label: "relative RMSE against the reference".into(),
        points: pts(&|r| r.rel_rmse),
        color: (20, 60, 200),
        markers: true,
    }];
    if let Some(a) = rep.rows.iter().find(|r| r.fitted) {
        series.push(Series {
            label: "1/sqrt(photons)".into(),
            points: pts(&|r| a.rel_rmse_net * (a.photons as f64 / r.photons as f64).sqrt()),
            color: (200, 30, 30),
            markers: false,
        });
    }
    series.push(Series {
        label: "window estimate (half split)".into(),
        points: pts(&|r| r.estimate),
        color: (30, 150, 60),
        markers: true,
    });
    series.push(Series {
        label: "reference's own noise".into(),
        points: pts(&|_| rep.ref_noise),
        color: (130, 130, 130),
        markers: false,
    });
    let against = if rep.reference_model != rep.model {
        format!(" against {}", rep.reference_model)
    } else {
        String::new()
    };
    Plot {
        title: format!(
            "photon, model {}{against}: slope {:.3} (scale {}, {} photons/call)",
            rep.model, rep.slope, rep.scale, rep.per_call
        ),
        x_label: "wall seconds".into(),
        y_label: "relative RMSE of irradiance".into(),
        scale: Scale::LogLog,
        series,
    }
    .write_png(path, 900, 600)
}

/// The cache directory: `$DWEET_CACHE_DIR`, `$XDG_CACHE_HOME/dweet`, `$HOME/.cache/dweet`, or
/// `target/dweet-cache`, the first that is set.
fn cache_dir() -> PathBuf {
    let var = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    if let Some(d) = var("DWEET_CACHE_DIR") {
        return d;
    }
    if let Some(d) = var("XDG_CACHE_HOME") {
        return d.join("dweet");
    }
    if let Some(h) = var("HOME") {
        return h.join(".cache").join("dweet");
    }
    PathBuf::from("target").join("dweet-cache")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::args::{Args, Command};
    use clap::Parser;
    use dweet::photon::models::ModelKind;

    fn parse(v: &[&str]) -> Result<ConvergeArgs, clap::Error> {
        let mut all = vec!["dweet", "converge"];
        all.extend_from_slice(v);
        Args::try_parse_from(all).map(|a| match a.command {
            Some(Command::Converge(b)) => b,
            other => panic!("converge expected, got {other:?}"),
        })
    }

    #[test]
    fn flags_and_checks() {
        let a = parse(&[
            "photon",
            "--seconds",
            "2",
            "--model",
            "ideal",
            "--threads",
            "2",
            "--against",
            "cube",
            "--ref-photons",
            "1000",
            "--photons",
            "300",
        ])
        .unwrap();
        let (c, k) = a.config().unwrap();
        assert_eq!((c.model, c.threads, c.seconds), (ModelKind::Ideal, 2, 2.0));
        assert_eq!(
            (k.model, k.photons, k.per_call),
            (ModelKind::Cube, 1200, 300)
        );
        assert!(parse(&["photon"]).is_err()); // --seconds is required
        for (args, needle) in [
            (&["default", "--seconds", "1"][..], "only photon"),
            (&["nope", "--seconds", "1"][..], "nope"),
            (&["photon", "--seconds=-1"][..], "--seconds"),
            (&["photon", "--seconds", "1", "--scale", "0"][..], "--scale"),
            (
                &["photon", "--seconds", "1", "--photons", "0"][..],
                "--photons",
            ),
            (
                &["photon", "--seconds", "1", "--target", "0"][..],
                "--target",
            ),
        ] {
            assert!(parse(&["photon", "--seconds", "1", "--model", "x"]).is_err());
            let e = parse(args).unwrap().config().unwrap_err();
            assert!(format!("{e:#}").contains(needle), "{args:?}: {e:#}");
        }
    }
}
