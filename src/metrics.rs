//! Image comparison: PSNR and the largest channel difference between two images.

use tiny_skia::Pixmap;

/// How two same-size images differ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diff {
    /// Peak signal-to-noise ratio over the RGBA channels, in dB; infinite for identical images.
    pub psnr: f64,
    /// The largest absolute difference of any channel.
    pub max_diff: u8,
}

/// Compares two RGBA byte buffers of equal length.
pub fn diff_bytes(a: &[u8], b: &[u8]) -> Option<Diff> {
    if a.len() != b.len() || a.is_empty() {
        return None;
    }
    let mut se = 0f64;
    let mut max = 0u8;
    for (x, y) in a.iter().zip(b) {
        let d = x.abs_diff(*y);
        max = max.max(d);
        se += (d as f64) * (d as f64);
    }
    let mse = se / a.len() as f64;
    let psnr = if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    };
    Some(Diff {
        psnr,
        max_diff: max,
    })
}

/// How many 4-byte pixels differ in any channel between two RGBA buffers (every pixel of the
/// longer one when the lengths differ).
pub fn differing_pixels(a: &[u8], b: &[u8]) -> u64 {
    if a.len() != b.len() {
        return (a.len().max(b.len()) / 4) as u64;
    }
    a.chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| p != q)
        .count() as u64
}

/// Compares two pixmaps of the same size; `None` if the sizes differ.
pub fn diff(a: &Pixmap, b: &Pixmap) -> Option<Diff> {
    if a.width() != b.width() || a.height() != b.height() {
        return None;
    }
    diff_bytes(a.data(), b.data())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn psnr_of_known_difference() {
        let a = vec![0u8; 400];
        let mut b = a.clone();
        assert_eq!(diff_bytes(&a, &b).unwrap().psnr, f64::INFINITY);
        b[0] = 255; // mse = 255^2/400
        let d = diff_bytes(&a, &b).unwrap();
        assert!((d.psnr - 10.0 * 400f64.log10()).abs() < 1e-9);
        assert_eq!(d.max_diff, 255);
        assert!(diff_bytes(&a, &b[..10]).is_none());
        assert_eq!(differing_pixels(&a, &b), 1);
        b[3] = 1;
        b[9] = 1;
        assert_eq!(differing_pixels(&a, &b), 2);
        assert_eq!(differing_pixels(&a, &a), 0);
    }
}
