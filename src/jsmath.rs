//! `Math.sin` as Node's V8 computes it, bit for bit: V8's own port of fdlibm
//! (`src/base/ieee754.cc`: `sin`, `__kernel_sin`, `__kernel_cos`, `__ieee754_rem_pio2`).
//!
//! Why not the `libm` crate: it comes from musl, which shares fdlibm's lineage but rewrote the
//! argument reduction (`__rem_pio2` rounds `x·2/π` differently and special-cases small
//! multiples of π/2) and the cosine kernel (no `qx` correction). Measured on 40000 arguments
//! the photon dweet passes to `S` (values near 1e5), `libm::sin` differs from Node 20's
//! `Math.sin` in the last bit 373 times (0.9%), and the system's glibc `sin` (what `f64::sin`
//! calls) 1346 times (3.4%), being correctly rounded where fdlibm is not. The dweet's PRNG
//! multiplies `sin` by 1e4 and feeds it back into the next position, so one last-bit
//! difference changes every photon after it: the faithful model needs V8's exact function.
//! (`tests/photon_js.rs` checks this one against Node on every argument the dweet uses.)
//!
//! Arguments past 2^19·π/2 (≈ 823550) need fdlibm's multi-word reduction, which is not ported:
//! they go to `libm::sin`, whose large-argument reduction is the same fdlibm algorithm. The
//! dweet at scale 1 never gets there (its arguments stay below 1.4e5).

/// High word of a double.
#[inline]
fn hi(x: f64) -> i32 {
    (x.to_bits() >> 32) as i32
}

/// fdlibm's `__kernel_sin(x, y, iy)` on [-π/4, π/4].
#[inline]
fn kernel_sin(x: f64, y: f64, iy: i32) -> f64 {
    const HALF: f64 = 5.00000000000000000000e-01;
    const S1: f64 = -1.66666666666666324348e-01;
    const S2: f64 = 8.33333333332248946124e-03;
    const S3: f64 = -1.98412698298579493134e-04;
    const S4: f64 = 2.75573137070700676789e-06;
    const S5: f64 = -2.50507602534068634195e-08;
    const S6: f64 = 1.58969099521155010221e-10;
    let ix = hi(x) & 0x7FFF_FFFF;
    if ix < 0x3E40_0000 && x as i32 == 0 {
        return x;
    }
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    if iy == 0 {
        x + v * (S1 + z * r)
    } else {
        x - ((z * (HALF * y - v * r) - y) - v * S1)
    }
}

/// fdlibm's `__kernel_cos(x, y)` on [-π/4, π/4], with its `qx` correction for |x| > 0.3.
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = 4.16666666666666019037e-02;
    const C2: f64 = -1.38888888888741095749e-03;
    const C3: f64 = 2.48015872894767294178e-05;
    const C4: f64 = -2.75573143513906633035e-07;
    const C5: f64 = 2.08757232129817482790e-09;
    const C6: f64 = -1.13596475577881948265e-11;
    let ix = hi(x) & 0x7FFF_FFFF;
    if ix < 0x3E40_0000 && x as i32 == 0 {
        return 1.0;
    }
    let z = x * x;
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    if ix < 0x3FD3_3333 {
        1.0 - (0.5 * z - (z * r - x * y))
    } else {
        let qx = if ix > 0x3FE9_0000 {
            0.28125
        } else {
            f64::from_bits(((ix - 0x0020_0000) as u32 as u64) << 32)
        };
        let iz = 0.5 * z - qx;
        let a = 1.0 - qx;
        a - (iz - (z * r - x * y))
    }
}

/// High words of n·π/2 for n = 1..32 (fdlibm's `npio2_hw`).
const NPIO2_HW: [i32; 32] = [
    0x3FF921FB, 0x400921FB, 0x4012D97C, 0x401921FB, 0x401F6A7A, 0x4022D97C, 0x4025FDBB, 0x402921FB,
    0x402C463A, 0x402F6A7A, 0x4031475C, 0x4032D97C, 0x40346B9C, 0x4035FDBB, 0x40378FDB, 0x403921FB,
    0x403AB41B, 0x403C463A, 0x403DD85A, 0x403F6A7A, 0x40407E4C, 0x4041475C, 0x4042106C, 0x4042D97C,
    0x4043A28C, 0x40446B9C, 0x404534AC, 0x4045FDBB, 0x4046C6CB, 0x40478FDB, 0x404858EB, 0x404921FB,
];

/// fdlibm's `__ieee754_rem_pio2` for |x| up to 2^19·π/2: `x - n·π/2` as `y0 + y1`, and n.
/// `None` past that range.
#[inline]
fn rem_pio2(x: f64) -> Option<(i32, f64, f64)> {
    const INVPIO2: f64 = 6.36619772367581382433e-01;
    const PIO2_1: f64 = 1.57079632673412561417e+00;
    const PIO2_1T: f64 = 6.07710050650619224932e-11;
    const PIO2_2: f64 = 6.07710050630396597660e-11;
    const PIO2_2T: f64 = 2.02226624879595063154e-21;
    const PIO2_3: f64 = 2.02226624871116645580e-21;
    const PIO2_3T: f64 = 8.47842766036889956997e-32;
    let hx = hi(x);
    let ix = hx & 0x7FFF_FFFF;
    if ix <= 0x3FE9_21FB {
        return Some((0, x, 0.0));
    }
    if ix < 0x4002_D97C {
        // |x| < 3π/4: n = ±1
        return Some(if hx > 0 {
            let mut z = x - PIO2_1;
            if ix != 0x3FF9_21FB {
                let y0 = z - PIO2_1T;
                (1, y0, (z - y0) - PIO2_1T)
            } else {
                z -= PIO2_2;
                let y0 = z - PIO2_2T;
                (1, y0, (z - y0) - PIO2_2T)
            }
        } else {
            let mut z = x + PIO2_1;
            if ix != 0x3FF9_21FB {
                let y0 = z + PIO2_1T;
                (-1, y0, (z - y0) + PIO2_1T)
            } else {
                z += PIO2_2;
                let y0 = z + PIO2_2T;
                (-1, y0, (z - y0) + PIO2_2T)
            }
        });
    }
    if ix > 0x4139_21FB {
        return None;
    }
    let t = x.abs();
    let n = (t * INVPIO2 + 0.5) as i32;
    let fnn = n as f64;
    let mut r = t - fnn * PIO2_1;
    let mut w = fnn * PIO2_1T;
    let y0;
    if n < 32 && ix != NPIO2_HW[(n - 1) as usize] {
        y0 = r - w;
    } else {
        let j = ix >> 20;
        let mut y = r - w;
        let i = j - ((hi(y) >> 20) & 0x7FF);
        if i > 16 {
            let t = r;
            w = fnn * PIO2_2;
            r = t - w;
            w = fnn * PIO2_2T - ((t - r) - w);
            y = r - w;
            let i = j - ((hi(y) >> 20) & 0x7FF);
            if i > 49 {
                let t = r;
                w = fnn * PIO2_3;
                r = t - w;
                w = fnn * PIO2_3T - ((t - r) - w);
                y = r - w;
            }
        }
        y0 = y;
    }
    let y1 = (r - y0) - w;
    Some(if hx < 0 { (-n, -y0, -y1) } else { (n, y0, y1) })
}

/// `Math.sin(x)` as V8 computes it.
pub fn sin(x: f64) -> f64 {
    let ix = hi(x) & 0x7FFF_FFFF;
    if ix <= 0x3FE9_21FB {
        return kernel_sin(x, 0.0, 0);
    }
    if ix >= 0x7FF0_0000 {
        return f64::NAN;
    }
    match rem_pio2(x) {
        Some((n, y0, y1)) => match n & 3 {
            0 => kernel_sin(y0, y1, 1),
            1 => kernel_cos(y0, y1),
            2 => -kernel_sin(y0, y1, 1),
            _ => -kernel_cos(y0, y1),
        },
        None => libm::sin(x),
    }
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
        assert_eq!(sin(1e7), libm::sin(1e7)); // the large-argument fallback
    }
}
