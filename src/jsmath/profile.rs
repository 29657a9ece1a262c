//! Math profiles: whose `Math` a dweet sees. The same dweet gives different pictures in
//! different browsers when it feeds a last-bit difference back into its state, so the runtime
//! reproduces one engine's functions bit for bit, chosen by [`MathProfile`]: the JavaScript
//! engine's `Math.*` (bound per engine at its start) and the ports' `S`, `C`, `T` (which read the
//! thread's [`MathProfile::current`]).
//!
//! What each profile computes, measured on this project's Linux machines (x86-64, glibc 2.36,
//! Node v20.20.2) by `node tests/harness/browser/math.mjs` and checked by `tests/browser/math.rs`
//! against the real engines:
//! - [`MathProfile::Chromium`] (Debian's Chromium 156.0.8078.159, checked 2026-12-23): the host
//!   C library for every function but three. On Linux with glibc that is Chromium's own libm,
//!   bit for bit, whichever build (FMA or not) glibc picks for the CPU, since Chromium calls the
//!   same library in its own process. The three: `cbrt` (correctly rounded, as CORE-MATH's port
//!   in the `libm` crate is), `hypot` (V8's) and `sqrt` (IEEE, everywhere). On macOS, Windows
//!   or musl the host's libm is another one, and these functions follow it, not Chromium.
//! - [`MathProfile::Chromium148`] (Debian's Chromium 148.0.7778.167, checked 2026-12-17, the
//!   build some machines here carry): Node 20's functions except `sin` and `cos` (V8's copy of
//!   glibc's generic C code, built without FMA), `pow` (the C library's, with ECMAScript's NaN
//!   for (±1) ** ±∞ and ** NaN) and `tanh` (the C library's). On an x86-64 CPU with FMA, glibc
//!   2.36 picks its FMA build of `sin`/`cos`, which differs from that Chromium's on about 0.06%
//!   of arguments (51 of 80 000).
//! - [`MathProfile::Node20`]: V8 11.3's fdlibm port for everything ([`super::sin`] ...
//!   [`super::pow`], [`super::fdlibm`], and the `libm` crate where musl kept fdlibm's code), and
//!   V8's `Math.hypot` (scaled, Kahan-summed). Pure Rust: the same bits on every platform.
//! - [`MathProfile::Firefox`] (Firefox ESR 140 and 153): fdlibm as FreeBSD's msun carries it:
//!   `sin`, `cos`, `tan` and `log10` from the `libm` crate (musl's msun port), `pow` as
//!   SpiderMonkey's `ecmaPow` (repeated squaring for whole exponents, `sqrt` for ±½, else the C
//!   library's `pow`), `hypot` as SpiderMonkey's, and Node 20's functions for the rest.
//!
//! The choice is a plain value: the runner and the JavaScript engine read it when they start, and
//! a profile never changes what a dweet draws in the middle of a run.

use std::cell::Cell;
use std::fmt;
use std::str::FromStr;

/// Whose `Math` to reproduce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MathProfile {
    /// Today's Chromium (Debian's 156 on Linux): the default, since most visitors use it.
    #[default]
    Chromium,
    /// Debian's Chromium 148, whose V8 still carried fdlibm for most functions.
    Chromium148,
    /// Firefox ESR (140 on Linux).
    Firefox,
    /// Node 20's V8 (11.3): fdlibm throughout, the same bits on every platform.
    Node20,
}

/// A one-argument `Math` function, as the JavaScript bindings name them.
pub const UNARY: [&str; 20] = [
    "sin", "cos", "tan", "exp", "log", "atan", "asin", "acos", "sinh", "cosh", "tanh", "asinh",
    "acosh", "atanh", "cbrt", "log2", "log10", "expm1", "log1p", "sqrt",
];

thread_local! {
    static CURRENT: Cell<MathProfile> = const { Cell::new(MathProfile::Chromium) };
}

/// The host C library's functions where a profile reproduces them (glibc on Linux; elsewhere
/// the platform's libm through Rust's std, what a browser there would call).
mod host {
    /// `host!(name(args) => std fallback, ...)`: for each, the C library's function `name`.
    macro_rules! host {
        ($($name:ident($($a:ident),+) => $std:path),* $(,)?) => {
            #[cfg(all(target_os = "linux", target_env = "gnu"))]
            mod c {
                extern "C" {
                    $(pub fn $name($($a: f64),+) -> f64;)*
                }
            }
            $(
                #[doc = concat!("The C library's `", stringify!($name), "`.")]
                #[inline]
                pub fn $name($($a: f64),+) -> f64 {
                    #[cfg(all(target_os = "linux", target_env = "gnu"))]
                    // SAFETY: glibc's libm functions are pure functions of their arguments.
                    return unsafe { c::$name($($a),+) };
                    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
                    return $std($($a),+);
                }
            )*
        };
    }
    host!(
        sin(x) => f64::sin, cos(x) => f64::cos, tan(x) => f64::tan, exp(x) => f64::exp,
        log(x) => f64::ln, atan(x) => f64::atan, asin(x) => f64::asin, acos(x) => f64::acos,
        sinh(x) => f64::sinh, cosh(x) => f64::cosh, tanh(x) => f64::tanh, asinh(x) => f64::asinh,
        acosh(x) => f64::acosh, atanh(x) => f64::atanh, log2(x) => f64::log2,
        log10(x) => f64::log10, expm1(x) => f64::exp_m1, log1p(x) => f64::ln_1p,
        pow(x, y) => f64::powf, atan2(y, x) => f64::atan2,
    );
}

/// ECMAScript's `Number::exponentiate` around a C `pow`: NaN for a NaN exponent and for
/// (±1) ** ±∞, where C gives 1.
#[inline]
fn ecma_pow(x: f64, y: f64, c_pow: fn(f64, f64) -> f64) -> f64 {
    if y.is_nan() || (!y.is_finite() && x.abs() == 1.0) {
        f64::NAN
    } else {
        c_pow(x, y)
    }
}

/// Firefox's pow, as measured: x·x, x·x·x and (x·x)·(x·x) for the exponents 2, 3 and 4 (its
/// JIT's strength reduction), `sqrt` for ±½ of a finite non-zero base, ECMAScript's NaN cases,
/// else the C library's `pow`.
fn firefox_pow(x: f64, y: f64) -> f64 {
    if y == 2.0 {
        return x * x;
    }
    if y == 3.0 {
        return x * x * x;
    }
    if y == 4.0 {
        let z = x * x;
        return z * z;
    }
    if y.is_nan() || (!y.is_finite() && x.abs() == 1.0) {
        return f64::NAN;
    }
    if y == 0.0 {
        return 1.0;
    }
    if x.is_finite() && x != 0.0 {
        if y == 0.5 {
            return x.sqrt();
        }
        if y == -0.5 {
            return 1.0 / x.sqrt();
        }
    }
    host::pow(x, y)
}

/// FreeBSD msun's `e_hypot.c` (fdlibm's), which SpiderMonkey calls for two arguments.
fn msun_hypot(x: f64, y: f64) -> f64 {
    use super::{hi, lo, with_high};
    let mut ha = hi(x) & 0x7FFF_FFFF;
    let mut hb = hi(y) & 0x7FFF_FFFF;
    let (mut a, mut b) = if hb > ha {
        std::mem::swap(&mut ha, &mut hb);
        (y, x)
    } else {
        (x, y)
    };
    a = a.abs();
    b = b.abs();
    if ha - hb > 0x3C0_0000 {
        return a + b;
    }
    let mut k: i32 = 0;
    if ha > 0x5F30_0000 {
        if ha >= 0x7FF0_0000 {
            let mut w = (x + 0.0).abs() - (y + 0.0).abs();
            if ((ha & 0xF_FFFF) as u32 | lo(a)) == 0 {
                w = a;
            }
            if ((hb ^ 0x7FF0_0000) as u32 | lo(b)) == 0 {
                w = b;
            }
            return w;
        }
        ha -= 0x2580_0000;
        hb -= 0x2580_0000;
        k += 600;
        a = with_high(a, ha);
        b = with_high(b, hb);
    }
    if hb < 0x20B0_0000 {
        if hb <= 0x000F_FFFF {
            if (hb as u32 | lo(b)) == 0 {
                return a;
            }
            let t1 = f64::from_bits(0x7FD0_0000u64 << 32);
            b *= t1;
            a *= t1;
            k -= 1022;
            ha = hi(a);
            hb = hi(b);
        } else {
            ha += 0x2580_0000;
            hb += 0x2580_0000;
            k -= 600;
            a = with_high(a, ha);
            b = with_high(b, hb);
        }
    }
    let mut w = a - b;
    if w > b {
        let t1 = f64::from_bits((ha as u32 as u64) << 32);
        let t2 = a - t1;
        w = (t1 * t1 - (b * (-b) - t2 * (a + t1))).sqrt();
    } else {
        a += a;
        let y1 = f64::from_bits((hb as u32 as u64) << 32);
        let y2 = b - y1;
        let t1 = f64::from_bits(((ha + 0x0010_0000) as u32 as u64) << 32);
        let t2 = a - t1;
        w = (t1 * y1 - (w * (-w) - (t1 * y2 + t2 * b))).sqrt();
    }
    if k != 0 {
        f64::from_bits((((1023 + k) << 20) as u32 as u64) << 32) * w
    } else {
        w
    }
}

/// msun's `__ldexp_exp(x, -1)`: exp(x)/2 without overflowing, for x in [log(DBL_MAX), 710.48].
fn msun_half_exp(x: f64) -> f64 {
    const K: i32 = 1799;
    const KLN2: f64 = 1246.97177782734161156;
    let mut e = super::fdlibm::exp(x - KLN2);
    let hx = super::hi(e);
    let ex = (hx >> 20) - (0x3FF + 1023) + K;
    e = super::with_high(e, (hx & 0xF_FFFF) | ((0x3FF + 1023) << 20));
    let scale = f64::from_bits((((0x3FF + ex - 1) << 20) as u32 as u64) << 32);
    e * scale
}

/// Firefox's cosh and sinh: fdlibm's, except msun's `__ldexp_exp` between log(DBL_MAX) and
/// the overflow threshold.
fn firefox_cosh(x: f64) -> f64 {
    let ax = x.abs();
    if (709.782712893384..=710.4758600739439).contains(&ax) {
        return msun_half_exp(ax);
    }
    super::fdlibm::cosh(x)
}

/// See [`firefox_cosh`].
fn firefox_sinh(x: f64) -> f64 {
    let ax = x.abs();
    if (709.782712893384..=710.4758600739439).contains(&ax) {
        let h = msun_half_exp(ax);
        return if x < 0.0 { -h } else { h };
    }
    super::fdlibm::sinh(x)
}

/// V8's `Math.hypot` (builtins-math.tq): ∞ if any argument is ±∞, else NaN if any is NaN, else
/// the largest magnitude times the square root of a Kahan sum of the scaled squares.
fn v8_hypot(v: &[f64]) -> f64 {
    let mut max = 0.0f64;
    let mut nan = false;
    for &x in v {
        if x.is_nan() {
            nan = true;
        } else if x.abs() > max {
            max = x.abs();
        }
    }
    if max == f64::INFINITY {
        return f64::INFINITY;
    }
    if nan {
        return f64::NAN;
    }
    if max == 0.0 {
        return 0.0;
    }
    let (mut sum, mut comp) = (0.0f64, 0.0f64);
    for &x in v {
        let n = x.abs() / max;
        let summand = n * n - comp;
        let prelim = sum + summand;
        comp = (prelim - sum) - summand;
        sum = prelim;
    }
    sum.sqrt() * max
}

/// SpiderMonkey's `Math.hypot`: two arguments by msun's `hypot`, more by
/// a running scale and sum of squares (`hypot_step`); ∞ wins over NaN, as ECMAScript says.
fn firefox_hypot(v: &[f64]) -> f64 {
    if v.iter().any(|x| x.is_infinite()) {
        return f64::INFINITY;
    }
    if v.iter().any(|x| x.is_nan()) {
        return f64::NAN;
    }
    match v {
        [] => 0.0,
        [a] => a.abs(),
        [a, b] => msun_hypot(*a, *b),
        _ => {
            let (mut scale, mut sumsq) = (0.0f64, 1.0f64);
            for &x in v {
                let a = x.abs();
                if scale < a {
                    sumsq = 1.0 + sumsq * (scale / a) * (scale / a);
                    scale = a;
                } else if scale != 0.0 {
                    sumsq += (a / scale) * (a / scale);
                }
            }
            if scale == 0.0 {
                0.0
            } else {
                scale * sumsq.sqrt()
            }
        }
    }
}

impl MathProfile {
    /// Every profile, the default first.
    pub const ALL: [MathProfile; 4] = [
        MathProfile::Chromium,
        MathProfile::Chromium148,
        MathProfile::Firefox,
        MathProfile::Node20,
    ];

    /// The name a setting uses: `chromium`, `chromium148`, `firefox`, `node20`.
    pub fn name(self) -> &'static str {
        match self {
            MathProfile::Chromium => "chromium",
            MathProfile::Chromium148 => "chromium148",
            MathProfile::Firefox => "firefox",
            MathProfile::Node20 => "node20",
        }
    }

    /// One line on what the profile reproduces.
    pub fn description(self) -> &'static str {
        match self {
            MathProfile::Chromium => "Chromium 156's Math (Linux): the C library's (glibc), a correctly rounded cbrt (the default)",
            MathProfile::Chromium148 => "Chromium 148's Math (Linux): fdlibm, with glibc's sin, cos, pow and tanh",
            MathProfile::Firefox => "Firefox 140 and 153's Math (Linux): msun's fdlibm, SpiderMonkey's pow and hypot",
            MathProfile::Node20 => "Node 20's V8 (11.3): fdlibm throughout, the same bits on every platform",
        }
    }

    /// The profile of that name, if there is one.
    pub fn from_name(name: &str) -> Option<MathProfile> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// The profile this thread's ports use for `S`, `C`, `T` (default [`MathProfile::Chromium`]).
    #[inline]
    pub fn current() -> MathProfile {
        CURRENT.with(Cell::get)
    }

    /// Makes `self` this thread's profile; returns the one it replaces.
    pub fn set_current(self) -> MathProfile {
        CURRENT.with(|c| c.replace(self))
    }

    /// Runs `f` with `self` as this thread's profile, then puts the old one back.
    pub fn scoped<R>(self, f: impl FnOnce() -> R) -> R {
        struct Restore(MathProfile);
        impl Drop for Restore {
            fn drop(&mut self) {
                self.0.set_current();
            }
        }
        let _restore = Restore(self.set_current());
        f()
    }

    /// `Math.sin`.
    #[inline]
    pub fn sin(self, x: f64) -> f64 {
        match self {
            MathProfile::Chromium | MathProfile::Chromium148 => host::sin(x),
            MathProfile::Firefox => libm::sin(x),
            MathProfile::Node20 => super::sin(x),
        }
    }

    /// `Math.cos`.
    #[inline]
    pub fn cos(self, x: f64) -> f64 {
        match self {
            MathProfile::Chromium | MathProfile::Chromium148 => host::cos(x),
            MathProfile::Firefox => libm::cos(x),
            MathProfile::Node20 => super::cos(x),
        }
    }

    /// `Math.tan`.
    #[inline]
    pub fn tan(self, x: f64) -> f64 {
        match self {
            MathProfile::Chromium => host::tan(x),
            MathProfile::Firefox => libm::tan(x),
            _ => super::tan(x),
        }
    }

    /// `Math.pow` and `**`.
    pub fn pow(self, x: f64, y: f64) -> f64 {
        match self {
            MathProfile::Chromium | MathProfile::Chromium148 => ecma_pow(x, y, host::pow),
            MathProfile::Firefox => firefox_pow(x, y),
            MathProfile::Node20 => super::pow(x, y),
        }
    }

    /// `Math.atan2(y, x)`.
    pub fn atan2(self, y: f64, x: f64) -> f64 {
        match self {
            MathProfile::Chromium => host::atan2(y, x),
            _ => libm::atan2(y, x),
        }
    }

    /// `Math.hypot` of any number of (already converted) arguments.
    pub fn hypot(self, v: &[f64]) -> f64 {
        match self {
            MathProfile::Firefox => firefox_hypot(v),
            _ => v8_hypot(v),
        }
    }

    /// `Math.tanh`.
    pub fn tanh(self, x: f64) -> f64 {
        match self {
            MathProfile::Chromium | MathProfile::Chromium148 => host::tanh(x),
            _ => super::fdlibm::tanh(x),
        }
    }

    /// `Math.log10`.
    pub fn log10(self, x: f64) -> f64 {
        match self {
            MathProfile::Chromium => host::log10(x),
            MathProfile::Firefox => libm::log10(x),
            _ => super::fdlibm::log10(x),
        }
    }

    /// The one-argument function `name` (one of [`UNARY`]) of this profile.
    pub fn unary(self, name: &str) -> Option<fn(f64) -> f64> {
        use super::fdlibm as f;
        use MathProfile::{Chromium, Chromium148};
        Some(match (self, name) {
            (Chromium, "sin") => host::sin,
            (Chromium, "cos") => host::cos,
            (Chromium, "tan") => host::tan,
            (Chromium, "exp") => host::exp,
            (Chromium, "log") => host::log,
            (Chromium, "atan") => host::atan,
            (Chromium, "asin") => host::asin,
            (Chromium, "acos") => host::acos,
            (Chromium, "sinh") => host::sinh,
            (Chromium, "cosh") => host::cosh,
            (Chromium, "tanh") => host::tanh,
            (Chromium, "asinh") => host::asinh,
            (Chromium, "acosh") => host::acosh,
            (Chromium, "atanh") => host::atanh,
            (Chromium, "log2") => host::log2,
            (Chromium, "log10") => host::log10,
            (Chromium, "expm1") => host::expm1,
            (Chromium, "log1p") => host::log1p,
            // Chromium 156's cbrt is correctly rounded (0 of 40 039 differ), as is CORE-MATH's,
            // which the libm crate ports.
            (Chromium, "cbrt") => libm::cbrt,
            (Chromium148, "sin") => host::sin,
            (Chromium148, "cos") => host::cos,
            (Chromium148, "tanh") => host::tanh,
            (MathProfile::Firefox, "sin") => libm::sin,
            (MathProfile::Firefox, "cos") => libm::cos,
            (MathProfile::Firefox, "tan") => libm::tan,
            (MathProfile::Firefox, "log10") => libm::log10,
            (MathProfile::Firefox, "sinh") => firefox_sinh,
            (MathProfile::Firefox, "cosh") => firefox_cosh,
            (_, "sin") => super::sin,
            (_, "cos") => super::cos,
            (_, "tan") => super::tan,
            (_, "tanh") => f::tanh,
            (_, "log10") => f::log10,
            (_, "exp") => f::exp,
            (_, "log") => f::log,
            (_, "atan") => libm::atan,
            (_, "asin") => libm::asin,
            (_, "acos") => libm::acos,
            (_, "sinh") => f::sinh,
            (_, "cosh") => f::cosh,
            (_, "asinh") => f::asinh,
            (_, "acosh") => f::acosh,
            (_, "atanh") => f::atanh,
            (_, "cbrt") => f::cbrt,
            (_, "log2") => libm::log2,
            (_, "expm1") => libm::expm1,
            (_, "log1p") => f::log1p,
            (_, "sqrt") => f64::sqrt,
            _ => return None,
        })
    }
}

impl fmt::Display for MathProfile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// An unknown profile name: its text lists the valid ones.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownProfile(pub String);

impl fmt::Display for UnknownProfile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = MathProfile::ALL.iter().map(|p| p.name()).collect();
        write!(
            f,
            "unknown browser profile {:?}; valid: {}",
            self.0,
            names.join(", ")
        )
    }
}

impl std::error::Error for UnknownProfile {}

impl FromStr for MathProfile {
    type Err = UnknownProfile;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        MathProfile::from_name(s).ok_or_else(|| UnknownProfile(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_list_the_valid_ones() {
        for p in MathProfile::ALL {
            assert_eq!(p.name().parse::<MathProfile>(), Ok(p));
            assert!(!p.description().is_empty());
            for f in UNARY {
                assert!(p.unary(f).is_some(), "{p} {f}");
            }
        }
        assert_eq!(MathProfile::default(), MathProfile::Chromium);
        let e = "safari".parse::<MathProfile>().unwrap_err().to_string();
        assert_eq!(
            e,
            "unknown browser profile \"safari\"; valid: chromium, chromium148, firefox, node20"
        );
    }

    #[test]
    fn the_current_profile_is_per_thread_and_scoped() {
        assert_eq!(MathProfile::current(), MathProfile::Chromium);
        MathProfile::Node20.scoped(|| {
            assert_eq!(MathProfile::current(), MathProfile::Node20);
            std::thread::spawn(|| assert_eq!(MathProfile::current(), MathProfile::Chromium))
                .join()
                .unwrap();
        });
        assert_eq!(MathProfile::current(), MathProfile::Chromium);
    }

    #[test]
    fn pow_follows_ecmascript_where_c_does_not() {
        for p in MathProfile::ALL {
            assert!(p.pow(1.0, f64::INFINITY).is_nan(), "{p}");
            assert!(p.pow(-1.0, f64::NEG_INFINITY).is_nan(), "{p}");
            assert!(p.pow(1.0, f64::NAN).is_nan(), "{p}");
            assert_eq!(p.pow(f64::NAN, 0.0), 1.0, "{p}");
            assert_eq!(p.pow(2.0, 10.0), 1024.0, "{p}");
            assert_eq!(p.hypot(&[3.0, 4.0]), 5.0, "{p}");
            assert_eq!(p.hypot(&[f64::NAN, f64::INFINITY]), f64::INFINITY, "{p}");
            assert!(p.hypot(&[f64::NAN, 1.0]).is_nan(), "{p}");
            assert_eq!(p.hypot(&[]), 0.0, "{p}");
        }
        // Firefox multiplies out the exponents 3 and 4: here one ulp from C's pow.
        let x = 5.67735381424427;
        assert_eq!(MathProfile::Firefox.pow(x, 4.0), (x * x) * (x * x));
        assert_ne!(MathProfile::Firefox.pow(x, 4.0), x.powf(4.0));
    }
}
