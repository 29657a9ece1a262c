//! PNG plots for the measuring commands (`brdf --plot`, `converge --plot`), drawn with plotters.
//!
//! Text is rendered with Liberation Sans, shipped in `src/fonts/` (SIL OFL 1.1, about 400 KB) and
//! registered with plotters' `ab_glyph` backend, so plots have labelled axes on any machine,
//! with no system fonts or fontconfig.

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// The shipped sans-serif font (metric-compatible with Arial).
pub const SANS: &[u8] = include_bytes!("../fonts/LiberationSans-Regular.ttf");

/// Registers the shipped font as plotters' `sans-serif`, once.
pub fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in and known to parse; a failure would only lose the labels.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, SANS);
    });
}

/// One line (or set of points) on a plot.
#[derive(Debug, Clone)]
pub struct Series {
    /// The legend label.
    pub label: String,
    /// The points, in data coordinates.
    pub points: Vec<(f64, f64)>,
    /// RGB colour.
    pub color: (u8, u8, u8),
    /// Draw markers at the points as well as the line.
    pub markers: bool,
}

/// Axis scaling.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// Linear axes.
    Linear,
    /// Log-log axes (all coordinates must be positive; others are dropped).
    LogLog,
}

/// A whole plot: title, axis labels, series.
#[derive(Debug, Clone)]
pub struct Plot {
    /// The title above the plot.
    pub title: String,
    /// The x axis label.
    pub x_label: String,
    /// The y axis label.
    pub y_label: String,
    /// Linear or log-log.
    pub scale: Scale,
    /// The series, drawn in order, with a legend.
    pub series: Vec<Series>,
}

impl Plot {
    /// Writes the plot as a `w` x `h` PNG.
    pub fn write_png(&self, path: &Path, w: u32, h: u32) -> Result<()> {
        register_fonts();
        let keep = |&(x, y): &(f64, f64)| {
            x.is_finite() && y.is_finite() && (self.scale == Scale::Linear || (x > 0.0 && y > 0.0))
        };
        let all: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().copied().filter(keep))
            .collect();
        if all.is_empty() {
            return Err(anyhow!("nothing to plot: no finite points"));
        }
        let (mut x0, mut x1, mut y0, mut y1) = all.iter().fold(
            (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ),
            |(a, b, c, d), &(x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
        );
        let pad = |lo: &mut f64, hi: &mut f64, log: bool| {
            if log {
                *lo /= 1.3;
                *hi *= 1.3;
            } else {
                let d = (*hi - *lo).max(1e-12) * 0.05;
                *lo -= d;
                *hi += d;
            }
        };
        let log = self.scale == Scale::LogLog;
        pad(&mut x0, &mut x1, log);
        pad(&mut y0, &mut y1, log);
        let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| anyhow!("plot: {e}"))?;
        let mut b = ChartBuilder::on(&root);
        b.caption(&self.title, ("sans-serif", 24))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(72);
        macro_rules! draw {
            ($chart:expr) => {{
                let mut chart = $chart;
                chart
                    .configure_mesh()
                    .x_desc(&self.x_label)
                    .y_desc(&self.y_label)
                    .x_label_formatter(&|v: &f64| tick_label(*v))
                    .y_label_formatter(&|v: &f64| tick_label(*v))
                    .label_style(("sans-serif", 15))
                    .axis_desc_style(("sans-serif", 17))
                    .draw()
                    .map_err(|e| anyhow!("plot: {e}"))?;
                for s in &self.series {
                    let c = RGBColor(s.color.0, s.color.1, s.color.2);
                    let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(keep).collect();
                    chart
                        .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
                        .map_err(|e| anyhow!("plot: {e}"))?
                        .label(s.label.clone())
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                        });
                    if s.markers {
                        chart
                            .draw_series(pts.iter().map(|&p| Circle::new(p, 3, c.filled())))
                            .map_err(|e| anyhow!("plot: {e}"))?;
                    }
                }
                chart
                    .configure_series_labels()
                    .background_style(WHITE.mix(0.8))
                    .border_style(BLACK)
                    .label_font(("sans-serif", 15))
                    .draw()
                    .map_err(|e| anyhow!("plot: {e}"))?;
            }};
        }
        if log {
            draw!(b
                .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
                .map_err(|e| anyhow!("plot: {e}"))?);
        } else {
            draw!(b
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(|e| anyhow!("plot: {e}"))?);
        }
        root.present()
            .map_err(|e| anyhow!("writing plot {}: {e}", path.display()))?;
        Ok(())
    }
}

/// An axis tick's label: at most four significant digits and no binary noise, so a log axis's
/// 0.30000000000000004 reads 0.3.
pub fn tick_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (3 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_are_short() {
        assert_eq!(tick_label(0.1 + 0.2), "0.3");
        assert_eq!(tick_label(0.02), "0.02");
        assert_eq!(tick_label(1.0), "1");
        assert_eq!(tick_label(0.012345), "0.01235");
        assert_eq!(tick_label(2500.0), "2500");
        assert_eq!(tick_label(123456.0), "123456");
        assert_eq!(tick_label(-0.5), "-0.5");
        assert_eq!(tick_label(0.0), "0");
    }

    #[test]
    fn writes_a_labelled_png() {
        let path = std::env::temp_dir().join(format!("dweet-plot-{}.png", std::process::id()));
        let p = Plot {
            title: "error against time".into(),
            x_label: "seconds".into(),
            y_label: "relative RMSE".into(),
            scale: Scale::LogLog,
            series: vec![Series {
                label: "1/sqrt(n)".into(),
                points: (1..20)
                    .map(|i| (i as f64, 1.0 / (i as f64).sqrt()))
                    .collect(),
                color: (200, 0, 0),
                markers: true,
            }],
        };
        p.write_png(&path, 640, 400).unwrap();
        let img = tiny_skia::Pixmap::load_png(&path).unwrap();
        assert_eq!((img.width(), img.height()), (640, 400));
        // Text and lines put dark pixels on the white page; red marks the series.
        let dark = img
            .pixels()
            .iter()
            .filter(|p| p.red() < 80 && p.green() < 80 && p.blue() < 80)
            .count();
        let red = img
            .pixels()
            .iter()
            .filter(|p| p.red() > 150 && p.green() < 60)
            .count();
        assert!(dark > 500, "{dark} dark pixels");
        assert!(red > 200, "{red} red pixels");
        let empty = Plot {
            series: vec![],
            ..p
        };
        assert!(empty.write_png(&path, 64, 64).is_err());
        if std::env::var_os("DWEET_KEEP_PLOT").is_none() {
            let _ = std::fs::remove_file(path);
        }
    }
}
