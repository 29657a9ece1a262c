//! The context's `filter` property (`x.filter = 'blur(4px) invert(1)'`): CSS filter functions
//! applied to each shape as it is drawn.
//!
//! A drawing operation with a filter draws its shape alone on a layer, runs the layer through
//! the functions in order, and composites the result (see `effects.rs`). The colour functions
//! are the canvas element's own (`style.rs`'s [`Filter`], on straight colours, as Skia's
//! colour matrices are); `blur(r)` is a Gaussian of sigma `r` ([`super::blur`]) on the
//! premultiplied layer; `opacity(a)` scales alpha.
//!
//! As in Chrome, a value that does not parse as a CSS `filter` (or is a CSS-wide keyword such
//! as `inherit`) is ignored, the old filter staying; a valid one is kept as the exact string
//! given, which the getter returns. Lengths take the absolute CSS units (`px`, `q` (a quarter
//! millimetre), `mm`, `cm`, `in`, `pt`, `pc`), and a bare 0. `url(...)` and `drop-shadow(...)`
//! are not supported and leave the filter as it was (a named gap: no corpus dweet uses them).

use super::blur::Kernel;
use super::style::{filter_functions, Filter};
use super::Context;
use tiny_skia::{Pixmap, PremultipliedColorU8};

/// One function of a context filter.
#[derive(Debug, Clone, PartialEq)]
pub enum FilterOp {
    /// `blur(r)`: a Gaussian of sigma `r` pixels.
    Blur(f64),
    /// `opacity(a)`, a clamped to 0..=1.
    Opacity(f64),
    /// A colour function shared with the element's CSS filters.
    Color(Filter),
}

/// The `filter` state: the string as set and its functions.
#[derive(Debug, Clone, PartialEq)]
pub struct CanvasFilter {
    text: String,
    ops: Vec<FilterOp>,
}

impl Default for CanvasFilter {
    fn default() -> Self {
        CanvasFilter {
            text: "none".to_string(),
            ops: Vec::new(),
        }
    }
}

impl CanvasFilter {
    /// Parses a filter value; `None` when the browser would ignore it.
    pub fn parse(v: &str) -> Option<CanvasFilter> {
        let keyword = v.trim().to_ascii_lowercase();
        if v.trim().is_empty()
            || ["inherit", "initial", "unset", "revert", "revert-layer"].contains(&keyword.as_str())
        {
            return None;
        }
        let ops = filter_functions(v)?
            .into_iter()
            .map(|(name, arg)| match name.as_str() {
                "blur" => parse_length(arg).map(FilterOp::Blur),
                "opacity" => parse_amount(arg).map(|a| FilterOp::Opacity(a.min(1.0))),
                _ => Filter::parse(&name, arg).map(FilterOp::Color),
            })
            .collect::<Option<Vec<_>>>()?;
        Some(CanvasFilter {
            text: v.to_string(),
            ops,
        })
    }

    /// The string as set (`"none"` by default).
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The functions, in order.
    pub fn ops(&self) -> &[FilterOp] {
        &self.ops
    }

    /// True when drawing is unchanged by the filter (`none`, or only no-op functions).
    pub fn is_none(&self) -> bool {
        self.ops.is_empty()
    }

    /// How far, in pixels, the filter spreads a shape (the sum of its blurs' reaches).
    pub fn reach(&self) -> i64 {
        self.ops
            .iter()
            .map(|op| match op {
                FilterOp::Blur(r) => Kernel::new(*r).map_or(0, |k| k.reach() as i64),
                _ => 0,
            })
            .sum()
    }

    /// Runs a premultiplied layer through the functions, in place.
    pub fn apply(&self, layer: &mut Pixmap) {
        self.apply_until(layer, &|| false);
    }

    /// As [`apply`](Self::apply), checking `stop` before each function: false when it said
    /// stop (a chain of hundreds of blurs on a large layer, past the frame's deadline).
    pub fn apply_until(&self, layer: &mut Pixmap, stop: &dyn Fn() -> bool) -> bool {
        let (w, h) = (layer.width() as usize, layer.height() as usize);
        for op in &self.ops {
            if stop() {
                return false;
            }
            match op {
                FilterOp::Blur(r) => {
                    if let Some(k) = Kernel::new(*r) {
                        if !super::blur::blur_until(layer.data_mut(), w, h, 4, &k, stop) {
                            return false;
                        }
                    }
                }
                FilterOp::Opacity(a) => {
                    let a = *a as f32;
                    for px in layer.data_mut() {
                        *px = (*px as f32 * a).round() as u8;
                    }
                }
                FilterOp::Color(f) => color_pass(layer, f),
            }
        }
        true
    }
}

/// One colour function over every pixel, on straight colours, caching the last pixel (a
/// layer is mostly runs of one colour).
fn color_pass(layer: &mut Pixmap, f: &Filter) {
    let mut last: Option<(PremultipliedColorU8, PremultipliedColorU8)> = None;
    for px in layer.pixels_mut() {
        if px.alpha() == 0 {
            continue;
        }
        if let Some((from, to)) = last {
            if from == *px {
                *px = to;
                continue;
            }
        }
        let c = px.demultiply();
        let rgb = f.apply([c.red(), c.green(), c.blue()].map(|v| v as f32 / 255.0));
        let q = |v: f32| (v * 255.0).round().clamp(0.0, 255.0) as u8;
        let out =
            tiny_skia::ColorU8::from_rgba(q(rgb[0]), q(rgb[1]), q(rgb[2]), c.alpha()).premultiply();
        last = Some((*px, out));
        *px = out;
    }
}

/// A non-negative CSS length in pixels (absolute units; a bare number only when 0); an empty
/// argument is 0, as `blur()` is.
fn parse_length(arg: &str) -> Option<f64> {
    let a = arg.trim().to_ascii_lowercase();
    if a.is_empty() {
        return Some(0.0);
    }
    let split = a.find(|c: char| c.is_ascii_alphabetic()).unwrap_or(a.len());
    let (num, unit) = a.split_at(split);
    let v: f64 = num.trim().parse().ok()?;
    let px = match unit {
        "px" => v,
        "q" => v * 96.0 / 101.6,
        "mm" => v * 96.0 / 25.4,
        "cm" => v * 96.0 / 2.54,
        "in" => v * 96.0,
        "pt" => v * 96.0 / 72.0,
        "pc" => v * 16.0,
        "" if v == 0.0 => 0.0,
        _ => return None,
    };
    (px.is_finite() && px >= 0.0).then_some(px)
}

/// A non-negative number or percentage (1 = 100%); empty is 1.
fn parse_amount(arg: &str) -> Option<f64> {
    let a = arg.trim();
    if a.is_empty() {
        return Some(1.0);
    }
    let v = match a.strip_suffix('%') {
        Some(p) => p.trim().parse::<f64>().ok()? / 100.0,
        None => a.parse::<f64>().ok()?,
    };
    (v.is_finite() && v >= 0.0).then_some(v)
}

impl Context {
    /// `x.filter`: the filter string as last validly set (`"none"` by default).
    pub fn filter(&self) -> &str {
        self.state.filter.as_str()
    }

    /// `x.filter = v`. A value that is not a valid CSS filter list is ignored.
    pub fn set_filter(&mut self, v: &str) {
        if let Some(f) = CanvasFilter::parse(v) {
            self.state.filter = f;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rgba(x: &Context, i: u32, j: u32) -> [u8; 4] {
        let p = x.pixmap().unwrap().pixel(i, j).unwrap();
        [p.red(), p.green(), p.blue(), p.alpha()]
    }

    #[test]
    fn parses_as_chrome_keeps_the_string() {
        let mut x = Context::with_size(4, 4);
        assert_eq!(x.filter(), "none");
        x.set_filter("blur(4px)");
        assert_eq!(x.state().filter.ops(), &[FilterOp::Blur(4.0)]);
        for bad in [
            "",
            "bogus(1)",
            "blur(-1px)",
            "blur(4)",
            "inherit",
            "url(#a)",
        ] {
            x.set_filter(bad);
            assert_eq!(x.filter(), "blur(4px)", "{bad}");
        }
        x.set_filter("  invert(1)  ");
        assert_eq!(x.filter(), "  invert(1)  ");
        x.set_filter("blur(5px)contrast(1%)");
        assert_eq!(
            x.state().filter.ops(),
            &[FilterOp::Blur(5.0), FilterOp::Color(Filter::Contrast(0.01))]
        );
        x.set_filter("blur(40q"); // dweet 19937's unit, unclosed: 40 quarter-millimetres
        assert!((parse_length("40q").unwrap() - 37.795).abs() < 1e-3);
        assert_eq!(x.filter(), "blur(40q");
        x.save();
        x.set_filter("none");
        assert!(x.state().filter.is_none());
        x.restore();
        assert_eq!(x.filter(), "blur(40q");
    }

    #[test]
    fn invert_and_blur_change_the_drawn_shape_only() {
        let mut x = Context::with_size(60, 60);
        x.set_fill_style("#0f0");
        x.fill_rect(0.0, 0.0, 60.0, 10.0);
        x.set_filter("invert(1)");
        x.set_fill_style("#f00");
        x.fill_rect(10.0, 20.0, 20.0, 20.0);
        assert_eq!(rgba(&x, 20, 30), [0, 255, 255, 255]);
        assert_eq!(rgba(&x, 5, 5), [0, 255, 0, 255]); // drawn before: untouched
        assert_eq!(rgba(&x, 5, 30), [0, 0, 0, 0]);

        let mut b = Context::with_size(60, 60);
        b.set_filter("blur(3px)");
        b.fill_rect(20.0, 20.0, 20.0, 20.0);
        let a = |i, j| rgba(&b, i, j)[3] as i32;
        assert!(a(30, 30) > 250);
        // The edge at x = 20 lies between pixels 19 and 20: half the alpha between them.
        let edge = (a(19, 30) + a(20, 30)) / 2;
        assert!((edge - 128).abs() < 6, "edge {edge}");
        assert!(a(15, 30) > 0 && a(15, 30) < 60, "outside {}", a(15, 30));
        assert_eq!(a(5, 30), 0);
        let ink: i32 = (0..60)
            .flat_map(|i| (0..60).map(move |j| (i, j)))
            .map(|(i, j)| a(i, j))
            .sum();
        assert!((ink - 400 * 255).abs() < 400 * 255 / 100, "ink {ink}");
    }
}
