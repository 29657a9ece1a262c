//! `dweet brdf`: fires photons at one flat surface and reports what the model does with them
//! (see [`dweet::photon::brdf`]). Prints a table, or `--json`, and with `--plot` draws the
//! reflected distribution against Lambert's cosine law.

use anyhow::{Context as _, Result};
use clap::Args as ClapArgs;
use dweet::photon::brdf::{self, BrdfConfig, BrdfResult};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `dweet brdf`.
#[derive(Debug, Clone, ClapArgs)]
pub struct BrdfArgs {
    /// Photon model.
    #[arg(long, value_name = "MODEL", value_enum, default_value = "ideal")]
    pub model: crate::cli::model_arg::ModelArg,
    /// Incidence ωi in degrees from the normal (0 to 89.9).
    #[arg(long, value_name = "DEG", default_value_t = 0.0)]
    pub incidence: f64,
    /// Consecutive landings inside the surface before a photon is absorbed (the dweet's is 1).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub rattles: u32,
    /// Photons to fire.
    #[arg(long, value_name = "N", default_value_t = 1_000_000)]
    pub photons: u64,
    /// The surface's normal axis: x, y (the floor) or z (the back wall). The dweet model's
    /// XY cycling makes the three differ.
    #[arg(long, value_name = "AXIS", default_value = "y")]
    pub normal: String,
    /// Seed of the instrument's PRNG.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// Print the numbers as JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also draw the ωr distribution (bars) against Lambert's law (line), and the escape
    /// probability against min(1, cos ωr / cos ωi), as a PNG.
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

impl BrdfArgs {
    /// The instrument's settings, checked.
    pub fn config(&self) -> Result<BrdfConfig> {
        let normal = match self.normal.as_str() {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            other => anyhow::bail!("--normal must be x, y or z, not {other:?}"),
        };
        if self.photons > 1_000_000_000 {
            anyhow::bail!("--photons must be at most 1e9");
        }
        if self.rattles > 1000 {
            anyhow::bail!("--rattles must be at most 1000");
        }
        Ok(BrdfConfig {
            model: self.model.0,
            incidence_deg: self.incidence,
            rattles: self.rattles,
            photons: self.photons,
            normal,
            seed: self.seed,
        })
    }
}

/// Runs `dweet brdf`.
pub fn run(a: BrdfArgs) -> Result<ExitCode> {
    let r = brdf::measure(&a.config()?)?;
    let mut out = std::io::stdout().lock();
    if a.json {
        writeln!(out, "{}", serde_json::to_string_pretty(&r)?)?;
    } else {
        write_table(&mut out, &r)?;
    }
    if let Some(p) = &a.plot {
        plot(&r, p).with_context(|| format!("drawing {}", p.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The table `dweet brdf` prints.
pub fn write_table(out: &mut impl Write, r: &BrdfResult) -> std::io::Result<()> {
    writeln!(
        out,
        "model {}  ωi {}°  rattles {}  normal {}  photons {}",
        r.model, r.incidence_deg, r.rattles, r.normal, r.photons
    )?;
    writeln!(
        out,
        "reflected {:.4}  absorbed {:.4}  capped {}  mean landings {:.3}",
        r.reflectance, r.absorbed_fraction, r.capped, r.mean_rattles
    )?;
    writeln!(
        out,
        "P(ωr<30°) {:.4} (Lambert 0.25)  P(ωr<60°) {:.4} (Lambert 0.75)  KS to Lambert {:.4}  near corners {:.4} (Lambert {:.4})",
        r.p_below_30, r.p_below_60, r.ks_lambert, r.corner_fraction, brdf::LAMBERT_CORNER_FRACTION
    )?;
    writeln!(
        out,
        "\nωr       reflected  Lambert   | first-landing escape  predicted"
    )?;
    let refl = r.reflected.max(1) as f64;
    for d in 0..9 {
        let share: u64 = r.omega_r_hist[d * 10..d * 10 + 10].iter().sum();
        let (a, b) = ((d * 10) as f64, (d * 10 + 10) as f64);
        let lambert = b.to_radians().sin().powi(2) - a.to_radians().sin().powi(2);
        let e = &r.escape[2 * d..2 * d + 2];
        let (att, esc): (u64, u64) = (e[0].attempts + e[1].attempts, e[0].escapes + e[1].escapes);
        let pred = (e[0].predicted + e[1].predicted) / 2.0;
        writeln!(
            out,
            "{:2}-{:2}°   {:.4}     {:.4}    | {:.4}                {:.4}",
            d * 10,
            d * 10 + 10,
            share as f64 / refl,
            lambert,
            esc as f64 / att.max(1) as f64,
            pred
        )?;
    }
    writeln!(
        out,
        "\nreflected fraction against cos ωr (Lambert: proportional to cos ωr)"
    )?;
    for (k, n) in r.cos_hist.iter().enumerate().step_by(2) {
        let n = n + r.cos_hist[k + 1];
        let c = (k as f64 + 1.0) / 20.0;
        writeln!(
            out,
            "cos {:.1}-{:.1}  {:.4}  (Lambert {:.4})",
            k as f64 / 20.0,
            (k + 2) as f64 / 20.0,
            n as f64 / refl,
            2.0 * c * 0.1
        )?;
    }
    Ok(())
}

/// Draws the plot: left, reflected density over ωr (grey bars) and Lambert's sin 2ωr (red);
/// right, the first landing's escape probability (grey bars) and min(1, cos ωr/cos ωi) (red).
/// Axes run 0..90° across and 0..2 (left) or 0..1 (right) up; there is no text.
pub fn plot(r: &BrdfResult, path: &Path) -> Result<()> {
    use plotters::prelude::*;
    let (w, h) = (960u32, 400u32);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(w / 2);
    let refl = r.reflected.max(1) as f64;
    // Density per radian: count / reflected / (1° in radians).
    let bars: Vec<f64> = r
        .omega_r_hist
        .iter()
        .map(|&n| n as f64 / refl / 1f64.to_radians())
        .collect();
    panel(&left, &bars, 2.0, |deg| (2.0 * deg.to_radians()).sin())?;
    let wi = r.incidence_deg.to_radians();
    let esc: Vec<f64> = r.escape.iter().map(|e| e.probability).collect();
    panel(&right, &esc, 1.0, |deg| {
        (deg.to_radians().cos() / wi.cos()).min(1.0)
    })?;
    root.present()?;
    Ok(())
}

fn panel<DB: plotters::prelude::DrawingBackend>(
    area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    bars: &[f64],
    ymax: f64,
    curve: impl Fn(f64) -> f64,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    use plotters::prelude::*;
    let (w, h) = area.dim_in_pixel();
    let (x0, y0, x1, y1) = (30i32, 20i32, w as i32 - 20, h as i32 - 30);
    let px = |deg: f64| x0 + ((x1 - x0) as f64 * deg / 90.0) as i32;
    let py = |v: f64| y1 - ((y1 - y0) as f64 * (v / ymax).clamp(0.0, 1.0)) as i32;
    let bw = 90.0 / bars.len() as f64;
    for (i, &v) in bars.iter().enumerate() {
        let (a, b) = (i as f64 * bw, (i + 1) as f64 * bw);
        area.draw(&Rectangle::new(
            [(px(a), py(v)), (px(b) - 1, y1)],
            RGBColor(170, 170, 170).filled(),
        ))
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    }
    let axes = vec![(x0, y0), (x0, y1), (x1, y1)];
    area.draw(&PathElement::new(axes, BLACK.stroke_width(2)))
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    for t in 1..=3 {
        let x = px(t as f64 * 30.0);
        area.draw(&PathElement::new(vec![(x, y1), (x, y1 + 6)], BLACK))
            .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    }
    let pts: Vec<(i32, i32)> = (0..=180)
        .map(|k| k as f64 * 0.5)
        .map(|d| (px(d), py(curve(d))))
        .collect();
    area.draw(&PathElement::new(pts, RED.stroke_width(2)))
        .map_err(|e| anyhow::anyhow!("{e:?}"))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cli::args::{Args, Command};
    use clap::Parser;
    use dweet::photon::models::ModelKind;

    fn parse(v: &[&str]) -> Result<BrdfArgs, clap::Error> {
        let mut all = vec!["dweet", "brdf"];
        all.extend_from_slice(v);
        Args::try_parse_from(all).map(|a| match a.command {
            Some(Command::Brdf(b)) => b,
            other => panic!("brdf expected, got {other:?}"),
        })
    }

    #[test]
    fn flags_and_checks() {
        let a = parse(&[
            "--model",
            "cube",
            "--incidence",
            "30",
            "--rattles",
            "2",
            "--photons",
            "5000",
            "--normal",
            "z",
            "--json",
        ])
        .unwrap();
        let c = a.config().unwrap();
        assert_eq!(
            (c.model, c.incidence_deg, c.rattles, c.photons, c.normal),
            (ModelKind::Cube, 30.0, 2, 5000, 2)
        );
        assert!(a.json && a.plot.is_none());
        let d = parse(&[]).unwrap().config().unwrap();
        assert_eq!(
            (d.model, d.rattles, d.photons, d.normal),
            (ModelKind::Ideal, 1, 1_000_000, 1)
        );
        assert!(parse(&["--normal", "w"])
            .unwrap()
            .config()
            .unwrap_err()
            .to_string()
            .contains("--normal"));
        assert!(parse(&["--model", "x"]).is_err());
        assert!(parse(&["--photons", "-3"]).is_err());
        let mut c = parse(&["--incidence", "95"]).unwrap().config().unwrap();
        assert!(brdf::measure(&c)
            .unwrap_err()
            .to_string()
            .contains("--incidence"));
        c.incidence_deg = 10.0;
        c.photons = 2000;
        let r = brdf::measure(&c).unwrap();
        let j = serde_json::to_value(&r).unwrap();
        for k in [
            "model",
            "incidence_deg",
            "rattles",
            "photons",
            "absorbed_fraction",
            "p_below_30",
            "p_below_60",
        ] {
            assert!(j.get(k).is_some(), "{k}");
        }
        let mut table = Vec::new();
        write_table(&mut table, &r).unwrap();
        assert!(String::from_utf8(table).unwrap().contains("P(ωr<30°)"));
        let png = std::env::temp_dir().join(format!("dweet-brdf-{}.png", std::process::id()));
        plot(&r, &png).unwrap();
        assert!(std::fs::metadata(&png).unwrap().len() > 1000);
        let _ = std::fs::remove_file(&png);
    }
}
