//! The canvas element's inline CSS (`c.style`): `background` and `filter`.
//!
//! Dweets style the element, not the pixels: `c.style.filter='invert(1)'`, the shorthand
//! `c.style='filter:invert(1'` (a missing `)` is closed at the end of input, as CSS parsers do),
//! `c.style.background='#ff0'`. The page's own stylesheet gives the canvas `background: white`,
//! and a CSS filter applies to the element's whole rendering, its background included, so under
//! `invert(1)` a transparent canvas shows black. These apply when a frame is displayed or
//! captured ([`crate::display`]), never to the bitmap.
//!
//! Filter functions follow the Filter Effects spec's definitions, computed on straight
//! (non-premultiplied) sRGB values, as Chrome does for CSS filters.

use crate::color::{parse_css_color, Color};

/// One CSS filter function. Amounts are as in CSS (1 = 100%); angles in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Filter {
    /// `invert(a)`, a clamped to 0..=1.
    Invert(f64),
    /// `grayscale(a)`, a clamped to 0..=1.
    Grayscale(f64),
    /// `sepia(a)`, a clamped to 0..=1.
    Sepia(f64),
    /// `saturate(a)`, a >= 0.
    Saturate(f64),
    /// `brightness(a)`, a >= 0.
    Brightness(f64),
    /// `contrast(a)`, a >= 0.
    Contrast(f64),
    /// `hue-rotate(deg)`.
    HueRotate(f64),
}

impl Filter {
    /// Applies the filter to one straight RGB colour with channels in 0..=1.
    pub fn apply(&self, [r, g, b]: [f32; 3]) -> [f32; 3] {
        let lin = |v: f32, slope: f32, icpt: f32| (v * slope + icpt).clamp(0.0, 1.0);
        match *self {
            Filter::Invert(a) => {
                let a = a as f32;
                [
                    a + r * (1.0 - 2.0 * a),
                    a + g * (1.0 - 2.0 * a),
                    a + b * (1.0 - 2.0 * a),
                ]
                .map(|v| v.clamp(0.0, 1.0))
            }
            Filter::Brightness(a) => [r, g, b].map(|v| lin(v, a as f32, 0.0)),
            Filter::Contrast(a) => {
                let a = a as f32;
                [r, g, b].map(|v| lin(v, a, 0.5 - 0.5 * a))
            }
            Filter::Grayscale(a) => {
                let s = 1.0 - a as f32;
                matrix(
                    [
                        [
                            0.2126 + 0.7874 * s,
                            0.7152 - 0.7152 * s,
                            0.0722 - 0.0722 * s,
                        ],
                        [
                            0.2126 - 0.2126 * s,
                            0.7152 + 0.2848 * s,
                            0.0722 - 0.0722 * s,
                        ],
                        [
                            0.2126 - 0.2126 * s,
                            0.7152 - 0.7152 * s,
                            0.0722 + 0.9278 * s,
                        ],
                    ],
                    [r, g, b],
                )
            }
            Filter::Sepia(a) => {
                let s = 1.0 - a as f32;
                matrix(
                    [
                        [0.393 + 0.607 * s, 0.769 - 0.769 * s, 0.189 - 0.189 * s],
                        [0.349 - 0.349 * s, 0.686 + 0.314 * s, 0.168 - 0.168 * s],
                        [0.272 - 0.272 * s, 0.534 - 0.534 * s, 0.131 + 0.869 * s],
                    ],
                    [r, g, b],
                )
            }
            Filter::Saturate(a) => {
                let s = a as f32;
                matrix(
                    [
                        [0.213 + 0.787 * s, 0.715 - 0.715 * s, 0.072 - 0.072 * s],
                        [0.213 - 0.213 * s, 0.715 + 0.285 * s, 0.072 - 0.072 * s],
                        [0.213 - 0.213 * s, 0.715 - 0.715 * s, 0.072 + 0.928 * s],
                    ],
                    [r, g, b],
                )
            }
            Filter::HueRotate(deg) => {
                let (sn, cs) = (deg.to_radians() as f32).sin_cos();
                matrix(
                    [
                        [
                            0.213 + cs * 0.787 - sn * 0.213,
                            0.715 - cs * 0.715 - sn * 0.715,
                            0.072 - cs * 0.072 + sn * 0.928,
                        ],
                        [
                            0.213 - cs * 0.213 + sn * 0.143,
                            0.715 + cs * 0.285 + sn * 0.140,
                            0.072 - cs * 0.072 - sn * 0.283,
                        ],
                        [
                            0.213 - cs * 0.213 - sn * 0.787,
                            0.715 - cs * 0.715 + sn * 0.715,
                            0.072 + cs * 0.928 + sn * 0.072,
                        ],
                    ],
                    [r, g, b],
                )
            }
        }
    }

    /// Parses one filter function, `name(arg)`; the argument may be a number or percentage
    /// (or an angle for `hue-rotate`), and may be omitted for the default.
    pub(crate) fn parse(name: &str, arg: &str) -> Option<Filter> {
        let arg = arg.trim();
        let amount = |default: f64| -> Option<f64> {
            if arg.is_empty() {
                return Some(default);
            }
            let v = if let Some(p) = arg.strip_suffix('%') {
                p.trim().parse::<f64>().ok()? / 100.0
            } else {
                arg.parse::<f64>().ok()?
            };
            (v.is_finite() && v >= 0.0).then_some(v)
        };
        Some(match name {
            "invert" => Filter::Invert(amount(1.0)?.min(1.0)),
            "grayscale" => Filter::Grayscale(amount(1.0)?.min(1.0)),
            "sepia" => Filter::Sepia(amount(1.0)?.min(1.0)),
            "saturate" => Filter::Saturate(amount(1.0)?),
            "brightness" => Filter::Brightness(amount(1.0)?),
            "contrast" => Filter::Contrast(amount(1.0)?),
            "hue-rotate" => {
                if arg.is_empty() {
                    Filter::HueRotate(0.0)
                } else {
                    let (num, unit) = arg.split_at(
                        arg.find(|c: char| c.is_ascii_alphabetic())
                            .unwrap_or(arg.len()),
                    );
                    let v: f64 = num.trim().parse().ok()?;
                    let deg = match unit {
                        "deg" => v,
                        "rad" => v.to_degrees(),
                        "turn" => v * 360.0,
                        "grad" => v * 0.9,
                        "" if v == 0.0 => 0.0,
                        _ => return None,
                    };
                    Filter::HueRotate(deg)
                }
            }
            _ => return None,
        })
    }
}

fn matrix(m: [[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    let row = |r: [f32; 3]| (r[0] * v[0] + r[1] * v[1] + r[2] * v[2]).clamp(0.0, 1.0);
    [row(m[0]), row(m[1]), row(m[2])]
}

/// Parses a `filter` value: a space-separated list of functions, or `none`. `None` if invalid
/// (CSS then ignores the declaration).
pub fn parse_filter_list(v: &str) -> Option<Vec<Filter>> {
    filter_functions(v)?
        .iter()
        .map(|(name, arg)| Filter::parse(name, arg))
        .collect()
}

/// Splits a `filter` value into its functions' lower-cased names and arguments: empty for
/// `none` (or an empty value), `None` when it is not a list of `name(arg)`.
pub(crate) fn filter_functions(v: &str) -> Option<Vec<(String, &str)>> {
    let v = v.trim();
    if v.eq_ignore_ascii_case("none") || v.is_empty() {
        return Some(Vec::new());
    }
    let mut out = Vec::new();
    let mut rest = v;
    while !rest.trim().is_empty() {
        rest = rest.trim_start();
        let open = rest.find('(')?;
        let name = rest[..open].trim().to_ascii_lowercase();
        let after = &rest[open + 1..];
        // An unclosed last function is closed at the end of input, as CSS does.
        let (arg, tail) = match after.find(')') {
            Some(close) => (&after[..close], &after[close + 1..]),
            None => (after, ""),
        };
        out.push((name, arg));
        rest = tail;
    }
    Some(out)
}

/// The canvas element's inline style, as far as it affects what is shown.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CanvasStyle {
    /// `background`, when set; `None` means the page's `white`. `Some(transparent)` lets the
    /// page (also white) show through, after the filter.
    pub background: Option<Color>,
    /// `filter`, applied in order. Default: none.
    pub filters: Vec<Filter>,
}

impl CanvasStyle {
    /// Parses an inline style string (`"filter:invert(1);background:#ff0"`), as assigning
    /// `c.style = "..."` does. Unknown or invalid declarations are ignored.
    pub fn parse(css: &str) -> CanvasStyle {
        let mut s = CanvasStyle::default();
        for decl in split_declarations(css) {
            if let Some((k, v)) = decl.split_once(':') {
                s.set(k.trim(), v.trim());
            }
        }
        s
    }

    /// Sets one property, as `c.style.filter = v` or `c.style.background = v` does.
    /// An invalid value leaves the property as it was.
    pub fn set(&mut self, property: &str, value: &str) {
        let value = value.trim().trim_end_matches("!important").trim();
        match property.to_ascii_lowercase().as_str() {
            "filter" | "-webkit-filter" => {
                if let Some(f) = parse_filter_list(value) {
                    self.filters = f;
                }
            }
            "background" | "background-color" => {
                if let Some(c) = parse_css_color(value) {
                    self.background = Some(c);
                }
            }
            _ => {}
        }
    }

    /// Applies the filters to one straight RGB colour (0..=1 channels).
    pub fn filter_rgb(&self, mut rgb: [f32; 3]) -> [f32; 3] {
        for f in &self.filters {
            rgb = f.apply(rgb);
        }
        rgb
    }
}

/// Splits on `;` outside parentheses.
fn split_declarations(css: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let (mut depth, mut start) = (0i32, 0);
    for (i, ch) in css.char_indices() {
        match ch {
            '(' => depth += 1,
            ')' => depth -= 1,
            ';' if depth <= 0 => {
                out.push(&css[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push(&css[start..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f32; 3], b: [f32; 3]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-3)
    }

    #[test]
    fn shorthand_with_missing_paren() {
        let s = CanvasStyle::parse("filter:invert(1");
        assert_eq!(s.filters, vec![Filter::Invert(1.0)]);
        let s = CanvasStyle::parse("background:#ff0;filter:hue-rotate(90deg) invert(50%)");
        assert_eq!(s.background, Some(Color::rgba8(255, 255, 0, 255)));
        assert_eq!(
            s.filters,
            vec![Filter::HueRotate(90.0), Filter::Invert(0.5)]
        );
        let mut s = CanvasStyle::default();
        s.set("filter", "blur(");
        assert!(s.filters.is_empty());
        s.set("filter", "invert(1)");
        s.set("filter", "bogus(1)");
        assert_eq!(s.filters, vec![Filter::Invert(1.0)]);
    }

    #[test]
    fn filters_match_their_css_definitions() {
        let c = [0.2, 0.5, 0.9];
        assert!(close(Filter::Invert(1.0).apply(c), [0.8, 0.5, 0.1]));
        assert!(close(Filter::Invert(0.5).apply(c), [0.5, 0.5, 0.5]));
        assert!(close(Filter::Brightness(2.0).apply(c), [0.4, 1.0, 1.0]));
        assert!(close(Filter::Contrast(2.0).apply(c), [0.0, 0.5, 1.0]));
        let g = Filter::Grayscale(1.0).apply(c);
        let y = 0.2126 * 0.2 + 0.7152 * 0.5 + 0.0722 * 0.9;
        assert!(close(g, [y, y, y]));
        assert!(close(Filter::Grayscale(0.0).apply(c), c));
        assert!(close(Filter::Saturate(1.0).apply(c), c));
        assert!(close(Filter::HueRotate(0.0).apply(c), c));
        assert!(close(Filter::HueRotate(360.0).apply(c), c));
        let s = Filter::Sepia(1.0).apply([1.0, 1.0, 1.0]);
        assert!(close(s, [1.0, 1.0, 0.937]));
        // hue-rotate(180deg) keeps the luma-weighted grey axis.
        assert!(close(
            Filter::HueRotate(180.0).apply([0.5, 0.5, 0.5]),
            [0.5, 0.5, 0.5]
        ));
        assert_eq!(
            parse_filter_list("saturate(200%)"),
            Some(vec![Filter::Saturate(2.0)])
        );
        assert_eq!(
            parse_filter_list("hue-rotate(0.5turn)"),
            Some(vec![Filter::HueRotate(180.0)])
        );
        assert_eq!(
            parse_filter_list("invert()"),
            Some(vec![Filter::Invert(1.0)])
        );
        assert_eq!(parse_filter_list("invert(-1)"), None);
    }
}
