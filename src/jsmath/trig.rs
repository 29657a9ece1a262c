//! V8's trigonometry (`src/base/ieee754.cc`, the fdlibm port Node 20 runs): `sin`, `cos`,
//! `tan`, their kernels on [-π/4, π/4] and `__ieee754_rem_pio2`'s small and medium ranges
//! (arguments past 2^19·π/2 are reduced in [`super::large`]).

use super::large::rem_pio2_large;
use super::{hi, lo, with_low};

/// fdlibm's coefficients and splits of π/2, shared with the AVX2 lanes that compute the same
/// functions operation for operation (`photon::models::chains_x4`).
pub(crate) mod k {
    // `__kernel_sin`'s ½ and polynomial.
    pub const HALF: f64 = 5.00000000000000000000e-01;
    pub const S1: f64 = -1.66666666666666324348e-01;
    pub const S2: f64 = 8.33333333332248946124e-03;
    pub const S3: f64 = -1.98412698298579493134e-04;
    pub const S4: f64 = 2.75573137070700676789e-06;
    pub const S5: f64 = -2.50507602534068634195e-08;
    pub const S6: f64 = 1.58969099521155010221e-10;
    // `__kernel_cos`'s polynomial.
    pub const C1: f64 = 4.16666666666666019037e-02;
    pub const C2: f64 = -1.38888888888741095749e-03;
    pub const C3: f64 = 2.48015872894767294178e-05;
    pub const C4: f64 = -2.75573143513906633035e-07;
    pub const C5: f64 = 2.08757232129817482790e-09;
    pub const C6: f64 = -1.13596475577881948265e-11;
    // `__ieee754_rem_pio2`'s 2/π and the three two-part splits of π/2.
    pub const INVPIO2: f64 = 6.36619772367581382433e-01;
    pub const PIO2_1: f64 = 1.57079632673412561417e+00;
    pub const PIO2_1T: f64 = 6.07710050650619224932e-11;
    pub const PIO2_2: f64 = 6.07710050630396597660e-11;
    pub const PIO2_2T: f64 = 2.02226624879595063154e-21;
    pub const PIO2_3: f64 = 2.02226624871116645580e-21;
    pub const PIO2_3T: f64 = 8.47842766036889956997e-32;
}
use k::*;

/// fdlibm's `__kernel_sin(x, y, iy)` on [-π/4, π/4].
#[inline]
fn kernel_sin(x: f64, y: f64, iy: i32) -> f64 {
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

/// fdlibm's `__ieee754_rem_pio2` for finite `x`: `x - n·π/2` as `(n, y0, y1)`.
#[inline]
fn rem_pio2(x: f64) -> (i32, f64, f64) {
    let hx = hi(x);
    let ix = hx & 0x7FFF_FFFF;
    if ix <= 0x3FE9_21FB {
        return (0, x, 0.0);
    }
    if ix < 0x4002_D97C {
        // |x| < 3π/4: n = ±1
        return if hx > 0 {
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
        };
    }
    if ix > 0x4139_21FB {
        return rem_pio2_large(x);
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
    if hx < 0 {
        (-n, -y0, -y1)
    } else {
        (n, y0, y1)
    }
}

/// fdlibm's `__kernel_tan(x, y, iy)` on [-π/4, π/4]: `tan(x + y)` for `iy = 1`, `-1/tan(x + y)`
/// for `iy = -1` (the division done carefully, to better than 2 ulp).
fn kernel_tan(mut x: f64, mut y: f64, iy: i32) -> f64 {
    const T: [f64; 13] = [
        3.33333333333334091986e-01,
        1.33333333333201242699e-01,
        5.39682539762260521377e-02,
        2.18694882948595424599e-02,
        8.86323982359930005737e-03,
        3.59207910759131235356e-03,
        1.45620945432529025516e-03,
        5.88041240820264096874e-04,
        2.46463134818469906812e-04,
        7.81794442939557092300e-05,
        7.14072491382608190305e-05,
        -1.85586374855275456654e-05,
        2.59073051863633712884e-05,
    ];
    const PIO4: f64 = 7.85398163397448278999e-01;
    const PIO4LO: f64 = 3.06161699786838301793e-17;
    let hx = hi(x);
    let ix = hx & 0x7FFF_FFFF;
    if ix < 0x3E30_0000 && x as i32 == 0 {
        // |x| < 2^-28
        if ((ix as u32 | lo(x)) | (iy + 1) as u32) == 0 {
            return 1.0 / x.abs();
        }
        if iy == 1 {
            return x;
        }
        // -1 / (x + y), carefully
        let w = x + y;
        let z = with_low(w, 0);
        let v = y - (z - x);
        let a = -1.0 / w;
        let t = with_low(a, 0);
        let s = 1.0 + t * z;
        return t + a * (s + t * v);
    }
    let big = ix >= 0x3FE5_9428; // |x| >= 0.6744: tan(π/4 - y) instead
    if big {
        if hx < 0 {
            x = -x;
            y = -y;
        }
        let z = PIO4 - x;
        let w = PIO4LO - y;
        x = z + w;
        y = 0.0;
    }
    let z = x * x;
    let w = z * z;
    let r = T[1] + w * (T[3] + w * (T[5] + w * (T[7] + w * (T[9] + w * T[11]))));
    let v = z * (T[2] + w * (T[4] + w * (T[6] + w * (T[8] + w * (T[10] + w * T[12])))));
    let s = z * x;
    let mut r = y + z * (s * (r + v) + y);
    r += T[0] * s;
    let w = x + r;
    if big {
        let v = iy as f64;
        let sign = (1 - ((hx >> 30) & 2)) as f64;
        return sign * (v - 2.0 * (x - (w * w / (w + v) - r)));
    }
    if iy == 1 {
        return w;
    }
    // -1 / (x + r), accurately
    let z = with_low(w, 0);
    let v = r - (z - x);
    let a = -1.0 / w;
    let t = with_low(a, 0);
    let s = 1.0 + t * z;
    t + a * (s + t * v)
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
    let (n, y0, y1) = rem_pio2(x);
    match n & 3 {
        0 => kernel_sin(y0, y1, 1),
        1 => kernel_cos(y0, y1),
        2 => -kernel_sin(y0, y1, 1),
        _ => -kernel_cos(y0, y1),
    }
}

/// `Math.cos(x)` as V8 computes it.
pub fn cos(x: f64) -> f64 {
    let ix = hi(x) & 0x7FFF_FFFF;
    if ix <= 0x3FE9_21FB {
        return kernel_cos(x, 0.0);
    }
    if ix >= 0x7FF0_0000 {
        return f64::NAN;
    }
    let (n, y0, y1) = rem_pio2(x);
    match n & 3 {
        0 => kernel_cos(y0, y1),
        1 => -kernel_sin(y0, y1, 1),
        2 => -kernel_cos(y0, y1),
        _ => kernel_sin(y0, y1, 1),
    }
}

/// `Math.tan(x)` as V8 computes it.
pub fn tan(x: f64) -> f64 {
    let ix = hi(x) & 0x7FFF_FFFF;
    if ix <= 0x3FE9_21FB {
        return kernel_tan(x, 0.0, 1);
    }
    if ix >= 0x7FF0_0000 {
        return f64::NAN;
    }
    let (n, y0, y1) = rem_pio2(x);
    kernel_tan(y0, y1, 1 - ((n & 1) << 1)) // 1 for even n, -1 for odd
}
