//! fdlibm's reduction of huge arguments, `|x| > 2^19·π/2`, as V8's `src/base/ieee754.cc`
//! (Node 20) does it: the large branch of `__ieee754_rem_pio2` and `__kernel_rem_pio2` at
//! `prec = 2` (`jk = 4`), which multiplies `x` by as many 24-bit chunks of 2/π as its exponent
//! needs, so that `x - n·π/2` keeps 64+ bits even for `x` near `f64::MAX`.
//!
//! musl (and so the `libm` crate) reduces the same way but at `prec = 1` and with its own
//! kernels; on such arguments its `sin` and `cos` differ from V8's in the last bit about 0.7% of
//! the time.

use super::{hi, lo};

/// 2/π in 24-bit chunks: `IPIO2[i]` is bits `24·i` to `24·i + 23` after the binary point
/// (fdlibm's `two_over_pi`, enough for any double).
const IPIO2: [i32; 66] = [
    0xA2F983, 0x6E4E44, 0x1529FC, 0x2757D1, 0xF534DD, 0xC0DB62, 0x95993C, 0x439041, 0xFE5163,
    0xABDEBB, 0xC561B7, 0x246E3A, 0x424DD2, 0xE00649, 0x2EEA09, 0xD1921C, 0xFE1DEB, 0x1CB129,
    0xA73EE8, 0x8235F5, 0x2EBB44, 0x84E99C, 0x7026B4, 0x5F7E41, 0x3991D6, 0x398353, 0x39F49C,
    0x845F8B, 0xBDF928, 0x3B1FF8, 0x97FFDE, 0x05980F, 0xEF2F11, 0x8B5A0A, 0x6D1F6D, 0x367ECF,
    0x27CB09, 0xB74F46, 0x3F669E, 0x5FEA2D, 0x7527BA, 0xC7EBE5, 0xF17B3D, 0x0739F7, 0x8A5292,
    0xEA6BFB, 0x5FB11F, 0x8D5D08, 0x560330, 0x46FC7B, 0x6BABF0, 0xCFBC20, 0x9AF436, 0x1DA9E3,
    0x91615E, 0xE61B08, 0x659985, 0x5F14A0, 0x68408D, 0xFFD880, 0x4D7327, 0x310606, 0x1556CA,
    0x73A8C9, 0x60E27B, 0xC08C6B,
];

/// π/2 cut into 24-bit chunks (fdlibm's `PIo2`).
const PIO2: [f64; 8] = [
    1.57079625129699707031e+00, /* 0x3FF921FB, 0x40000000 */
    7.54978941586159635335e-08, /* 0x3E74442D, 0x00000000 */
    5.39030252995776476554e-15, /* 0x3CF84698, 0x80000000 */
    3.28200341580791294123e-22, /* 0x3B78CC51, 0x60000000 */
    1.27065575308067607349e-29, /* 0x39F01B83, 0x80000000 */
    1.22933308981111328932e-36, /* 0x387A2520, 0x40000000 */
    2.73370053816464559624e-44, /* 0x36E38222, 0x80000000 */
    2.16741683877804819444e-51, /* 0x3569F31D, 0x00000000 */
];

const TWO24: f64 = 16777216.0;
const TWON24: f64 = 5.96046447753906250000e-08;

/// `x - n·π/2` as `(n, y0, y1)` with `y0 + y1` in [-π/4, π/4], for finite `|x| > 2^19·π/2`
/// (the large branch of fdlibm's `__ieee754_rem_pio2`).
pub(super) fn rem_pio2_large(x: f64) -> (i32, f64, f64) {
    let hx = hi(x);
    let ix = hx & 0x7FFF_FFFF;
    // z = scalbn(|x|, -(ilogb(x) - 23)), split into three 24-bit integers
    let e0 = (ix >> 20) - 1046;
    let mut z = f64::from_bits(((((ix - (e0 << 20)) as u32) as u64) << 32) | lo(x) as u64);
    let mut tx = [0.0; 3];
    for t in tx.iter_mut().take(2) {
        *t = (z as i32) as f64;
        z = (z - *t) * TWO24;
    }
    tx[2] = z;
    let mut nx = 3;
    while tx[nx - 1] == 0.0 {
        nx -= 1;
    }
    let (n, y0, y1) = kernel_rem_pio2(&tx[..nx], e0);
    if hx < 0 {
        (-n, -y0, -y1)
    } else {
        (n, y0, y1)
    }
}

/// fdlibm's `__kernel_rem_pio2(x, y, e0, nx, 2, two_over_pi)`: the last three bits of `n` and
/// `y0 + y1 = x·2^e0 - n·π/2`, where `x` holds `nx` 24-bit chunks (the first scaled by `2^e0`).
#[allow(clippy::needless_range_loop)] // indexed as fdlibm is, to compare line by line
fn kernel_rem_pio2(x: &[f64], e0: i32) -> (i32, f64, f64) {
    const JK: usize = 4; // init_jk[prec = 2]
    const JP: usize = JK;
    let jx = x.len() - 1;
    let jv = ((e0 - 3) / 24).max(0) as usize;
    let mut q0 = e0 - 24 * (jv as i32 + 1);

    let (mut f, mut q, mut fq) = ([0.0f64; 20], [0.0f64; 20], [0.0f64; 20]);
    let mut iq = [0i32; 20];
    // f[0..=jx+jk] = ipio2[jv-jx..=jv+jk], zero before the table's start
    for (i, fi) in f.iter_mut().enumerate().take(jx + JK + 1) {
        let j = jv as isize - jx as isize + i as isize;
        *fi = if j < 0 { 0.0 } else { IPIO2[j as usize] as f64 };
    }
    let product = |f: &[f64; 20], i: usize| {
        let mut fw = 0.0;
        for j in 0..=jx {
            fw += x[j] * f[jx + i - j];
        }
        fw
    };
    for i in 0..=JK {
        q[i] = product(&f, i);
    }

    let mut jz = JK;
    let (mut n, mut ih, mut z);
    loop {
        // distill q[] into iq[], reversed
        z = q[jz];
        let mut i = 0;
        let mut j = jz;
        while j > 0 {
            let fw = ((TWON24 * z) as i32) as f64;
            iq[i] = (z - TWO24 * fw) as i32;
            z = q[j - 1] + fw;
            i += 1;
            j -= 1;
        }
        // n, and z the fraction
        z = libm::scalbn(z, q0);
        z -= 8.0 * (z * 0.125).floor();
        n = z as i32;
        z -= n as f64;
        ih = 0;
        if q0 > 0 {
            // iq[jz-1] holds bits of n
            let i = iq[jz - 1] >> (24 - q0);
            n += i;
            iq[jz - 1] -= i << (24 - q0);
            ih = iq[jz - 1] >> (23 - q0);
        } else if q0 == 0 {
            ih = iq[jz - 1] >> 23;
        } else if z >= 0.5 {
            ih = 2;
        }
        if ih > 0 {
            // q > 0.5: take 1 - q
            n += 1;
            let mut carry = 0;
            for v in iq.iter_mut().take(jz) {
                let j = *v;
                if carry == 0 {
                    if j != 0 {
                        carry = 1;
                        *v = 0x100_0000 - j;
                    }
                } else {
                    *v = 0xFF_FFFF - j;
                }
            }
            match q0 {
                1 => iq[jz - 1] &= 0x7F_FFFF,
                2 => iq[jz - 1] &= 0x3F_FFFF,
                _ => {}
            }
            if ih == 2 {
                z = 1.0 - z;
                if carry != 0 {
                    z -= libm::scalbn(1.0, q0);
                }
            }
        }
        // recompute with more terms of 2/π when everything past jk cancelled
        if z == 0.0 && iq[JK..jz].iter().all(|&v| v == 0) {
            let mut k = 1;
            while JK >= k && iq[JK - k] == 0 {
                k += 1;
            }
            for i in jz + 1..=jz + k {
                f[jx + i] = IPIO2[jv + i] as f64;
                q[i] = product(&f, i);
            }
            jz += k;
            continue;
        }
        break;
    }

    // chop off zero terms, or split z into 24-bit chunks
    if z == 0.0 {
        jz -= 1;
        q0 -= 24;
        while iq[jz] == 0 {
            jz -= 1;
            q0 -= 24;
        }
    } else {
        z = libm::scalbn(z, -q0);
        if z >= TWO24 {
            let fw = ((TWON24 * z) as i32) as f64;
            iq[jz] = (z - TWO24 * fw) as i32;
            jz += 1;
            q0 += 24;
            iq[jz] = fw as i32;
        } else {
            iq[jz] = z as i32;
        }
    }

    // the chunks as doubles, then times π/2
    let mut fw = libm::scalbn(1.0, q0);
    for i in (0..=jz).rev() {
        q[i] = fw * iq[i] as f64;
        fw *= TWON24;
    }
    for i in (0..=jz).rev() {
        let mut fw = 0.0;
        let mut k = 0;
        while k <= JP && k <= jz - i {
            fw += PIO2[k] * q[i + k];
            k += 1;
        }
        fq[jz - i] = fw;
    }

    // compress fq[] into y0 + y1 (prec 2)
    let mut fw = 0.0;
    for i in (0..=jz).rev() {
        fw += fq[i];
    }
    let y0 = if ih == 0 { fw } else { -fw };
    let mut fw = fq[0] - fw;
    for v in &fq[1..=jz] {
        fw += v;
    }
    let y1 = if ih == 0 { fw } else { -fw };
    (n & 7, y0, y1)
}
