//! Tone mapping: from a cell's photon count to a pixel's grey, and how that grey is inked.
//!
//! The dweet draws each pixel as `x.fillRect(X,Y,1,v)` in black, with `v=(u[k]/t)**.5/7`: the
//! fractional height gives a grey through anti-aliasing, and `c.style='filter:invert(1'`
//! turns the black ink into light. `u[k]/t` is the count per second of photons traced, since
//! the dweet traces a fixed 8320 photons per frame; a cell never hit gives `undefined/t`, NaN,
//! and at t = 0 every count gives Infinity: `fillRect` ignores both, so those pixels stay black.
//! [`js_height`] is that expression; the JavaScript-exact path hands it to the canvas's own
//! `fillRect` (Skia's rect coverage, a `v` over 1 spilling into the row below).
//!
//! [`Tone`] is the general form, for any number of photons per frame and any scale: the count
//! is normalised by the photons emitted so far (so the brightness stays put as counts grow),
//! and by the cells per unit area, then raised to `1/gamma` after `exposure`. With the defaults
//! (exposure 1, gamma 2) it is the dweet's curve. No photons yet gives 0, never NaN.

use anyhow::{bail, Result};

/// Photons the dweet traces per second of `t`: 8320 per frame at 60 frames per second.
pub const DWEET_PHOTONS_PER_SECOND: f64 = 8320.0 * 60.0;

/// The dweet's pixel height for a count: `(count/t)**.5/7`, NaN for a cell never hit.
///
/// (`**.5` is exactly `Math.sqrt` in V8, whose `pow` is fdlibm's, which special-cases y = 0.5.)
#[inline]
pub fn js_height(count: u32, t: f64) -> f64 {
    if count == 0 {
        return f64::NAN; // undefined/t
    }
    (count as f64 / t).sqrt() / 7.0
}

/// Exposure and gamma.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tone {
    /// Multiplies the normalised count before the gamma curve. Default: 1.
    pub exposure: f64,
    /// The curve's exponent is 1/gamma. Default: 2 (the dweet's square root).
    pub gamma: f64,
}

impl Default for Tone {
    fn default() -> Self {
        Tone {
            exposure: 1.0,
            gamma: 2.0,
        }
    }
}

impl Tone {
    /// A tone curve; an error naming the setting when a value is not a positive finite number.
    pub fn new(exposure: f64, gamma: f64) -> Result<Tone> {
        if !(exposure.is_finite() && exposure > 0.0) {
            bail!("exposure must be a positive number, not {exposure}");
        }
        if !(gamma.is_finite() && gamma > 0.0) {
            bail!("gamma must be a positive number, not {gamma}");
        }
        Ok(Tone { exposure, gamma })
    }

    /// The grey, in [0, 1], of a cell with `count` photons after `photons` were emitted in a
    /// scene of `scale` cells per unit. 0 when no photon has been emitted.
    #[inline]
    pub fn value(&self, count: u32, photons: u64, scale: u32) -> f64 {
        if photons == 0 || count == 0 {
            return 0.0;
        }
        let k = scale as f64;
        let per_second = count as f64 * DWEET_PHOTONS_PER_SECOND / photons as f64 * k * k;
        let v = (self.exposure * per_second / 49.0).powf(1.0 / self.gamma);
        if v.is_finite() {
            v.clamp(0.0, 1.0)
        } else {
            1.0
        }
    }
}

/// An alpha in 0..=255 from a coverage in [0, 1].
#[inline]
pub fn alpha_of(cov: f64) -> u8 {
    (cov.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// Writes a grey `v` in [0, 1] as black ink of alpha `v` on a cleared pixel (the scaled and
/// general path: straight into the pixmap, no `fillRect`).
#[inline]
pub fn ink(px: &mut tiny_skia::PremultipliedColorU8, v: f64) {
    let a = alpha_of(v);
    *px = tiny_skia::PremultipliedColorU8::from_rgba(0, 0, 0, a).unwrap_or(*px);
}

/// The longest [`AlphaTable::lut`]: counts up to 2^16 (64 KiB, in a core's L2 cache).
pub const LUT_LEN: usize = 1 << 16;

/// The alpha [`ink`] writes for each count, for one frame's tone, photons and scale: the
/// counts at which each alpha level starts, found once per frame by bisection on
/// [`Tone::value`] itself, so a pixel's alpha is a table look-up that gives exactly
/// `alpha_of(tone.value(count, photons, scale))` (tested), without a `powf` per pixel.
#[derive(Debug, Clone)]
pub struct AlphaTable {
    /// `starts[a]`: the least count whose alpha is at least `a` (`u64::MAX` past the last).
    starts: [u64; 257],
    /// `value(count) = (count * factor)^(1/gamma)` before the clamp, for the first guess.
    factor: f64,
    inv_gamma: f64,
}

impl AlphaTable {
    /// The table for `tone` after `photons` photons at `scale`.
    pub fn new(tone: &Tone, photons: u64, scale: u32) -> AlphaTable {
        let alpha =
            |c: u64| alpha_of(tone.value(c.min(u32::MAX as u64) as u32, photons, scale)) as usize;
        let mut starts = [u64::MAX; 257];
        starts[0] = 0;
        for (a, start) in starts.iter_mut().enumerate().take(256).skip(1) {
            // The least count in 0..=u32::MAX with alpha >= a, if any.
            let (mut lo, mut hi) = (0u64, u32::MAX as u64 + 1);
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if alpha(mid) >= a {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            *start = if lo > u32::MAX as u64 { u64::MAX } else { lo };
        }
        let k = scale as f64;
        let factor = if photons == 0 {
            0.0
        } else {
            tone.exposure * DWEET_PHOTONS_PER_SECOND / photons as f64 * k * k / 49.0
        };
        AlphaTable {
            starts,
            factor,
            inv_gamma: 1.0 / tone.gamma,
        }
    }

    /// The alpha of every count below [`LUT_LEN`] (or below `len`, if smaller), straight from
    /// the table's starts, so that the pixel pass is one look-up a pixel: `lut[c] ==
    /// self.alpha(c)` (tested). Counts past it take [`alpha`](Self::alpha).
    pub fn lut(&self, len: usize) -> Vec<u8> {
        let len = len.min(LUT_LEN);
        let mut t = vec![0u8; len];
        // `starts` rises with `a`, from 0 to u64::MAX: each count lies in one [starts[a],
        // starts[a + 1]).
        for a in 0..256 {
            let s = self.starts[a].min(len as u64) as usize;
            let e = self.starts[a + 1].min(len as u64) as usize;
            if s < e {
                t[s..e].fill(a as u8);
            }
        }
        t
    }

    /// The alpha of a cell with `count` photons: a guess from the curve in f32, corrected
    /// against the table.
    #[inline]
    pub fn alpha(&self, count: u32) -> u8 {
        let c = count as u64;
        let x = (count as f64 * self.factor) as f32;
        let v = if self.inv_gamma == 0.5 {
            x.sqrt()
        } else {
            x.powf(self.inv_gamma as f32)
        };
        let mut a = ((v.clamp(0.0, 1.0) * 255.0).round() as usize).min(255);
        while a > 0 && c < self.starts[a] {
            a -= 1;
        }
        while a < 255 && c >= self.starts[a + 1] {
            a += 1;
        }
        a as u8
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn js_height_matches_the_expression() {
        assert!(js_height(0, 1.0).is_nan());
        assert_eq!(js_height(5, 0.0), f64::INFINITY);
        assert_eq!(js_height(49 * 4, 4.0), 1.0);
    }

    #[test]
    fn tone_defaults_are_the_dweet_curve() {
        let t = Tone::default();
        // After 10 s of the dweet: 8320*600 photons; count/t = 49 gives 1, 49/4 gives 0.5.
        let photons = 8320 * 600;
        assert!((t.value(490, photons, 1) - 1.0).abs() < 1e-12);
        assert!((t.value(490 / 4, photons, 1) - 0.5).abs() < 0.01);
        assert_eq!(t.value(10, 0, 1), 0.0);
        assert_eq!(t.value(0, 10, 1), 0.0);
        assert_eq!(t.value(u32::MAX, 1, 15), 1.0);
        // Four times the cells per area at scale 2: a quarter of the count, same grey.
        assert_eq!(t.value(100, photons, 2), t.value(400, photons, 1));
        assert!(Tone::new(0.0, 2.0).is_err() && Tone::new(1.0, f64::NAN).is_err());
    }

    #[test]
    fn alpha_table_is_the_curve() {
        let mut r = crate::photon::models::PhotonRng::new(3, 4);
        for (tone, photons, scale) in [
            (Tone::default(), 8320 * 600, 1),
            (Tone::default(), 1, 15),
            (Tone::default(), 0, 1),
            (Tone::new(2.5, 1.7).unwrap(), 123_456_789, 4),
            (Tone::new(0.3, 2.0).unwrap(), 10_000_000_000, 15),
        ] {
            let t = AlphaTable::new(&tone, photons, scale);
            let mut counts: Vec<u32> = (0..5000).chain([u32::MAX, u32::MAX - 1]).collect();
            counts.extend((0..20_000).map(|_| (r.next_u64() >> (r.next_u64() % 64)) as u32));
            for s in t.starts.iter().filter(|&&s| s < u32::MAX as u64) {
                counts.extend([*s as u32, (*s as u32).saturating_sub(1), *s as u32 + 1]);
            }
            for c in counts {
                let want = alpha_of(tone.value(c, photons, scale));
                assert_eq!(t.alpha(c), want, "{tone:?} {photons} {scale} count {c}");
            }
            // The look-up table is the same alphas, for every count it holds.
            let lut = t.lut(usize::MAX);
            assert_eq!(lut.len(), LUT_LEN);
            for (c, &a) in lut.iter().enumerate() {
                assert_eq!(a, t.alpha(c as u32), "{tone:?} {photons} {scale} lut {c}");
            }
            assert_eq!(t.lut(10), lut[..10]);
        }
    }
}
