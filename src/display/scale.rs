//! The display's scale pass: tiny-skia's bilinear `draw_pixmap` of a scaled canvas over an
//! opaque background, computed the same way, bit for bit, but fast.
//!
//! tiny-skia runs a general pipeline per pixel (seed, transform, bilinear sampler with four
//! gathers, source-over, store). Here the parts that depend only on the column or the row are
//! done once per frame ([`taps`]), the source texels are converted to f32 once, and along a row
//! the output pixels between two source columns (15 of them at the photon dweet's 15x scale)
//! share their four texels, so they go four at a time through SSE, one register per channel.
//! Every lane does the same f32 operations in the same order as tiny-skia's highp stages,
//! which is what makes the result identical (tested in `display`'s tests against
//! [`super::render_frame_skia`]).

use rayon::prelude::*;
use tiny_skia::Pixmap;

/// `c / 255` as tiny-skia's `load_8888` computes it.
const FACTOR: f32 = 1.0 / 255.0;

/// Where one output column (or row) samples: the two source indices and their weights.
#[derive(Debug, Clone, Copy)]
struct Tap {
    i0: u32,
    i1: u32,
    w0: f32,
    w1: f32,
}

/// The taps of tiny-skia's highp bilinear sampler along one axis, for output pixels `0..n` of
/// a pattern scaled by `scale` over a source `len` pixels long: the pixel centre through the
/// inverse transform, `fract(x + 0.5)` for the weights, each sample clamped to the source as
/// its `gather` clamps, in the same f32 operations.
fn taps(n: u32, scale: f32, len: u32) -> Vec<Tap> {
    let inv = 1.0f32 / scale;
    let hi = f32::from_bits((len as f32).to_bits() - 1); // tiny-skia's ulp_sub
    (0..n)
        .map(|d| {
            let x = (d as f32 + 0.5) * inv;
            let fx = x + 0.5;
            let fx = fx - fx.trunc();
            let s0 = x + -0.5;
            let s1 = s0 + 1.0;
            let ix = |v: f32| v.max(0.0).min(hi) as u32;
            Tap {
                i0: ix(s0),
                i1: ix(s1),
                w0: 1.0 - fx,
                w1: fx,
            }
        })
        .collect()
}

/// What a frame's colour channels go through after the scale: nothing, a bit flip (the
/// `invert(1)` table is `255 - v`), or a table.
#[derive(Clone, Copy)]
enum Post<'a> {
    Xor(u32),
    Table(&'a [u8; 256]),
}

impl Post<'_> {
    #[inline(always)]
    fn apply(self, px: u32) -> u32 {
        match self {
            Post::Xor(m) => px ^ m,
            Post::Table(t) => {
                let [r, g, b, a] = px.to_le_bytes();
                u32::from_le_bytes([t[r as usize], t[g as usize], t[b as usize], a])
            }
        }
    }
}

/// The display's scale pass, exactly as tiny-skia's `draw_pixmap` with a scale transform and
/// bilinear filtering draws `src` source-over onto a layer filled with the opaque `bg`:
/// texels as `c / 255` in f32, the four taps accumulated in tiny-skia's order, `d·(1-a) + s`
/// for source-over, then clamped, times 255 and rounded to nearest even. Writes `w`-wide
/// RGBA rows into `out`, then `lut` (a per-channel filter table) on the colour channels if
/// given. Rows run in parallel on the global thread pool.
pub(super) fn scale_over(
    src: &Pixmap,
    scale: f32,
    bg: tiny_skia::ColorU8,
    lut: Option<&[u8; 256]>,
    out: &mut [u8],
    w: u32,
) {
    let (sw, sh) = (src.width(), src.height());
    let rows = (out.len() / 4 / w as usize) as u32;
    let cols = taps(w, scale, sw);
    let ys = taps(rows, scale, sh);
    let wx0: Vec<f32> = cols.iter().map(|t| t.w0).collect();
    let wx1: Vec<f32> = cols.iter().map(|t| t.w1).collect();
    // Runs of columns that read the same two source columns.
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (i, t) in cols.iter().enumerate() {
        match runs.last_mut() {
            Some((s, e)) if cols[*s].i0 == t.i0 && cols[*s].i1 == t.i1 => *e = i + 1,
            _ => runs.push((i, i + 1)),
        }
    }
    // The source rows the taps read, as f32 RGBA.
    let (lo, hi) = ys
        .iter()
        .fold((u32::MAX, 0), |(a, b), t| (a.min(t.i0), b.max(t.i1)));
    // Runs shorter than four pixels on average (a canvas shown smaller, or scaled by less
    // than 4) leave the run loop nothing to share: the rows then go four pixels at a time,
    // each with its own taps, reading the canvas bytes straight (no f32 copy of a big canvas).
    let gather = runs.len() * 4 > w as usize;
    // The largest source column any tap reads (checked once against each row's length).
    let max_tap = cols.iter().map(|t| t.i0.max(t.i1)).max().unwrap_or(0);
    let tex: Vec<[f32; 4]> = if gather {
        Vec::new()
    } else {
        src.pixels()[(lo * sw) as usize..((hi + 1) * sw) as usize]
            .iter()
            .map(|p| [p.red(), p.green(), p.blue(), p.alpha()].map(|c| c as f32 * FACTOR))
            .collect()
    };
    let bytes = src.data();
    let d = [bg.red(), bg.green(), bg.blue(), bg.alpha()].map(|c| c as f32 * FACTOR);
    let ident: [u8; 256] = std::array::from_fn(|i| i as u8);
    let lut = lut.unwrap_or(&ident);
    let post = if *lut == ident {
        Post::Xor(0)
    } else if lut.iter().enumerate().all(|(i, &v)| v == 255 - i as u8) {
        Post::Xor(0x00FF_FFFF)
    } else {
        Post::Table(lut)
    };
    out.par_chunks_mut(4 * w as usize)
        .zip(ys.par_iter())
        .for_each(|(row, ty)| {
            if gather {
                let line = |i: u32| &bytes[4 * (i * sw) as usize..][..4 * sw as usize];
                let rows = (line(ty.i0), line(ty.i1));
                let taps = (&cols[..], max_tap);
                if !gather_row(row, rows, taps, &wx0, &wx1, (ty.w0, ty.w1), d, post) {
                    gather_row_scalar(row, rows, &cols, &wx0, &wx1, (ty.w0, ty.w1), d, post);
                }
                return;
            }
            let r0 = &tex[((ty.i0 - lo) * sw) as usize..][..sw as usize];
            let r1 = &tex[((ty.i1 - lo) * sw) as usize..][..sw as usize];
            for &(start, end) in &runs {
                let t = cols[start];
                let c = [
                    r0[t.i0 as usize],
                    r0[t.i1 as usize],
                    r1[t.i0 as usize],
                    r1[t.i1 as usize],
                ];
                run(row, &c, &wx0, &wx1, (start, end), (ty.w0, ty.w1), d, post);
            }
        });
}

/// One output pixel: taps `c` with weights `w` (in tiny-skia's order), source-over the
/// background `d`, to bytes.
#[inline(always)]
#[allow(clippy::assign_op_pattern)] // `v = w·c + v`: tiny-skia's `mad`, spelled as it is
fn blend_px(c: [[f32; 4]; 4], w: [f32; 4], d: [f32; 4]) -> [u8; 4] {
    let mut acc = [0.0f32; 4];
    for k in 0..4 {
        let mut v = w[0] * c[0][k] + 0.0;
        v = w[1] * c[1][k] + v;
        v = w[2] * c[2][k] + v;
        acc[k] = w[3] * c[3][k] + v;
    }
    let ia = 1.0 - acc[3];
    std::array::from_fn(|k| round_even((d[k] * ia + acc[k]).clamp(0.0, 1.0) * 255.0) as u8)
}

/// The output pixels `start..end` of a row, which share their taps `c`; `wx0`, `wx1` are the
/// column weights, `wy` the row's. Portable form: [`blend_px`] per pixel.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn run(
    row: &mut [u8],
    c: &[[f32; 4]; 4],
    wx0: &[f32],
    wx1: &[f32],
    (start, end): (usize, usize),
    (wy0, wy1): (f32, f32),
    d: [f32; 4],
    post: Post,
) {
    run_scalar(row, c, wx0, wx1, (start, end), (wy0, wy1), d, post)
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn run_scalar(
    row: &mut [u8],
    c: &[[f32; 4]; 4],
    wx0: &[f32],
    wx1: &[f32],
    (start, end): (usize, usize),
    (wy0, wy1): (f32, f32),
    d: [f32; 4],
    post: Post,
) {
    for k in start..end {
        let w = [wx0[k] * wy0, wx1[k] * wy0, wx0[k] * wy1, wx1[k] * wy1];
        let p = post.apply(u32::from_le_bytes(blend_px(*c, w, d)));
        row[4 * k..][..4].copy_from_slice(&p.to_le_bytes());
    }
}

/// The output pixels `start..end` of a row, which share their taps `c` (see the portable
/// form), four at a time in SSE: one register per channel, the four pixels in its lanes,
/// each lane doing [`blend_px`]'s operations. A run's last group overlaps the one before it
/// rather than leave a remainder (the overlapped pixels come out the same). When the four
/// texels have no colour (black ink, as the photon dweet draws), the colour channels' taps
/// are all +0 and are not summed, and over a grey background (white, by default) the three
/// colour channels are then one computation.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn run(
    row: &mut [u8],
    c: &[[f32; 4]; 4],
    wx0: &[f32],
    wx1: &[f32],
    (start, end): (usize, usize),
    (wy0, wy1): (f32, f32),
    d: [f32; 4],
    post: Post,
) {
    use std::arch::x86_64::*;
    let Post::Xor(mask) = post else {
        return run_scalar(row, c, wx0, wx1, (start, end), (wy0, wy1), d, post);
    };
    if end - start < 4 {
        return run_scalar(row, c, wx0, wx1, (start, end), (wy0, wy1), d, post);
    }
    assert!(end <= wx0.len() && end <= wx1.len() && 4 * end <= row.len());
    let black = c.iter().all(|t| t[0] == 0.0 && t[1] == 0.0 && t[2] == 0.0);
    let grey = d[0] == d[1] && d[1] == d[2];
    // SAFETY: SSE2 is part of x86-64; every load reads 4 floats at g..g+4 <= end, every store
    // writes 16 bytes at 4g..4g+16 <= 4 end, inside the slices (checked above).
    unsafe {
        let (y0, y1) = (_mm_set1_ps(wy0), _mm_set1_ps(wy1));
        let cb: [[__m128; 4]; 4] = std::array::from_fn(|t| c[t].map(|v| _mm_set1_ps(v)));
        let db = d.map(|v| _mm_set1_ps(v));
        let xor = _mm_set1_epi32(mask as i32);
        let mut k = start;
        while k < end {
            let g = k.min(end - 4);
            let x = (
                _mm_loadu_ps(wx0.as_ptr().add(g)),
                _mm_loadu_ps(wx1.as_ptr().add(g)),
            );
            let px = blend_lanes(&cb, x, (y0, y1), &db, xor, (black, grey));
            _mm_storeu_si128(row.as_mut_ptr().add(4 * g) as *mut __m128i, px);
            k = g + 4;
        }
    }
}

/// Four output pixels, one a lane: the taps `cb[tap][channel]`, weighted by the columns'
/// `x` times the row's `y` in tiny-skia's order, source-over the background `db`, clamped,
/// times 255 and rounded to nearest even ([`blend_px`]'s operations in each lane), packed as
/// RGBA bytes and put through `xor`. `(black, grey)`: the taps have no colour (their colour
/// channels are +0 and are not summed), and the background is grey too (one computation for
/// the three colour channels). Shared by [`run`] and [`gather_row`].
#[cfg(target_arch = "x86_64")]
#[inline(always)]
unsafe fn blend_lanes(
    cb: &[[std::arch::x86_64::__m128; 4]; 4],
    (x0, x1): (std::arch::x86_64::__m128, std::arch::x86_64::__m128),
    (y0, y1): (std::arch::x86_64::__m128, std::arch::x86_64::__m128),
    db: &[std::arch::x86_64::__m128; 4],
    xor: std::arch::x86_64::__m128i,
    (black, grey): (bool, bool),
) -> std::arch::x86_64::__m128i {
    use std::arch::x86_64::*;
    let zero = _mm_setzero_ps();
    let one = _mm_set1_ps(1.0);
    let k255 = _mm_set1_ps(255.0);
    let w = [
        _mm_mul_ps(x0, y0),
        _mm_mul_ps(x1, y0),
        _mm_mul_ps(x0, y1),
        _mm_mul_ps(x1, y1),
    ];
    let chan = |ch: usize| {
        let mut v = _mm_add_ps(_mm_mul_ps(w[0], cb[0][ch]), zero);
        for t in 1..4 {
            v = _mm_add_ps(_mm_mul_ps(w[t], cb[t][ch]), v);
        }
        v
    };
    let a = chan(3);
    let ia = _mm_sub_ps(one, a);
    let out = |ch: usize, v: __m128| {
        let o = _mm_add_ps(_mm_mul_ps(db[ch], ia), v);
        _mm_cvtps_epi32(_mm_mul_ps(_mm_min_ps(_mm_max_ps(o, zero), one), k255))
    };
    let (r, gr, b) = if black && grey {
        let v = out(0, zero);
        (v, v, v)
    } else if black {
        (out(0, zero), out(1, zero), out(2, zero))
    } else {
        (out(0, chan(0)), out(1, chan(1)), out(2, chan(2)))
    };
    let a = out(3, a);
    let px = _mm_or_si128(
        _mm_or_si128(r, _mm_slli_epi32(gr, 8)),
        _mm_or_si128(_mm_slli_epi32(b, 16), _mm_slli_epi32(a, 24)),
    );
    _mm_xor_si128(px, xor)
}

/// [`gather_row`]'s pixels one at a time, through [`blend_px`]: where the SSE form does not
/// apply (a row under four pixels, another architecture).
#[allow(clippy::too_many_arguments)]
fn gather_row_scalar(
    row: &mut [u8],
    (r0, r1): (&[u8], &[u8]),
    cols: &[Tap],
    wx0: &[f32],
    wx1: &[f32],
    (wy0, wy1): (f32, f32),
    d: [f32; 4],
    post: Post,
) {
    let texel = |r: &[u8], i: u32| -> [f32; 4] {
        std::array::from_fn(|k| r[4 * i as usize + k] as f32 * FACTOR)
    };
    for (k, t) in cols.iter().enumerate() {
        let c = [
            texel(r0, t.i0),
            texel(r0, t.i1),
            texel(r1, t.i0),
            texel(r1, t.i1),
        ];
        let w = [wx0[k] * wy0, wx1[k] * wy0, wx0[k] * wy1, wx1[k] * wy1];
        let p = post.apply(u32::from_le_bytes(blend_px(c, w, d)));
        row[4 * k..][..4].copy_from_slice(&p.to_le_bytes());
    }
}

/// A whole output row, four pixels at a time in SSE, each lane with its own column taps: the
/// four texels of each pixel are loaded and transposed to one register per channel, then each
/// lane does [`blend_px`]'s operations, as [`run`] does. The row's last group overlaps the
/// one before it. Returns false (nothing written) where it does not apply: a table filter, a
/// row under four pixels, or another architecture.
#[allow(clippy::too_many_arguments)]
fn gather_row(
    row: &mut [u8],
    (r0, r1): (&[u8], &[u8]),
    (cols, max_tap): (&[Tap], u32),
    wx0: &[f32],
    wx1: &[f32],
    (wy0, wy1): (f32, f32),
    d: [f32; 4],
    post: Post,
) -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        let Post::Xor(mask) = post else {
            return false;
        };
        let n = cols.len();
        if n < 4 || wx0.len() < n || wx1.len() < n || row.len() < 4 * n {
            return false;
        }
        let sw = r0.len().min(r1.len()) / 4;
        if max_tap as usize >= sw {
            return false;
        }
        // SAFETY: SSE2 is part of x86-64. Every texel index was checked against both rows
        // above; the weight loads read g..g+4 <= n and the stores write 4g..4g+16 <= 4n.
        unsafe {
            let (y0, y1) = (_mm_set1_ps(wy0), _mm_set1_ps(wy1));
            let db = d.map(|v| _mm_set1_ps(v));
            let xor = _mm_set1_epi32(mask as i32);
            // A texel as tiny-skia's `load_8888` makes it: each byte as f32, times 1/255.
            let (zi, factor) = (_mm_setzero_si128(), _mm_set1_ps(FACTOR));
            let texel = |r: &[u8], i: u32| {
                let p = (r.as_ptr().add(4 * i as usize) as *const i32).read_unaligned();
                let v = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(p), zi), zi);
                _mm_mul_ps(_mm_cvtepi32_ps(v), factor)
            };
            let mut k = 0;
            while k < n {
                let g = k.min(n - 4);
                let t = [cols[g], cols[g + 1], cols[g + 2], cols[g + 3]];
                // Tap j of lane l, as [r, g, b, a]; transposed to cb[j][channel] over lanes.
                let tap = |j: usize| {
                    let [mut a, mut b, mut c, mut e] = t.map(|t| match j {
                        0 => texel(r0, t.i0),
                        1 => texel(r0, t.i1),
                        2 => texel(r1, t.i0),
                        _ => texel(r1, t.i1),
                    });
                    _MM_TRANSPOSE4_PS(&mut a, &mut b, &mut c, &mut e);
                    [a, b, c, e]
                };
                let cb = [tap(0), tap(1), tap(2), tap(3)];
                let x = (
                    _mm_loadu_ps(wx0.as_ptr().add(g)),
                    _mm_loadu_ps(wx1.as_ptr().add(g)),
                );
                let px = blend_lanes(&cb, x, (y0, y1), &db, xor, (false, false));
                _mm_storeu_si128(row.as_mut_ptr().add(4 * g) as *mut __m128i, px);
                k = g + 4;
            }
        }
        true
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (row, r0, r1, cols, max_tap, wx0, wx1, wy0, wy1, d, post);
        false
    }
}

/// Rounds to nearest, ties to even, as `cvtps2dq` does, for 0 <= v < 2^22: adding and
/// subtracting 1.5·2^23 leaves no fraction bits, and the add rounds to nearest even. (`f32::
/// round_ties_even` is a libm call without SSE4.1.)
#[inline(always)]
pub(super) fn round_even(v: f32) -> f32 {
    const MAGIC: f32 = 12582912.0;
    (v + MAGIC) - MAGIC
}
