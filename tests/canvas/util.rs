//! Helpers shared by the rendering tests: pixel reads and coverage sums.

use dweet::Context;

/// The premultiplied RGBA of pixel `(i, j)`.
pub fn px(x: &Context, i: u32, j: u32) -> [u8; 4] {
    let p = x.pixmap().expect("canvas").pixel(i, j).expect("in bounds");
    [p.red(), p.green(), p.blue(), p.alpha()]
}

/// The alpha of pixel `(i, j)`, as a fraction.
pub fn cov(x: &Context, i: u32, j: u32) -> f64 {
    px(x, i, j)[3] as f64 / 255.0
}

/// The sum of alpha/255 over the canvas: the painted area in pixels.
pub fn area(x: &Context) -> f64 {
    x.pixmap()
        .expect("canvas")
        .pixels()
        .iter()
        .map(|p| p.alpha() as f64 / 255.0)
        .sum()
}

/// True when every pixel is transparent.
pub fn blank(x: &Context) -> bool {
    x.pixmap()
        .map(|p| p.pixels().iter().all(|p| p.alpha() == 0))
        .unwrap_or(true)
}

/// The canvas bytes, for bit-exact comparisons.
pub fn bytes(x: &Context) -> Vec<u8> {
    x.pixmap().expect("canvas").data().to_vec()
}

/// Asserts `got` is within `tol` of `want` (relative), with a message.
pub fn assert_rel(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        ((got - want) / want).abs() <= tol,
        "{what}: got {got}, want {want} within {}%",
        tol * 100.0
    );
}

/// The largest error of tiny-skia's anti-aliasing on one pixel: it supersamples 4 scanlines per
/// pixel with span ends rounded to quarter pixels, so an edge pixel can be off by 1/8 (a 45°
/// edge gives 160 where the exact coverage is 127.5; Chrome's analytic AA gives 128). Plus
/// [`exact_cov`]'s own 1/64 and a rounding step.
pub const AA_TOL: f64 = 0.125 + 1.0 / 64.0 + 2.0 / 255.0;

/// The fraction of the pixel square `(i, j)` for which `inside` holds, by 64x64 point sampling:
/// the exact coverage an ideal anti-aliaser gives, to about 1/64.
pub fn exact_cov(i: u32, j: u32, inside: impl Fn(f64, f64) -> bool) -> f64 {
    const N: u32 = 64;
    let mut n = 0;
    for a in 0..N {
        for b in 0..N {
            let (x, y) = (
                i as f64 + (a as f64 + 0.5) / N as f64,
                j as f64 + (b as f64 + 0.5) / N as f64,
            );
            n += inside(x, y) as u32;
        }
    }
    n as f64 / (N * N) as f64
}
