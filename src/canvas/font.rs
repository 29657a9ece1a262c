//! `x.font`: the CSS `font` shorthand as a canvas parses it, and the string the getter gives back.
//!
//! The grammar is CSS's: up to four of style (`italic`, `oblique`), variant (`small-caps`),
//! weight (`bold`, `bolder`, `lighter`, `1`..`1000`) and stretch (`condensed` ...), each at most
//! once, any of them `normal`; then the size (`40px`, `12pt`, `2em`, `50%`, `x-large`, ...),
//! an optional `/line-height` (parsed and dropped, as canvas ignores it); then a comma-separated
//! list of families, each a quoted string or a run of identifiers. A string that does not parse
//! (`"bold"`, `"10px"`, `"12px 5a"`, `"12px a,"`, a negative size, `inherit`) returns `None`, and
//! the setter keeps the old font, as the browser does.
//!
//! Serialisation follows Chrome's `font` getter (which `@napi-rs/canvas` copies): `italic`,
//! then the weight (`bold` for 700, the number otherwise, nothing for 400), then `small-caps`,
//! the computed size in px with up to six significant digits, and the families joined by `", "`,
//! double-quoted when they contain a space.
//!
//! Relative sizes (`em`, `rem`, `%`, `larger`, `smaller`) are resolved against
//! [`EM_BASE_PX`] = 16 px, the computed `font-size` of a canvas element in a page with default
//! styles (the site's case). `@napi-rs/canvas`, whose canvas is in no document, uses 10 px.

/// The `font-size` relative sizes resolve against: CSS `medium`, a canvas element's default.
pub const EM_BASE_PX: f64 = 16.0;

/// A CSS generic family.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Generic {
    /// `serif`.
    Serif,
    /// `sans-serif`.
    SansSerif,
    /// `monospace`.
    Monospace,
    /// `cursive`.
    Cursive,
    /// `fantasy`.
    Fantasy,
    /// `system-ui`.
    SystemUi,
}

impl Generic {
    const ALL: [(Generic, &'static str); 6] = [
        (Generic::Serif, "serif"),
        (Generic::SansSerif, "sans-serif"),
        (Generic::Monospace, "monospace"),
        (Generic::Cursive, "cursive"),
        (Generic::Fantasy, "fantasy"),
        (Generic::SystemUi, "system-ui"),
    ];

    fn from_ident(s: &str) -> Option<Generic> {
        Self::ALL
            .iter()
            .find(|(_, n)| n.eq_ignore_ascii_case(s))
            .map(|(g, _)| *g)
    }

    /// The CSS keyword.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(g, _)| *g == self)
            .map(|(_, n)| *n)
            .unwrap_or("sans-serif")
    }
}

/// One entry of the family list.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Family {
    /// A generic family keyword (unquoted).
    Generic(Generic),
    /// A family name, as written (identifiers joined by one space, or a string's contents).
    Named(String),
}

/// A parsed `font` value.
#[derive(Debug, Clone, PartialEq)]
pub struct FontSpec {
    /// `font-style`: italic (or oblique). Default: false.
    pub italic: bool,
    /// `font-variant: small-caps`. Default: false. (Drawn as normal glyphs: no small-caps synthesis.)
    pub small_caps: bool,
    /// `font-weight`, 1..=1000. Default: 400.
    pub weight: u16,
    /// The computed size in CSS px, finite and at least 0. Default: 10.
    pub size: f64,
    /// The family list, never empty. Default: `sans-serif`.
    pub families: Vec<Family>,
}

impl Default for FontSpec {
    fn default() -> Self {
        FontSpec {
            italic: false,
            small_caps: false,
            weight: 400,
            size: 10.0,
            families: vec![Family::Generic(Generic::SansSerif)],
        }
    }
}

/// A token of the shorthand.
#[derive(Debug, Clone, PartialEq)]
enum Tok {
    /// A run of characters other than whitespace, quotes, `,` and `/`.
    Word(String),
    /// A quoted string's contents (an unterminated string runs to the end, as in CSS).
    Str(String),
    Comma,
    Slash,
}

fn tokenize(s: &str) -> Option<Vec<Tok>> {
    let mut out = Vec::new();
    let mut it = s.chars().peekable();
    while let Some(&c) = it.peek() {
        match c {
            c if c.is_ascii_whitespace() => {
                it.next();
            }
            ',' => {
                it.next();
                out.push(Tok::Comma);
            }
            '/' => {
                it.next();
                out.push(Tok::Slash);
            }
            '"' | '\'' => {
                it.next();
                let mut v = String::new();
                loop {
                    match it.next() {
                        None => break,
                        Some(q) if q == c => break,
                        Some('\n') => return None, // a bad string
                        Some('\\') => {
                            if let Some(e) = it.next() {
                                v.push(e);
                            }
                        }
                        Some(o) => v.push(o),
                    }
                }
                out.push(Tok::Str(v));
            }
            _ => {
                let mut w = String::new();
                while let Some(&d) = it.peek() {
                    if d.is_ascii_whitespace() || matches!(d, ',' | '/' | '"' | '\'') {
                        break;
                    }
                    w.push(d);
                    it.next();
                }
                out.push(Tok::Word(w));
            }
        }
    }
    Some(out)
}

/// A number with a unit suffix: `12px`, `.5em`, `1e1px`, `50%`. `None` when not one.
fn split_number(w: &str) -> Option<(f64, &str)> {
    let b = w.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    let digits_start = i;
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    if i < b.len() && b[i] == b'.' {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
    }
    if i == digits_start || (i == digits_start + 1 && b[digits_start] == b'.') {
        return None;
    }
    // An exponent only when digits follow it (so `1em` is 1 with the unit `em`).
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    let v: f64 = w[..i].parse().ok()?;
    Some((v, &w[i..]))
}

/// A `font-size` word in px, or `None`. Negative sizes are invalid.
fn parse_size(w: &str) -> Option<f64> {
    let lower = w.to_ascii_lowercase();
    let keyword = match lower.as_str() {
        "xx-small" => Some(9.0),
        "x-small" => Some(10.0),
        "small" => Some(13.0),
        "medium" => Some(16.0),
        "large" => Some(18.0),
        "x-large" => Some(24.0),
        "xx-large" => Some(32.0),
        "xxx-large" => Some(48.0),
        "larger" => Some(EM_BASE_PX * 1.2),
        "smaller" => Some(EM_BASE_PX / 1.2),
        _ => None,
    };
    if keyword.is_some() {
        return keyword;
    }
    let (v, unit) = split_number(&lower)?;
    let px = match unit {
        "px" => v,
        "pt" => v * 4.0 / 3.0,
        "pc" => v * 16.0,
        "in" => v * 96.0,
        "cm" => v * 96.0 / 2.54,
        "mm" => v * 96.0 / 25.4,
        "q" => v * 96.0 / 101.6,
        "em" | "rem" => v * EM_BASE_PX,
        "ex" | "ch" => v * EM_BASE_PX / 2.0,
        "%" => v * EM_BASE_PX / 100.0,
        // A unitless 0 is a valid length; other unitless numbers are not.
        "" if v == 0.0 => 0.0,
        _ => return None,
    };
    (px >= 0.0 && px.is_finite()).then_some(px)
}

/// True for a CSS identifier: no leading digit, nor `-` followed by a digit.
fn is_ident(w: &str) -> bool {
    let mut cs = w.chars();
    let first = match cs.next() {
        Some('-') => cs.next(),
        c => c,
    };
    match first {
        Some(c) if c.is_ascii_digit() => false,
        Some(c) => {
            (c.is_alphabetic() || c == '_' || c == '-' || !c.is_ascii())
                && w.chars()
                    .all(|c| c.is_alphanumeric() || c == '_' || c == '-' || !c.is_ascii())
        }
        None => false,
    }
}

/// Words that may not name a family unquoted.
fn reserved(w: &str) -> bool {
    ["inherit", "initial", "unset", "default", "revert"]
        .iter()
        .any(|r| r.eq_ignore_ascii_case(w))
}

fn parse_families(toks: &[Tok]) -> Option<Vec<Family>> {
    let mut out = Vec::new();
    for part in toks.split(|t| *t == Tok::Comma) {
        let f = match part {
            [Tok::Str(s)] => Family::Named(s.clone()),
            [Tok::Word(w)] if !reserved(w) && is_ident(w) => match Generic::from_ident(w) {
                Some(g) => Family::Generic(g),
                None => Family::Named(w.clone()),
            },
            words if !words.is_empty() => {
                let mut names = Vec::new();
                for t in words {
                    match t {
                        Tok::Word(w) if is_ident(w) && !reserved(w) => names.push(w.as_str()),
                        _ => return None,
                    }
                }
                Family::Named(names.join(" "))
            }
            _ => return None,
        };
        out.push(f);
    }
    (!out.is_empty()).then_some(out)
}

impl FontSpec {
    /// Parses the `font` shorthand; `None` when the browser would ignore the assignment.
    pub fn parse(css: &str) -> Option<FontSpec> {
        let toks = tokenize(css)?;
        let mut spec = FontSpec::default();
        let (mut style, mut variant, mut weight, mut stretch) = (false, false, false, false);
        let mut prefix = 0;
        let mut i = 0;
        // Style, variant, weight, stretch: each once, in any order, `normal` for any of them.
        let size = loop {
            let Some(Tok::Word(w)) = toks.get(i) else {
                return None;
            };
            i += 1;
            let l = w.to_ascii_lowercase();
            if prefix < 4 {
                prefix += 1;
                let seen = match l.as_str() {
                    "normal" => continue,
                    "italic" | "oblique" => {
                        spec.italic = true;
                        &mut style
                    }
                    "small-caps" => {
                        spec.small_caps = true;
                        &mut variant
                    }
                    "bold" | "bolder" | "lighter" => {
                        spec.weight = if l == "lighter" { 100 } else { 700 };
                        &mut weight
                    }
                    "ultra-condensed" | "extra-condensed" | "condensed" | "semi-condensed"
                    | "semi-expanded" | "expanded" | "extra-expanded" | "ultra-expanded" => {
                        &mut stretch
                    }
                    _ => match l.parse::<f64>() {
                        Ok(n)
                            if (1.0..=1000.0).contains(&n)
                                && l.bytes().all(|b| b.is_ascii_digit() || b == b'.') =>
                        {
                            spec.weight = n as u16;
                            &mut weight
                        }
                        _ => {
                            prefix = 4;
                            i -= 1;
                            continue;
                        }
                    },
                };
                if *seen {
                    return None;
                }
                *seen = true;
                continue;
            }
            break parse_size(w)?;
        };
        spec.size = size;
        if toks.get(i) == Some(&Tok::Slash) {
            match toks.get(i + 1) {
                Some(Tok::Word(_)) => i += 2,
                _ => return None,
            }
        }
        spec.families = parse_families(&toks[i..])?;
        Some(spec)
    }

    /// The string `x.font` returns for this font (Chrome's serialisation).
    pub fn to_css(&self) -> String {
        let mut s = String::new();
        if self.italic {
            s.push_str("italic ");
        }
        match self.weight {
            400 => {}
            700 => s.push_str("bold "),
            w => {
                s.push_str(&w.to_string());
                s.push(' ');
            }
        }
        if self.small_caps {
            s.push_str("small-caps ");
        }
        s.push_str(&six_digits(self.size));
        s.push_str("px");
        for (k, f) in self.families.iter().enumerate() {
            s.push_str(if k == 0 { " " } else { ", " });
            match f {
                Family::Generic(g) => s.push_str(g.name()),
                Family::Named(n) if n.contains(' ') || n.is_empty() => {
                    s.push('"');
                    s.push_str(n);
                    s.push('"');
                }
                Family::Named(n) => s.push_str(n),
            }
        }
        s
    }
}

/// A number with at most six significant digits, trailing zeros dropped (`113.386`, `12.5`).
fn six_digits(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let digits = 6 - 1 - v.abs().log10().floor() as i32;
    let s = format!("{:.*}", digits.max(0) as usize, v);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn round_trip(css: &str) -> Option<String> {
        FontSpec::parse(css).map(|f| f.to_css())
    }

    #[test]
    fn serialises_as_chrome() {
        // Each pair measured with @napi-rs/canvas (Chrome's getter), em at 16 px instead of 10.
        for (input, want) in [
            ("bold 40px Arial", "bold 40px Arial"),
            ("99px sans-serif", "99px sans-serif"),
            ("italic 2em serif", "italic 32px serif"),
            ("40px monospace", "40px monospace"),
            ("40px \"Times New Roman\"", "40px \"Times New Roman\""),
            ("12px Times New Roman", "12px \"Times New Roman\""),
            ("12px 'Arial'", "12px Arial"),
            ("12px ARIAL", "12px ARIAL"),
            ("BOLD 12PX ARIAL", "bold 12px ARIAL"),
            (
                "italic bold 12px/30px Georgia, serif",
                "italic bold 12px Georgia, serif",
            ),
            ("12pt Arial", "16px Arial"),
            ("1in Arial", "96px Arial"),
            ("oblique 12px Arial", "italic 12px Arial"),
            ("300 12px Arial", "300 12px Arial"),
            ("condensed 12px Arial", "12px Arial"),
            ("12px  Arial ,  serif", "12px Arial, serif"),
            ("normal normal normal normal 12px a", "12px a"),
            (
                "italic small-caps bold condensed 12px a",
                "italic bold small-caps 12px a",
            ),
            ("bolder 12px a", "bold 12px a"),
            ("lighter 12px a", "100 12px a"),
            ("1000 12px a", "1000 12px a"),
            ("12.5px a", "12.5px a"),
            ("1e1px a", "10px a"),
            ("x-large a", "24px a"),
            ("12px / 2 a", "12px a"),
            ("12px  SANS-SERIF", "12px sans-serif"),
            ("3cm a", "113.386px a"),
            ("10mm a", "37.7953px a"),
            ("0px Arial", "0px Arial"),
            ("9em\"", "144px \"\""),
            ("50% a", "8px a"),
        ] {
            assert_eq!(round_trip(input).as_deref(), Some(want), "{input}");
        }
    }

    #[test]
    fn rejects_what_chrome_rejects() {
        for bad in [
            "",
            "10px",
            "bold",
            "Arial",
            "-1px Arial",
            "12px serif,",
            "12px ,serif",
            "bold bold 12px a",
            "1001 12px a",
            "inherit",
            "12px inherit",
            "12px initial",
            "12px \"a\" b",
            "12px a \"b\"",
            "12px 5a",
            "12 Arial",
            "12px/ Arial",
            "italic italic 12px a",
        ] {
            assert_eq!(FontSpec::parse(bad), None, "{bad:?}");
        }
    }

    #[test]
    fn fields() {
        let f = FontSpec::parse("italic bold 99px Arial, \"DejaVu Sans\", serif").unwrap();
        assert!(f.italic && !f.small_caps);
        assert_eq!((f.weight, f.size), (700, 99.0));
        assert_eq!(
            f.families,
            vec![
                Family::Named("Arial".into()),
                Family::Named("DejaVu Sans".into()),
                Family::Generic(Generic::Serif)
            ]
        );
        assert_eq!(FontSpec::default().to_css(), "10px sans-serif");
        assert_eq!(six_digits(226.77165354), "226.772");
        assert_eq!(six_digits(0.5), "0.5");
        assert_eq!(six_digits(1234567.0), "1234567");
    }
}
