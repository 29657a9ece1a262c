//! JavaScript's number operators for ported dweets: the one definition of ToInt32 and ToUint32,
//! and what `~~x`, `x|0`, `&`, `^`, `<<`, `>>`, `>>>`, `**`, `&&`/`||` on numbers, truthiness,
//! `Math.round`, `Math.min`/`max` and the engine's seeded `Math.random` come to in Rust.
//!
//! | JavaScript | Rust |
//! |---|---|
//! | `~~x`, `x\|0` | `to_int32(x) as f64` (or [`bor`]`(x, 0.0)`) |
//! | `a\|b`, `a&b`, `a^b` | [`bor`], [`band`], [`bxor`] |
//! | `a<<b`, `a>>b`, `a>>>b` | [`shl`], [`shr`], [`ushr`] |
//! | `~a` | [`bnot`] |
//! | `a%b` | `a % b` (Rust's `%` on f64 is JavaScript's: the sign of `a`) |
//! | `a**b` | [`pow_op`] (the engine's `**`, under the Math profile, as `Math.pow`) |
//! | `if(a)`, `a?b:c` | [`truthy`]`(a)` (0, -0 and NaN are false) |
//! | `Math.round`, `Math.min`, `Math.max` | [`round`], [`min`], [`max`] |
//! | `Math.random()` | [`JsRandom::next`] (mulberry32, as the engine seeds it) |
//!
//! ```
//! use dweet::{to_int32, jsnum::{bor, shr, truthy}};
//! assert_eq!(to_int32(-3.7), -3); // ~~-3.7
//! assert_eq!(bor(2147483648.0 + 5.0, 0.0), -2147483643.0); // (2**31+5)|0
//! assert_eq!(shr(-9.0, 1.0), -5.0);
//! assert!(!truthy(f64::NAN));
//! ```

/// The fill rules `x.fill('evenodd')` chooses between.
pub use crate::canvas::FillRule;
/// `Number.prototype.toString()`: the name ported code uses ([`js_number_to_string`]).
pub use js_number_to_string as to_string;

/// JavaScript's ToInt32 (the `|0` and `~` operators): truncate toward zero, wrap modulo 2^32.
///
/// NaN and the infinities become 0.
#[inline]
pub fn to_int32(v: f64) -> i32 {
    if v.abs() < 2147483648.0 {
        return v as i32; // truncation toward zero; NaN fails the test and goes the slow way
    }
    if !v.is_finite() {
        return 0;
    }
    let t = v.trunc();
    let m = t.rem_euclid(4294967296.0);
    (m as u64 as u32) as i32
}

/// JavaScript's ToUint32 (the `>>>` operator).
pub fn to_uint32(v: f64) -> u32 {
    to_int32(v) as u32
}

/// JavaScript's `Number.prototype.toString()` for an f64: the shortest digits that round-trip,
/// in plain notation for exponents from -7 to 20, exponential (`1e-7`, `1.5e+300`) outside it.
pub fn js_number_to_string(v: f64) -> String {
    if v.is_nan() {
        return "NaN".into();
    }
    if v.is_infinite() {
        return if v > 0.0 {
            "Infinity".into()
        } else {
            "-Infinity".into()
        };
    }
    if v == 0.0 {
        return "0".into(); // -0 prints as 0 too
    }
    let sign = if v < 0.0 { "-" } else { "" };
    // Rust's `{:e}` gives the shortest round-trip digits: "1.2345e-7".
    let e = format!("{:e}", v.abs());
    let (mant, exp) = e.split_once('e').expect("{:e} always has an exponent");
    let exp: i32 = exp.parse().expect("exponent is an integer");
    let digits: String = mant.chars().filter(|c| *c != '.').collect();
    let k = digits.len() as i32; // number of significant digits
    let n = exp + 1; // position of the decimal point relative to the digits
    let body = if k <= n && n <= 21 {
        format!("{digits}{}", "0".repeat((n - k) as usize))
    } else if 0 < n && n <= 21 {
        format!("{}.{}", &digits[..n as usize], &digits[n as usize..])
    } else if -6 < n && n <= 0 {
        format!("0.{}{digits}", "0".repeat((-n) as usize))
    } else {
        let e = n - 1;
        let es = if e >= 0 {
            format!("+{e}")
        } else {
            e.to_string()
        };
        if k == 1 {
            format!("{digits}e{es}")
        } else {
            format!("{}.{}e{es}", &digits[..1], &digits[1..])
        }
    };
    format!("{sign}{body}")
}

/// `a | b`.
#[inline]
pub fn bor(a: f64, b: f64) -> f64 {
    (to_int32(a) | to_int32(b)) as f64
}

/// `a & b`.
#[inline]
pub fn band(a: f64, b: f64) -> f64 {
    (to_int32(a) & to_int32(b)) as f64
}

/// `a ^ b`.
#[inline]
pub fn bxor(a: f64, b: f64) -> f64 {
    (to_int32(a) ^ to_int32(b)) as f64
}

/// `~a`.
#[inline]
pub fn bnot(a: f64) -> f64 {
    (!to_int32(a)) as f64
}

/// `a << b` (the shift count is taken mod 32).
#[inline]
pub fn shl(a: f64, b: f64) -> f64 {
    to_int32(a).wrapping_shl(to_uint32(b) & 31) as f64
}

/// `a >> b`.
#[inline]
pub fn shr(a: f64, b: f64) -> f64 {
    (to_int32(a) >> (to_uint32(b) & 31)) as f64
}

/// `a >>> b`.
#[inline]
pub fn ushr(a: f64, b: f64) -> f64 {
    (to_uint32(a) >> (to_uint32(b) & 31)) as f64
}

/// The `**` operator under the thread's Math profile ([`crate::MathProfile::current`]), as
/// the JavaScript engine computes it: the profile's `Math.pow` (glibc's pow under the default
/// `chromium` profile, V8's fdlibm pow under `node20`), with ECMAScript's NaN cases.
#[inline]
pub fn pow_op(a: f64, b: f64) -> f64 {
    crate::jsmath::MathProfile::current().pow(a, b)
}

/// JavaScript's ToBoolean for a number: false for 0, -0 and NaN.
#[inline]
pub fn truthy(v: f64) -> bool {
    v != 0.0 && !v.is_nan()
}

/// A boolean as a number (`true` is 1 in arithmetic).
#[inline]
pub fn num(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

/// `Math.round`: the nearest integer, halves toward +∞ (`Math.round(-2.5)` is -2), -0 kept.
pub fn round(v: f64) -> f64 {
    if !v.is_finite() || v.fract() == 0.0 {
        return v;
    }
    let r = (v + 0.5).floor();
    if r == 0.0 && v < 0.0 {
        -0.0
    } else if v > 0.0 && v < 0.5 {
        0.0
    } else {
        r
    }
}

/// `Math.sign`: -1, 1, or the argument itself for ±0 and NaN.
pub fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        v
    }
}

/// `Math.min` of two numbers: NaN if either is, and -0 below +0.
pub fn min(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else if a == b {
        if a.is_sign_negative() {
            a
        } else {
            b
        }
    } else if a < b {
        a
    } else {
        b
    }
}

/// `Math.max` of two numbers: NaN if either is, and +0 above -0.
pub fn max(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else if a == b {
        if a.is_sign_positive() {
            a
        } else {
            b
        }
    } else if a > b {
        a
    } else {
        b
    }
}

/// The engine's `Math.random`: mulberry32 with the engine's seed (`src/js/prelude.js`), so a
/// port that draws the same numbers in the same order matches `dweet verify` (seed 0) exactly.
/// The site's own `Math.random` is not seeded; no port can match it.
#[derive(Debug, Clone)]
pub struct JsRandom {
    a: i32,
}

impl JsRandom {
    /// The generator as the engine seeds it.
    pub fn new(seed: u32) -> Self {
        JsRandom { a: seed as i32 }
    }

    /// The next number in [0, 1).
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> f64 {
        self.a = self.a.wrapping_add(0x6D2B79F5);
        let a = self.a;
        let mut t = (a ^ ((a as u32) >> 15) as i32).wrapping_mul(1 | a);
        t = t.wrapping_add((t ^ ((t as u32) >> 7) as i32).wrapping_mul(61 | t)) ^ t;
        ((t ^ ((t as u32) >> 14) as i32) as u32) as f64 / 4294967296.0
    }
}

#[cfg(test)]
mod helper_tests {
    use super::*;

    #[test]
    fn int32_conversions_are_javascripts() {
        assert_eq!(to_int32(f64::NAN), 0);
        assert_eq!(to_int32(f64::INFINITY), 0);
        assert_eq!(to_int32(-3.7), -3);
        assert_eq!(to_int32(300.9), 300);
        assert_eq!(to_int32(2147483648.0 + 5.0), -2147483643);
        assert_eq!(to_int32(4294967296.0 + 7.0), 7);
        assert_eq!(to_int32(-0.5), 0);
        assert_eq!(to_int32(1e300), 0);
        assert_eq!(to_int32(-2147483648.0), i32::MIN);
        assert_eq!(to_int32(2147483647.9), i32::MAX);
        assert_eq!(to_uint32(-1.0), u32::MAX);
        assert_eq!(ushr(-1.0, 0.0), 4294967295.0);
        assert_eq!(shl(1.0, 33.0), 2.0);
        assert_eq!(shl(1.0, 31.0), -2147483648.0);
        assert_eq!(bnot(bnot(-7.9)), -7.0);
        assert_eq!(bxor(5.0, 3.0), 6.0);
        assert_eq!(band(-1.0, 255.5), 255.0);
    }

    #[test]
    fn math_helpers_are_javascripts() {
        assert_eq!(round(2.5), 3.0);
        assert_eq!(round(-2.5), -2.0);
        assert!(round(-0.2).is_sign_negative());
        assert_eq!(round(0.49999999999999994), 0.0);
        assert_eq!(min(0.0, -0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(max(-0.0, 0.0).to_bits(), 0.0f64.to_bits());
        assert!(min(1.0, f64::NAN).is_nan());
        assert!(pow_op(1.0, f64::INFINITY).is_nan());
        assert_eq!(pow_op(2.0, 10.0), 1024.0);
        // Under node20, `**` is V8's pow, which differs from the C library's now and then.
        let (x, y) = (0..400)
            .map(|i| (i as f64 * 0.731 + 0.5, (i % 13) as f64 * 0.37 - 2.0))
            .find(|&(x, y)| crate::jsmath::pow(x, y) != x.powf(y))
            .expect("a pair where V8 and glibc differ");
        let before = crate::MathProfile::Node20.set_current();
        let node20 = pow_op(x, y);
        before.set_current();
        assert_eq!(node20, crate::jsmath::pow(x, y));
        assert_eq!(pow_op(x, y), crate::MathProfile::current().pow(x, y));
        assert!(truthy(-1.0) && !truthy(-0.0) && !truthy(0.0));
    }

    #[cfg(feature = "js")]
    #[test]
    fn js_random_is_the_engines() {
        let js = crate::js::JsDweet::new("", Default::default()).unwrap();
        let text = js
            .eval_string("JSON.stringify([Math.random(),Math.random(),Math.random()])")
            .unwrap();
        let want: Vec<f64> = serde_json::from_str(&text).unwrap();
        let mut r = JsRandom::new(0);
        let got: Vec<f64> = (0..3).map(|_| r.next()).collect();
        assert_eq!(got, want);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn int32_like_js_on_both_sides_of_the_fast_path() {
        // Inside the fast path's range and just past it, as JavaScript gives them.
        for (v, want) in [
            (0.5, 0),
            (-0.5, 0),
            (-1.5, -1),
            (2147483647.9, 2147483647),
            (-2147483648.5, -2147483648),
            (2147483648.0, -2147483648),
            (1e10, 1410065408),
            (-3e9, 1294967296),
            (f64::NAN, 0),
            (f64::INFINITY, 0),
        ] {
            assert_eq!(to_int32(v), want, "{v}");
        }
    }

    #[test]
    fn int32_like_js() {
        assert_eq!(to_int32(f64::NAN), 0);
        assert_eq!(to_int32(f64::INFINITY), 0);
        assert_eq!(to_int32(-3.7), -3);
        assert_eq!(to_int32(300.9), 300);
        assert_eq!(to_int32(2147483648.0 + 5.0), -2147483643);
        assert_eq!(to_int32(4294967296.0 + 7.0), 7);
        assert_eq!(to_int32(-0.5), 0);
        assert_eq!(to_int32(1e300), 0);
    }

    #[test]
    fn numbers_print_like_js() {
        let cases = [
            (0.5, "0.5"),
            (1.0, "1"),
            (1e-7, "1e-7"),
            (1.5e-7, "1.5e-7"),
            (0.000001, "0.000001"),
            (1e21, "1e+21"),
            (1e20, "100000000000000000000"),
            (123.456, "123.456"),
            (-0.0, "0"),
            (-2.5, "-2.5"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-Infinity"),
            (0.1 + 0.2, "0.30000000000000004"),
            (1e300, "1e+300"),
        ];
        for (v, s) in cases {
            assert_eq!(js_number_to_string(v), s, "{v:e}");
        }
    }
}
