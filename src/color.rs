//! Colours: dwitter's `R` and CSS colour strings. (JavaScript's number conversions, which `R`
//! uses, are in [`crate::jsnum`].)
//!
//! On dwitter.net `R(r,g,b,a)` builds the string `"rgba("+(r|0)+","+(g|0)+","+(b|0)+","+a+")"`.
//! The browser's CSS parser then clamps the channels and the alpha when the string is assigned to
//! `fillStyle`, and ignores a string it cannot parse (alpha `NaN`, say), leaving the old style.
//! This module reproduces both halves: [`R`] returns an [`RColor`] that formats as exactly that
//! string, and [`parse_css_color`] turns any CSS colour string into the 8-bit [`Color`] that a
//! canvas stores (Chrome keeps fill colours as 8-bit RGBA, alpha rounded to the nearest 1/255).

use crate::jsnum::{js_number_to_string, to_int32};
use std::fmt;

/// An 8-bit, non-premultiplied RGBA colour, as a canvas stores a fill or stroke style.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Color {
    /// Red, 0..=255.
    pub r: u8,
    /// Green, 0..=255.
    pub g: u8,
    /// Blue, 0..=255.
    pub b: u8,
    /// Alpha, 0..=255.
    pub a: u8,
}

impl Color {
    /// Opaque black, the canvas's default fill and stroke style.
    pub const BLACK: Color = Color {
        r: 0,
        g: 0,
        b: 0,
        a: 255,
    };
    /// Opaque white.
    pub const WHITE: Color = Color {
        r: 255,
        g: 255,
        b: 255,
        a: 255,
    };
    /// Fully transparent black.
    pub const TRANSPARENT: Color = Color {
        r: 0,
        g: 0,
        b: 0,
        a: 0,
    };

    /// A colour from its four 8-bit channels.
    pub const fn rgba8(r: u8, g: u8, b: u8, a: u8) -> Self {
        Color { r, g, b, a }
    }

    /// The colour as tiny-skia's float colour.
    pub fn to_skia(self) -> tiny_skia::Color {
        tiny_skia::Color::from_rgba8(self.r, self.g, self.b, self.a)
    }

    /// The colour premultiplied by its alpha, rounded as Skia rounds.
    pub fn premultiply(self) -> tiny_skia::PremultipliedColorU8 {
        self.to_skia().premultiply().to_color_u8()
    }
}

/// The alpha argument of [`R`]: a number, or absent (`None`), which means 1.
///
/// JavaScript's `R(r,g,b)` passes `undefined`, which the site replaces with 1. Any number,
/// including NaN, is kept and printed as JavaScript prints it.
pub trait Alpha {
    /// The alpha as an optional number.
    fn alpha(self) -> Option<f64>;
}
impl Alpha for f64 {
    fn alpha(self) -> Option<f64> {
        Some(self)
    }
}
impl Alpha for Option<f64> {
    fn alpha(self) -> Option<f64> {
        self
    }
}
impl Alpha for i32 {
    fn alpha(self) -> Option<f64> {
        Some(self as f64)
    }
}

/// The value `R` returns: integer channels (already ToInt32'd) and the alpha as given.
///
/// It formats (`Display`) as the exact string dwitter's `R` builds, and converts to a fill style
/// through the CSS parser, so it clamps, and is ignored when invalid, exactly as the string would be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RColor {
    /// `r|0`.
    pub r: i32,
    /// `g|0`.
    pub g: i32,
    /// `b|0`.
    pub b: i32,
    /// `a`, or 1 when it was absent.
    pub a: f64,
}

impl RColor {
    /// What the browser stores when this string is assigned to `fillStyle`; `None` if it ignores it.
    pub fn to_color(&self) -> Option<Color> {
        parse_css_color(&self.to_string())
    }
}

impl fmt::Display for RColor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "rgba({},{},{},{})",
            self.r,
            self.g,
            self.b,
            js_number_to_string(self.a)
        )
    }
}

/// dwitter's `R(r,g,b,a)`: an rgba colour. Pass `None` as `a` for JavaScript's `R(r,g,b)`.
///
/// ```
/// use dweet::R;
/// assert_eq!(R(255.9, -3.2, f64::NAN, 0.5).to_string(), "rgba(255,-3,0,0.5)");
/// assert_eq!(R(1.0, 2.0, 3.0, None).to_string(), "rgba(1,2,3,1)");
/// ```
#[allow(non_snake_case)]
pub fn R(r: f64, g: f64, b: f64, a: impl Alpha) -> RColor {
    RColor {
        r: to_int32(r),
        g: to_int32(g),
        b: to_int32(b),
        a: a.alpha().unwrap_or(1.0),
    }
}

/// Parses a CSS colour string the way a canvas `fillStyle` setter does.
///
/// Accepts `#rgb`, `#rgba`, `#rrggbb`, `#rrggbbaa`, `rgb()`/`rgba()` (comma or space syntax,
/// numbers or percentages), `hsl()`/`hsla()`, `transparent` and the named colours. Channels are
/// clamped to 0..=255 and rounded; alpha is clamped to 0..=1 and stored in 8 bits. Returns
/// `None` for anything CSS rejects (`NaN`, `Infinity`, a missing channel), which the canvas ignores.
pub fn parse_css_color(s: &str) -> Option<Color> {
    let s = s.trim();
    let lower = s.to_ascii_lowercase();
    if let Some(hex) = lower.strip_prefix('#') {
        return parse_hex(hex);
    }
    if let Some(open) = lower.find('(') {
        let name = lower[..open].trim_end();
        // CSS closes a function left open at the end of the string (`hsla(9 66%50%`, which
        // corpus dweets write to save a character): Chrome accepts it.
        let rest = &lower[open + 1..];
        let inner = rest.strip_suffix(')').unwrap_or(rest);
        if inner.contains(')') {
            return None;
        }
        return match name {
            "rgb" | "rgba" => parse_rgb_args(inner),
            "hsl" | "hsla" => parse_hsl_args(inner),
            _ => None,
        };
    }
    if lower == "transparent" {
        return Some(Color::TRANSPARENT);
    }
    if !lower.chars().all(|c| c.is_ascii_alphabetic()) {
        return None;
    }
    let c = csscolorparser::parse(&lower).ok()?;
    let [r, g, b, a] = c.to_rgba8();
    Some(Color { r, g, b, a })
}

fn parse_hex(hex: &str) -> Option<Color> {
    if !hex.chars().all(|c| c.is_ascii_hexdigit()) {
        return None;
    }
    let d = |i: usize| u8::from_str_radix(&hex[i..i + 1], 16).ok().map(|v| v * 17);
    let dd = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).ok();
    match hex.len() {
        3 => Some(Color {
            r: d(0)?,
            g: d(1)?,
            b: d(2)?,
            a: 255,
        }),
        4 => Some(Color {
            r: d(0)?,
            g: d(1)?,
            b: d(2)?,
            a: d(3)?,
        }),
        6 => Some(Color {
            r: dd(0)?,
            g: dd(2)?,
            b: dd(4)?,
            a: 255,
        }),
        8 => Some(Color {
            r: dd(0)?,
            g: dd(2)?,
            b: dd(4)?,
            a: dd(6)?,
        }),
        _ => None,
    }
}

/// One CSS numeric token: a number, optionally followed by `%` or an angle unit.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Num {
    Plain(f64),
    Percent(f64),
    Angle(f64), // in degrees
}

/// Parses a CSS `<number>` token exactly: `[+-]? (digits | digits? . digits) ([eE] [+-]? digits)?`.
fn parse_css_number(s: &str) -> Option<(f64, &str)> {
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let int_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    let mut has_digits = i > int_start;
    if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        has_digits = true;
    }
    if !has_digits {
        return None;
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        let exp_start = j;
        while j < b.len() && b[j].is_ascii_digit() {
            j += 1;
        }
        if j > exp_start {
            i = j;
        }
    }
    let v: f64 = s[..i].parse().ok()?;
    Some((v, &s[i..]))
}

fn parse_num(tok: &str) -> Option<Num> {
    let (v, rest) = parse_css_number(tok)?;
    if !v.is_finite() {
        return None;
    }
    match rest {
        "" => Some(Num::Plain(v)),
        "%" => Some(Num::Percent(v)),
        "deg" => Some(Num::Angle(v)),
        "rad" => Some(Num::Angle(v.to_degrees())),
        "grad" => Some(Num::Angle(v * 0.9)),
        "turn" => Some(Num::Angle(v * 360.0)),
        _ => None,
    }
}

/// Splits the arguments of a colour function into its channels and optional alpha.
/// Legacy syntax: `a, b, c[, d]`. Modern syntax: `a b c[ / d]`.
/// The numeric tokens of a space-separated colour function, as CSS's tokenizer cuts them:
/// whitespace separates, and so does the end of a percentage (`66%50%` is two tokens) and a
/// sign that cannot belong to the number before it (`5-3` is `5` and `-3`; `1e-3` is one).
/// Chrome accepts `hsla(120 66%50%)`, which corpus dweets write.
fn css_tokens(s: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    let mut prev = ' ';
    for (i, ch) in s.char_indices() {
        if ch.is_whitespace() {
            if let Some(b) = start.take() {
                out.push(&s[b..i]);
            }
        } else if (ch == '-' || ch == '+') && start.is_some() && !matches!(prev, 'e' | 'E') {
            out.push(&s[start.unwrap()..i]);
            start = Some(i);
        } else if start.is_none() {
            start = Some(i);
        }
        if ch == '%' {
            if let Some(b) = start.take() {
                out.push(&s[b..i + 1]);
            }
        }
        prev = ch;
    }
    if let Some(b) = start {
        out.push(&s[b..]);
    }
    out
}

fn split_args(inner: &str) -> Option<(Vec<&str>, Option<&str>)> {
    if inner.contains(',') {
        let parts: Vec<&str> = inner.split(',').map(str::trim).collect();
        if parts
            .iter()
            .any(|p| p.is_empty() || p.contains(char::is_whitespace))
        {
            return None;
        }
        match parts.len() {
            3 => Some((parts, None)),
            4 => Some((parts[..3].to_vec(), Some(parts[3]))),
            _ => None,
        }
    } else {
        let (chan, alpha) = match inner.split_once('/') {
            Some((c, a)) => (c, Some(a.trim())),
            None => (inner, None),
        };
        let parts = css_tokens(chan);
        if parts.len() != 3
            || alpha.is_some_and(|a| a.is_empty() || a.contains(char::is_whitespace))
        {
            return None;
        }
        Some((parts, alpha))
    }
}

fn alpha_of(tok: Option<&str>) -> Option<u8> {
    let a = match tok {
        None => 1.0,
        Some(t) => match parse_num(t)? {
            Num::Plain(v) => v,
            Num::Percent(p) => p / 100.0,
            Num::Angle(_) => return None,
        },
    };
    Some((a.clamp(0.0, 1.0) * 255.0).round() as u8)
}

fn channel(v: f64) -> u8 {
    v.clamp(0.0, 255.0).round() as u8
}

fn parse_rgb_args(inner: &str) -> Option<Color> {
    let (parts, alpha) = split_args(inner)?;
    let nums: Vec<Num> = parts.iter().map(|p| parse_num(p)).collect::<Option<_>>()?;
    let all_plain = nums.iter().all(|n| matches!(n, Num::Plain(_)));
    let all_pct = nums.iter().all(|n| matches!(n, Num::Percent(_)));
    if !(all_plain || all_pct) {
        return None;
    }
    let v = |n: Num| match n {
        Num::Plain(v) => channel(v),
        Num::Percent(p) => channel(p * 2.55),
        Num::Angle(_) => 0,
    };
    Some(Color {
        r: v(nums[0]),
        g: v(nums[1]),
        b: v(nums[2]),
        a: alpha_of(alpha)?,
    })
}

fn parse_hsl_args(inner: &str) -> Option<Color> {
    let (parts, alpha) = split_args(inner)?;
    let h = match parse_num(parts[0])? {
        Num::Plain(v) | Num::Angle(v) => v,
        Num::Percent(_) => return None,
    };
    let pct = |p: &str| match parse_num(p)? {
        Num::Percent(v) => Some((v / 100.0).clamp(0.0, 1.0)),
        _ => None,
    };
    let (s, l) = (pct(parts[1])?, pct(parts[2])?);
    let [r, g, b] = hsl_to_rgb(h, s, l);
    // Chromium scales the single-precision channel by 255 in single precision and rounds half up.
    let channel32 = |v: f64| ((v as f32 * 255.0) as f64 + 0.5).floor().clamp(0.0, 255.0) as u8;
    Some(Color {
        r: channel32(r),
        g: channel32(g),
        b: channel32(b),
        a: alpha_of(alpha)?,
    })
}

/// CSS Color 4's `hslToRgb`: hue in degrees, saturation and lightness in 0..=1, computed in
/// single precision, as Chromium computes it (its `gfx::HSLToSRGB` takes and returns `float`s).
/// Where a channel lands near a half step of 1/255 the precision decides the byte: on 4636
/// such colours, read back from Chromium 156's canvas (2026-12-23), this and the 8-bit rounding
/// of [`parse_css_color`] gave another byte than Chromium's for 216, the same in double precision
/// for 1796 (random colours: 0 of 20 000 either way).
pub fn hsl_to_rgb(h: f64, s: f64, l: f64) -> [f64; 3] {
    let (s, l) = (s as f32, l as f32);
    let mut h = (h as f32) % 360.0;
    if h < 0.0 {
        h += 360.0;
    }
    let f = |n: f32| {
        let k = ((n + h / 30.0) as f64 % 12.0) as f32;
        let a = s * l.min(1.0 - l);
        l - a * (k - 3.0).min(9.0 - k).clamp(-1.0, 1.0)
    };
    [f(0.0) as f64, f(8.0) as f64, f(4.0) as f64]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn space_separated_arguments_tokenize_as_css_does() {
        assert_eq!(css_tokens("120 66%50%"), ["120", "66%", "50%"]);
        assert_eq!(css_tokens(" -12.5 66%-3% "), ["-12.5", "66%", "-3%"]);
        assert_eq!(css_tokens("1e-3 2 3"), ["1e-3", "2", "3"]);
        assert_eq!(css_tokens("5-3 1"), ["5", "-3", "1"]);
        // What Chrome (and @napi-rs/canvas) gives for these: #2bd42b twice, black for l < 0.
        let g = Some(Color {
            r: 43,
            g: 212,
            b: 43,
            a: 255,
        });
        assert_eq!(parse_css_color("hsla(120 66%50%)"), g);
        assert_eq!(parse_css_color("hsl(120 66% 50%)"), g);
        assert_eq!(
            parse_css_color("hsl(120 66%-5%)"),
            Some(Color {
                r: 0,
                g: 0,
                b: 0,
                a: 255
            })
        );
        assert_eq!(parse_css_color("hsl(120 66%50%50%)"), None);
        // Left open at the end: closed, as CSS does (Skia gives #d4702d for this one).
        assert_eq!(
            parse_css_color("hsla(23.97300588214383 66%50.48%"),
            Some(Color {
                r: 0xd4,
                g: 0x70,
                b: 0x2d,
                a: 255
            })
        );
        assert_eq!(
            parse_css_color("rgb(1,2,3"),
            Some(Color {
                r: 1,
                g: 2,
                b: 3,
                a: 255
            })
        );
        assert_eq!(parse_css_color("rgb(1,2,3))"), None);
    }

    #[test]
    fn r_builds_the_site_string() {
        assert_eq!(
            R(f64::NAN, -1.5, 300.0, None).to_string(),
            "rgba(0,-1,300,1)"
        );
        assert_eq!(
            R(2147483653.0, 0.0, 0.0, 2.0).to_string(),
            "rgba(-2147483643,0,0,2)"
        );
        assert_eq!(R(0.0, 0.0, 0.0, f64::NAN).to_string(), "rgba(0,0,0,NaN)");
        assert_eq!(R(1.0, 2.0, 3.0, 1e-7).to_string(), "rgba(1,2,3,1e-7)");
    }

    #[test]
    fn r_clamps_through_css() {
        assert_eq!(
            R(300.0, -5.0, 128.0, None).to_color(),
            Some(Color::rgba8(255, 0, 128, 255))
        );
        assert_eq!(
            R(1.0, 2.0, 3.0, 2.0).to_color(),
            Some(Color::rgba8(1, 2, 3, 255))
        );
        assert_eq!(
            R(1.0, 2.0, 3.0, -1.0).to_color(),
            Some(Color::rgba8(1, 2, 3, 0))
        );
        assert_eq!(
            R(1.0, 2.0, 3.0, 0.5).to_color(),
            Some(Color::rgba8(1, 2, 3, 128))
        );
        // 1e-7 is a valid CSS number; it rounds to alpha 0.
        assert_eq!(
            R(1.0, 2.0, 3.0, 1e-7).to_color(),
            Some(Color::rgba8(1, 2, 3, 0))
        );
        assert_eq!(R(1.0, 2.0, 3.0, f64::NAN).to_color(), None);
        assert_eq!(R(1.0, 2.0, 3.0, f64::INFINITY).to_color(), None);
    }

    #[test]
    fn signed_zero_and_huge_channels() {
        // -0|0 is 0 and prints "0"; 1e300|0 is 0 (a multiple of 2^32); an alpha of -0
        // prints "0" and one of 1e300 prints "1e+300", which CSS clamps to 1.
        assert_eq!(R(-0.0, 1e300, -1e300, -0.0).to_string(), "rgba(0,0,0,0)");
        assert_eq!(R(1.0, 2.0, 3.0, 1e300).to_string(), "rgba(1,2,3,1e+300)");
        assert_eq!(
            R(1.0, 2.0, 3.0, 1e300).to_color(),
            Some(Color::rgba8(1, 2, 3, 255))
        );
        assert_eq!(
            R(-0.0, 0.0, 0.0, -0.0).to_color(),
            Some(Color::rgba8(0, 0, 0, 0))
        );
    }

    #[test]
    fn css_strings() {
        let p = parse_css_color;
        assert_eq!(p("#f00"), Some(Color::rgba8(255, 0, 0, 255)));
        assert_eq!(p("#00ff0080"), Some(Color::rgba8(0, 255, 0, 128)));
        assert_eq!(p("red"), Some(Color::rgba8(255, 0, 0, 255)));
        assert_eq!(p("RED"), Some(Color::rgba8(255, 0, 0, 255)));
        assert_eq!(p("rgb(10%,20%,30%)"), Some(Color::rgba8(26, 51, 77, 255)));
        assert_eq!(p("rgb(1 2 3 / 50%)"), Some(Color::rgba8(1, 2, 3, 128)));
        assert_eq!(p("hsl(0,100%,50%)"), Some(Color::rgba8(255, 0, 0, 255)));
        assert_eq!(
            p("hsl(120deg 100% 25%)"),
            Some(Color::rgba8(0, 128, 0, 255))
        );
        assert_eq!(
            p("hsla(240,100%,50%,.5)"),
            Some(Color::rgba8(0, 0, 255, 128))
        );
        assert_eq!(p("hsl(-120,100%,50%)"), Some(Color::rgba8(0, 0, 255, 255)));
        assert_eq!(p("rgba(1,2,3)"), Some(Color::rgba8(1, 2, 3, 255)));
        assert_eq!(p("rgba(1,2,3,4,5)"), None);
        assert_eq!(p("rgba(1,2%,3)"), None);
        assert_eq!(p("notacolour"), None);
        assert_eq!(p(""), None);
        assert_eq!(p("#ggg"), None);
    }
}
