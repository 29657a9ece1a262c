//! Every `Math` function a dweet calls, as a chosen engine computes it: [`MathProfile`]
//! (Chromium, Firefox or Node 20; see profile.rs for what each reproduces and where that was
//! checked). Below, the pure-Rust ports they are built from.
//!
//! `Math.sin`, `Math.cos`, `Math.tan` and `Math.pow` (also `**`) as Node's V8 computes them,
//! bit for bit: V8's own port of fdlibm (`src/base/ieee754.cc` as Node 20 ships it, V8 11.3:
//! `sin`, `cos`, `tan`, `__kernel_sin`, `__kernel_cos`, `__kernel_tan`,
//! `__ieee754_rem_pio2`, `__kernel_rem_pio2`, `pow`) in `trig`, `large` and
//! `pow`. NaN and ±∞ arguments give what Node gives (NaN for the trigonometry,
//! ECMAScript's table for pow); nothing here panics.
//!
//! Why not the `libm` crate: it comes from musl, which shares fdlibm's lineage but rewrote the
//! argument reduction (`__rem_pio2` rounds `x·2/π` differently and special-cases small
//! multiples of π/2; huge arguments are reduced at lower precision) and the cosine kernel (no
//! `qx` correction); its `pow` is musl's too. Nor the C library (`f64::sin`, `f64::powf`, what
//! QuickJS calls): glibc is correctly rounded where fdlibm is not. `tests/js/jsmath_node.rs`
//! measures it on 150k arguments per function spread over the ranges dweets use: `libm`
//! differs from Node 20 in the last bit on 1097 `sin`, 1171 `cos`, 1 `tan` and 5044 `pow`
//! results, glibc on 4053, 4023, 4405 and 11259; this module on none. Dweets that feed a
//! result back (the photon dweet's PRNG multiplies `sin` by 1e4 and uses it as the next
//! position; chaotic `C`/`T` feedback loops) amplify one last-bit difference into a different
//! picture, so the faithful models and the JS engine need V8's exact functions.
//! (`tests/photon/js.rs` also checks `sin` against Node on every argument the photon dweet
//! uses.) `src/js/driver.js` binds these as `Math.sin`, `Math.cos`, `Math.tan`, `Math.pow`;
//! the engine's `**` operator is still QuickJS's, which calls the C library's `pow` directly
//! (`OP_pow` in quickjs.c, with no hook rquickjs exposes).

// The constants are written as fdlibm prints them (decimal with the intended hex in mind), so
// they can be checked against ieee754.cc line by line; some are close to `std::f64::consts`
// values and must stay fdlibm's own.
#![allow(clippy::excessive_precision, clippy::approx_constant)]

pub mod fdlibm;
mod large;
mod pow;
mod profile;
mod trig;

pub use pow::pow;
pub use profile::{MathProfile, UnknownProfile, UNARY};
pub(crate) use trig::k as trig_constants;
pub use trig::{cos, sin, tan};

/// High word of a double.
#[inline]
fn hi(x: f64) -> i32 {
    (x.to_bits() >> 32) as i32
}

/// Low word of a double.
#[inline]
fn lo(x: f64) -> u32 {
    x.to_bits() as u32
}

/// `x` with its low word replaced (fdlibm's `SET_LOW_WORD`).
#[inline]
fn with_low(x: f64, low: u32) -> f64 {
    f64::from_bits((x.to_bits() & 0xFFFF_FFFF_0000_0000) | low as u64)
}

/// `x` with its high word replaced (fdlibm's `SET_HIGH_WORD`).
#[inline]
fn with_high(x: f64, high: i32) -> f64 {
    f64::from_bits((x.to_bits() & 0xFFFF_FFFF) | ((high as u32 as u64) << 32))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values_and_a_known_difference_from_libm() {
        assert_eq!(sin(0.0), 0.0);
        assert!(sin(f64::NAN).is_nan() && sin(f64::INFINITY).is_nan());
        assert_eq!(sin(-0.5), -sin(0.5));
        // Node 20: Math.sin(68754.5736856364) = -0.7300955887555254, libm gives ...255.
        let v = 68754.5736856364;
        assert_eq!(sin(v), -0.7300955887555254);
        assert_eq!(libm::sin(v), -0.7300955887555255);
        // Close to the true sine everywhere in the dweet's range.
        for i in 0..100_000 {
            let x = i as f64 * 1.37 + 0.001;
            assert!((sin(x) - x.sin()).abs() <= 2.0 * f64::EPSILON, "{x}");
        }
    }

    #[test]
    fn huge_arguments_reduce_as_fdlibm_does() {
        // Node 20's bits, past 2^19·π/2 where __kernel_rem_pio2 takes over.
        let cases = [
            (
                823551.0,
                0.9724260310972327,
                0.23321152210918683,
                4.169716926087188,
            ),
            (
                1e7,
                0.4205477931907825,
                -0.9072703861817396,
                -0.46353082785018906,
            ),
            (
                1e22,
                -0.8522008497671888,
                0.523214785395139,
                -1.628778225606899,
            ),
            (
                -1e300,
                0.8178819121159085,
                -0.5753861119575491,
                -1.4214488238747245,
            ),
            (
                2f64.powi(1023),
                0.563127779850884,
                -0.8263698346141479,
                -0.6814476476066215,
            ),
            (
                f64::MAX,
                0.004961954789184062,
                -0.9999876894265599,
                -0.004962015874444895,
            ),
            (
                6.463388499014624e128,
                0.2920735799399217,
                0.9563958510476078,
                0.30538984419473686,
            ),
            // a multiple of π/2 past the medium range: the reduction keeps the tiny remainder
            (
                std::f64::consts::PI * 1048576.0,
                -1.284135242062735e-10,
                1.0,
                -1.284135242062735e-10,
            ),
        ];
        for (x, s, c, t) in cases {
            assert_eq!((sin(x), cos(x), tan(x)), (s, c, t), "{x}");
        }
        // musl's reduction and kernels give the other neighbour here.
        assert_eq!(libm::cos(6.463388499014624e128), 0.9563958510476079);
    }

    /// Same bits (NaN equal to NaN, 0 not equal to -0).
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    #[test]
    fn cos_and_tan_special_values_as_node_20_gives_them() {
        let inf = f64::INFINITY;
        let pi = std::f64::consts::PI;
        let cases: &[(fn(f64) -> f64, f64, f64)] = &[
            (cos, 0.0, 1.0),
            (cos, -0.0, 1.0),
            (cos, 1e-300, 1.0),
            (cos, 5e-324, 1.0),
            (cos, pi / 2.0, 6.123233995736766e-17),
            (cos, 1e5, -0.9993608074382124),
            (cos, -1e4, -0.9521553682590148),
            (tan, 0.0, 0.0),
            (tan, -0.0, -0.0),
            (tan, 1e-300, 1e-300),
            (tan, -5e-324, -5e-324),
            (tan, pi / 2.0, 16331239353195370.0),
            (tan, 3.0 * pi / 2.0, 5443746451065123.0),
            (tan, -pi / 4.0, -0.9999999999999999),
            (tan, 0.7, 0.8422883804630794),
            (tan, -0.7, -0.8422883804630794),
            (tan, 1e5, -0.035771662952898776),
        ];
        for &(f, x, want) in cases {
            assert!(same(f(x), want), "f({x}) = {} want {want}", f(x));
        }
        for v in [f64::NAN, inf, -inf] {
            assert!(cos(v).is_nan() && tan(v).is_nan(), "{v}");
        }
        // Odd and even, everywhere in the medium range.
        for i in 0..20_000 {
            let x = i as f64 * 41.37 + 0.3;
            assert!(same(cos(-x), cos(x)) && same(tan(-x), -tan(x)), "{x}");
            assert!((cos(x) - x.cos()).abs() <= 2.0 * f64::EPSILON, "{x}");
        }
        // The doubles nearest multiples of π/2 (π, and 10^6·π/2 past the medium range).
        assert!(same(sin(pi), 1.2246467991473532e-16) && same(cos(pi), -1.0));
        assert!(same(cos(1e6 * pi / 2.0), 1.0));
        assert!(same(sin(1e6 * pi / 2.0), -1.1159560906804355e-10));
        assert!(same(sin(-0.0), -0.0));
    }

    #[test]
    fn pow_special_values_as_node_20_gives_them() {
        let (inf, nan) = (f64::INFINITY, f64::NAN);
        let cases = [
            (nan, 0.0, 1.0),
            (nan, -0.0, 1.0),
            (2.0, nan, nan),
            (nan, 1.0, nan),
            (1.0, inf, nan),
            (-1.0, -inf, nan),
            (0.5, inf, 0.0),
            (0.5, -inf, inf),
            (2.0, inf, inf),
            (-8.0, 1.0 / 3.0, nan),
            (-2.0, 0.5, nan),
            (-0.0, 0.5, 0.0),
            (-inf, 0.5, inf),
            (-0.0, -1.0, -inf),
            (-0.0, -2.0, inf),
            (-0.0, 3.0, -0.0),
            (-inf, 3.0, -inf),
            (-inf, 2.0, inf),
            (-inf, -3.0, -0.0),
            (2.0, -1074.0, 5e-324),
            (3.0, -537.0, 6.107819800401453e-257),
            (2.0, 1024.0, inf),
            (0.5, 1075.0, 0.0),
            (10.0, -3.0, 0.001),
            (10.0, 308.0, 1e308),
            (10.0, 309.0, inf),
            (1.0000001, 1e10, inf),
            (0.1, 2.5, 0.00316227766016838),
            (-3.0, 3.0, -27.0),
            (-3.0, 4.0, 81.0),
            (2.0, 0.5, std::f64::consts::SQRT_2),
            (7.0, -1.0, 1.0 / 7.0),
        ];
        for (x, y, want) in cases {
            assert!(
                same(pow(x, y), want),
                "{x} ** {y} = {} want {want}",
                pow(x, y)
            );
        }
    }

    #[test]
    fn pow_differs_from_the_c_library_where_node_does() {
        // Node 20's bits; glibc's pow (f64::powf, what QuickJS-NG calls) rounds these correctly.
        let cases = [
            (
                39.95910882949829,
                4.0,
                2549547.901457698,
                2549547.9014576976,
            ),
            (
                1303.858757019043,
                -0.722090482711792,
                0.005630172092043648,
                0.005630172092043647,
            ),
            (
                9695.717096328735,
                1.108733892440796,
                26306.089232068938,
                26306.089232068935,
            ),
        ];
        for (x, y, v8, glibc) in cases {
            assert_eq!(pow(x, y), v8, "{x} ** {y}");
            assert_eq!(x.powf(y), glibc, "{x} ** {y} (glibc)");
        }
    }

    /// Within `ulps` units in the last place (or both non-finite/zero alike).
    fn close(a: f64, b: f64, ulps: u64) -> bool {
        if a.is_nan() || b.is_nan() || a.is_infinite() || b.is_infinite() || a == 0.0 || b == 0.0 {
            return same(a, b) || (a == 0.0 && b == 0.0) || (a.abs() < 1e-300 && b.abs() < 1e-300);
        }
        a.signum() == b.signum() && a.to_bits().abs_diff(b.to_bits()) <= ulps
    }

    #[test]
    fn any_bit_pattern_gives_a_sane_result_without_panicking() {
        // Random doubles of every exponent (subnormals, NaN payloads, infinities included).
        let mut r = 0x2545_F491_4F6C_DD1Du64;
        let mut next = || {
            r ^= r << 13;
            r ^= r >> 7;
            r ^= r << 17;
            f64::from_bits(r)
        };
        for _ in 0..200_000 {
            let (x, y) = (next(), next());
            let (s, c, t) = (sin(x), cos(x), tan(x));
            if x.is_finite() {
                assert!(s.abs() <= 1.0 && c.abs() <= 1.0 && !t.is_nan(), "{x:e}");
                assert!(close(s, x.sin(), 1) && close(c, x.cos(), 1), "{x:e}");
                assert!(close(t, x.tan(), 2), "{x:e}");
            } else {
                assert!(s.is_nan() && c.is_nan() && t.is_nan(), "{x}");
            }
            // pow: C's pow except for ECMAScript's (±1) ** ±∞ and 1 ** NaN.
            let p = pow(x, y);
            if x.abs() == 1.0 && !y.is_finite() {
                assert!(p.is_nan());
            } else {
                assert!(
                    close(p, x.powf(y), 1),
                    "{x:e} ** {y:e} = {p:e}, C {:e}",
                    x.powf(y)
                );
            }
            // and exponents a dweet would use, on bases of every size
            let yi = (y.to_bits() % 41) as f64 - 20.0;
            let yf = yi / 7.0;
            assert!(close(pow(x, yi), x.powf(yi), 1), "{x:e} ** {yi}");
            assert!(close(pow(x, yf), x.powf(yf), 1), "{x:e} ** {yf}");
        }
    }
}
