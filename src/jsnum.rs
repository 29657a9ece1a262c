//! JavaScript's number semantics that ports need: ToInt32 (`|0`, `~~`, `>>`), ToUint32 (`>>>`)
//! and `Number.prototype.toString()`. `Math.*` is in [`crate::jsmath`].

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
