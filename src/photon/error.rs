//! How good a photon image is: its error against a reference, and a cheap estimate of that
//! error from the run alone.
//!
//! A pixel's **irradiance estimate** is the photon count of the cell it shows (the camera
//! table maps pixel → cell) divided by the photons emitted, so that estimates made with
//! different photon counts compare. Only pixels whose ray found a surface are judged (at every
//! scale the room is closed, so that is every pixel; a ray that hit nothing within its cap
//! would be left out).
//!
//! - [`rel_rmse`]: the RMS difference of the estimates over those pixels, divided by the RMS of
//!   the reference's (so dim pixels weigh in by their absolute error, and a pixel the reference
//!   never lit cannot divide by zero).
//! - [`psnr`]: PSNR in dB of the tone-mapped 8-bit greys ([`Tone`], the picture the user sees)
//!   against the reference's greys.
//! - [`split_estimate`]: the run's own error without a reference. Counts of the first `m`
//!   photons and of the `n − m` after them are independent estimates of the same image, so
//!   their difference measures the noise; scaled by `√(m(n−m))/n` it is the noise of all `n`
//!   (for any per-photon variance `v`: Var(a − b) = v/m + v/(n−m), Var(all) = v/n), and
//!   divided by the image's RMS with that noise taken out.
//!   [`HalfSplit`] keeps the snapshots it needs, and is what the window title shows. It sees
//!   noise only, not bias: a model that converges to the wrong image looks converged to it.

use super::camera::CameraTable;
use super::map::CellMap;
use super::march::Cell;
use super::tone::{alpha_of, Tone};

/// The cells of the pixels that see a surface, in pixel order.
pub fn surface_cells(table: &CameraTable) -> Vec<Cell> {
    table.cells.iter().flatten().copied().collect()
}

/// The count of each of `cells` in `map`.
pub fn counts(cells: &[Cell], map: &dyn CellMap) -> Vec<u32> {
    cells.iter().map(|&c| map.get(c)).collect()
}

/// [`counts`] of the surface cells of the table `map` was built from, read through its
/// pixels' slots: the same values, without a look-up per pixel.
pub fn visible_counts(map: &crate::photon::visible::VisibleMap) -> Vec<u32> {
    let c = map.slot_counts();
    map.pixel_slots()
        .iter()
        .filter(|&&s| s != crate::photon::visible::NO_SLOT)
        .map(|&s| c[s as usize])
        .collect()
}

/// The relative RMSE of the estimate `counts / photons` against `ref_counts / ref_photons`:
/// `√(Σ (e − r)²) / √(Σ r²)`. NaN when there is nothing to judge (no pixels, no photons on
/// either side, or a reference that is black everywhere).
pub fn rel_rmse(counts: &[u32], photons: u64, ref_counts: &[u32], ref_photons: u64) -> f64 {
    if counts.len() != ref_counts.len() || photons == 0 || ref_photons == 0 {
        return f64::NAN;
    }
    let (k, kr) = (1.0 / photons as f64, 1.0 / ref_photons as f64);
    let (mut se, mut sr) = (0.0f64, 0.0f64);
    for (&c, &r) in counts.iter().zip(ref_counts) {
        let (e, r) = (c as f64 * k, r as f64 * kr);
        se += (e - r) * (e - r);
        sr += r * r;
    }
    if sr > 0.0 {
        (se / sr).sqrt()
    } else {
        f64::NAN
    }
}

/// The estimate's brightness relative to the reference, `b = Σ e·r / Σ r²` (least squares),
/// and the relative RMSE left once the estimate is divided by it: the error in the image's
/// shape, apart from its overall level. `(NaN, NaN)` when there is nothing to judge.
pub fn shape_error(
    counts: &[u32],
    photons: u64,
    ref_counts: &[u32],
    ref_photons: u64,
) -> (f64, f64) {
    if counts.len() != ref_counts.len() || photons == 0 || ref_photons == 0 {
        return (f64::NAN, f64::NAN);
    }
    let (k, kr) = (1.0 / photons as f64, 1.0 / ref_photons as f64);
    let (mut er, mut rr, mut ee) = (0.0f64, 0.0f64, 0.0f64);
    for (&c, &r) in counts.iter().zip(ref_counts) {
        let (e, r) = (c as f64 * k, r as f64 * kr);
        er += e * r;
        rr += r * r;
        ee += e * e;
    }
    if rr == 0.0 || er == 0.0 {
        return (f64::NAN, f64::NAN);
    }
    let b = er / rr;
    // Σ (e/b − r)² = ee/b² − 2 er/b + rr
    let se = (ee / (b * b) - 2.0 * er / b + rr).max(0.0);
    (b, (se / rr).sqrt())
}

/// PSNR in dB of the 8-bit greys `tone` gives the two images (scene `scale`), peak 255;
/// infinite when they are equal, NaN when there are no pixels or the lengths differ.
pub fn psnr(
    counts: &[u32],
    photons: u64,
    ref_counts: &[u32],
    ref_photons: u64,
    tone: Tone,
    scale: u32,
) -> f64 {
    if counts.len() != ref_counts.len() || counts.is_empty() {
        return f64::NAN;
    }
    let grey = |c: u32, n: u64| alpha_of(tone.value(c, n, scale)) as f64;
    let se: f64 = counts
        .iter()
        .zip(ref_counts)
        .map(|(&c, &r)| {
            let d = grey(c, photons) - grey(r, ref_photons);
            d * d
        })
        .sum();
    let mse = se / counts.len() as f64;
    if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0 * 255.0 / mse).log10()
    }
}

/// The relative RMSE of `all` (counts of `n` photons) estimated from itself, given `first`,
/// the counts of its first `m` photons (`0 < m < n`): the difference of the two independent
/// parts' estimates, scaled to the noise energy of all `n` photons, over the image's energy
/// with that noise taken out (the estimate's own energy is the image's plus the noise's, which
/// would read low while the noise is large). `None` when `m` is not strictly between 0 and
/// `n`, or the noise is all there is.
pub fn split_estimate(first: &[u32], m: u64, all: &[u32], n: u64) -> Option<f64> {
    if m == 0 || m >= n || first.len() != all.len() {
        return None;
    }
    let (ka, kb, kf) = (1.0 / m as f64, 1.0 / (n - m) as f64, 1.0 / n as f64);
    let (mut sd, mut sf) = (0.0f64, 0.0f64);
    for (&a, &f) in first.iter().zip(all) {
        let b = f.saturating_sub(a);
        let d = a as f64 * ka - b as f64 * kb;
        sd += d * d;
        let e = f as f64 * kf;
        sf += e * e;
    }
    split_finish(sd, sf, m, n)
}

/// The estimate from the sums of a split: `sd`, the squared differences of the halves'
/// estimates, and `sf`, the squared estimates of all `n` photons, the first half `m` of them.
fn split_finish(sd: f64, sf: f64, m: u64, n: u64) -> Option<f64> {
    // The noise energy of all n photons, and the image's energy without it.
    let (m, n) = (m as f64, n as f64);
    let noise = sd * m * (n - m) / (n * n);
    let clean = sf - noise;
    if !(clean > 0.0) {
        return None; // nothing lit, or noise all the way
    }
    Some((noise / clean).sqrt())
}

/// The most slots [`split_estimate_weighted`] reads: past it, every `stride`-th slot (a named
/// choice for speed: the relative noise of a quarter of a million slots is the whole image's
/// to well under 1%, and the scale-15 map has millions, whose full pass cost 6 ms a refresh).
pub const MAX_ESTIMATE_SLOTS: usize = 1 << 18;

/// [`split_estimate`] over slots that stand for `weights[i]` pixels each: the same sums,
/// each slot's terms counted once per pixel that shows it (the visible map's estimate, read
/// in slot order without gathering a count per pixel). Past [`MAX_ESTIMATE_SLOTS`], an even
/// sample of the slots (every `stride`-th block of 16).
pub fn split_estimate_weighted(
    first: &[u32],
    m: u64,
    all: &[u32],
    n: u64,
    weights: &[u32],
) -> Option<f64> {
    if first.len() != all.len() || weights.len() != all.len() {
        return None;
    }
    let sample = SlotSample::new(all.len());
    let (mut f, mut w) = (Vec::new(), Vec::new());
    sample.gather(first, &mut f);
    sample.gather(weights, &mut w);
    sample.estimate(&f, m, all, n, &w)
}

/// The slots a weighted estimate reads, in order: all of them up to [`MAX_ESTIMATE_SLOTS`],
/// else every `stride`-th block of 16 (a cache line of counts, so that the sample reads a part
/// of the memory too). A snapshot or a weight list keeps only these slots' values, one after
/// the other, so at scale 15 it is an eighth of the slots' size.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
struct SlotSample {
    /// Slots in the map.
    len: usize,
    /// Every `stride`-th block of 16 slots is read.
    stride: usize,
}

impl SlotSample {
    /// Slots summed in order per task: the same sums for any thread count.
    const CHUNK: usize = 1 << 16;

    fn new(len: usize) -> Self {
        SlotSample {
            len,
            stride: len.div_ceil(MAX_ESTIMATE_SLOTS).max(1),
        }
    }

    /// How many slots are sampled.
    fn sampled(&self) -> usize {
        let blocks = self.len.div_ceil(16);
        let last = (blocks.max(1) - 1) / self.stride * self.stride; // the last sampled block
        if blocks == 0 {
            0
        } else {
            16 * (last / self.stride) + (self.len - 16 * last).min(16)
        }
    }

    /// Where slot `s` is among the sampled slots, if it is one.
    fn place(&self, s: usize) -> Option<usize> {
        let block = s / 16;
        (s < self.len && block % self.stride == 0).then(|| 16 * (block / self.stride) + s % 16)
    }

    /// The values of the sampled slots of `v` (of `self.len` slots), in order, into `out`.
    fn gather(&self, v: &[u32], out: &mut Vec<u32>) {
        out.clear();
        for b in (0..self.len.div_ceil(16)).step_by(self.stride) {
            out.extend_from_slice(&v[16 * b..(16 * b + 16).min(self.len)]);
        }
    }

    /// [`split_estimate`]'s sums over the sampled slots: `first` and `weights` hold the sampled
    /// slots' values ([`SlotSample::gather`]), `all` every slot's.
    fn estimate(&self, first: &[u32], m: u64, all: &[u32], n: u64, weights: &[u32]) -> Option<f64> {
        if m == 0 || m >= n || all.len() != self.len || first.len() != weights.len() {
            return None;
        }
        let (ka, kb, kf) = (1.0 / m as f64, 1.0 / (n - m) as f64, 1.0 / n as f64);
        let (len, stride) = (self.len, self.stride);
        // Fixed chunks summed in order: the same sums for any thread count, on the caller's pool.
        use rayon::prelude::*;
        let parts: Vec<(f64, f64)> = (0..len.div_ceil(Self::CHUNK))
            .into_par_iter()
            .map(|c| {
                let (lo, hi) = (c * Self::CHUNK, ((c + 1) * Self::CHUNK).min(len));
                let (mut sd, mut sf) = (0.0f64, 0.0f64);
                let mut block = (lo / 16).next_multiple_of(stride);
                while 16 * block < hi {
                    let (from, to) = (16 * block, (16 * block + 16).min(hi));
                    // The block's place among the sampled values: every sampled block but the
                    // last is 16 slots long.
                    let k = 16 * (block / stride);
                    let k = k..k + (to - from);
                    for ((&a, &f), &w) in
                        first[k.clone()].iter().zip(&all[from..to]).zip(&weights[k])
                    {
                        let b = f.saturating_sub(a);
                        let d = a as f64 * ka - b as f64 * kb;
                        let w = w as f64;
                        sd += w * (d * d);
                        let e = f as f64 * kf;
                        sf += w * (e * e);
                    }
                    block += stride;
                }
                (sd, sf)
            })
            .collect();
        let (sd, sf) = parts
            .iter()
            .fold((0.0, 0.0), |(a, b), &(c, d)| (a + c, b + d));
        split_finish(sd, sf, m, n)
    }
}

/// Growth in photons between two refreshes of [`HalfSplit`]'s cached estimate.
pub const REFRESH_GROWTH: f64 = 1.05;

/// The window title's error estimate: snapshots of the pixel counts taken each time the
/// photons emitted have doubled, and [`split_estimate`] against the snapshot nearest half the
/// photons. Snapshots and refreshes are keyed by photon counts, never by the clock, so the
/// estimate after a frame depends only on the photons traced.
#[derive(Debug, Clone, Default)]
pub struct HalfSplit {
    cells: Vec<Cell>,
    /// True when the map is a visible map of the same table ([`HalfSplit::for_visible`]).
    visible: bool,
    /// With a visible map: the slots the estimate reads ([`SlotSample`]), and how many pixels
    /// read each of them. Snapshots are then those slots' counts, and each slot's terms count
    /// once per pixel that shows it.
    sample: SlotSample,
    weights: Vec<u32>,
    snaps: Vec<(u64, Vec<u32>)>,
    cached: Option<f64>,
    cached_at: u64,
}

impl HalfSplit {
    /// Snapshots kept. They are taken at doublings, so of the snapshots strictly before `n`
    /// photons the newest is above `n/2` or the one before it is the newest at or below it:
    /// older ones split worse (`m·(n−m)` grows with `m` up to `n/2`) and are never chosen.
    pub const KEEP: usize = 2;

    /// An estimator for the pixels of `table`.
    pub fn new(table: &CameraTable) -> Self {
        HalfSplit {
            cells: surface_cells(table),
            ..Self::default()
        }
    }

    /// An estimator for the pixels of the camera table `map` was built from, a
    /// [`crate::photon::visible::VisibleMap`]: it reads the counts through the map's pixel
    /// slots ([`visible_counts`]), so it keeps no cells of its own.
    pub fn for_visible(map: &crate::photon::visible::VisibleMap) -> Self {
        let sample = SlotSample::new(map.slot_counts().len());
        let mut weights = vec![0u32; sample.sampled()];
        for &s in map.pixel_slots() {
            if let Some(w) = sample.place(s as usize).and_then(|k| weights.get_mut(k)) {
                *w += 1;
            }
        }
        HalfSplit {
            visible: true,
            sample,
            weights,
            ..Self::default()
        }
    }

    /// The counts a snapshot keeps: the sampled slots' (in order) for a visible map, else
    /// each surface pixel's. `buf` is an old snapshot to reuse (no fresh pages to fault in).
    fn now_into(&self, map: &dyn CellMap, mut buf: Vec<u32>) -> Vec<u32> {
        match (self.visible, map.as_visible()) {
            (true, Some(v)) => {
                self.sample.gather(v.slot_counts(), &mut buf);
                buf
            }
            _ => counts(&self.cells, map),
        }
    }

    fn now(&self, map: &dyn CellMap) -> Vec<u32> {
        self.now_into(map, Vec::new())
    }

    /// Called after photons were traced: takes a snapshot when `emitted` has doubled since the
    /// last one, and refreshes the cached estimate when it grew by [`REFRESH_GROWTH`].
    pub fn observe(&mut self, map: &dyn CellMap, emitted: u64) {
        if emitted == 0 {
            return;
        }
        let last = self.snaps.last().map_or(0, |s| s.0);
        if emitted < last {
            self.snaps.clear(); // the map was restarted
            self.cached = None;
            self.cached_at = 0;
        }
        if (emitted as f64) >= self.cached_at as f64 * REFRESH_GROWTH {
            self.cached = self.estimate(map, emitted);
            self.cached_at = emitted;
        }
        let last = self.snaps.last().map_or(0, |s| s.0);
        if emitted >= 2 * last {
            let old = if self.snaps.len() == Self::KEEP {
                self.snaps.remove(0).1
            } else {
                Vec::new()
            };
            let now = self.now_into(map, old);
            self.snaps.push((emitted, now));
        }
    }

    /// The estimate computed now from `map` after `emitted` photons (`None` until a snapshot
    /// strictly before `emitted` exists).
    pub fn estimate(&self, map: &dyn CellMap, emitted: u64) -> Option<f64> {
        let (m, first) = self
            .snaps
            .iter()
            .filter(|s| s.0 < emitted)
            .max_by_key(|s| s.0 as u128 * (emitted - s.0) as u128)?;
        match (self.visible, map.as_visible()) {
            (true, Some(v)) => {
                self.sample
                    .estimate(first, *m, v.slot_counts(), emitted, &self.weights)
            }
            _ => split_estimate(first, *m, &self.now(map), emitted),
        }
    }

    /// The estimate as of the last refresh.
    pub fn cached(&self) -> Option<f64> {
        self.cached
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photon::map::HashCells;

    #[test]
    fn rel_rmse_and_psnr_of_known_images() {
        // Twice the photons, twice the counts: the same estimate.
        assert_eq!(rel_rmse(&[2, 4, 6], 10, &[4, 8, 12], 20), 0.0);
        // One pixel off by 1/10 of a photon per photon: √(0.01) / √(0.2² + 0.4²).
        let e = rel_rmse(&[3, 4], 10, &[2, 4], 10);
        assert!((e - 0.1 / 0.2f64.sqrt()).abs() < 1e-12, "{e}");
        assert!(rel_rmse(&[1], 0, &[1], 1).is_nan());
        assert!(rel_rmse(&[1], 1, &[0], 1).is_nan());
        assert!(rel_rmse(&[1, 2], 1, &[1], 1).is_nan());
        // Twice as bright but the same shape: brightness 2, no shape error.
        let (b, e) = shape_error(&[4, 8, 12], 10, &[2, 4, 6], 10);
        assert!((b - 2.0).abs() < 1e-12 && e < 1e-7, "{b} {e}");
        let (_, e) = shape_error(&[3, 4], 10, &[2, 4], 10);
        assert!(e > 0.05);
        let t = Tone::default();
        assert_eq!(psnr(&[5, 7], 100, &[10, 14], 200, t, 1), f64::INFINITY);
        let p = psnr(&[0, 7], 100, &[10, 14], 200, t, 1);
        assert!(p.is_finite() && p > 0.0 && p < 20.0, "{p}"); // one pixel black against bright
    }

    #[test]
    fn weighted_slots_are_their_pixels() {
        // Slots shown by 1, 3 and 2 pixels: the weighted sums are the expanded pixels' sums.
        let (first, all, w) = ([3u32, 10, 0], [7u32, 19, 4], [1u32, 3, 2]);
        let expand = |v: &[u32]| -> Vec<u32> {
            v.iter()
                .zip(w)
                .flat_map(|(&c, k)| std::iter::repeat_n(c, k as usize))
                .collect()
        };
        let a = split_estimate(&expand(&first), 10, &expand(&all), 21).unwrap();
        let b = split_estimate_weighted(&first, 10, &all, 21, &w).unwrap();
        assert!((a - b).abs() <= 1e-12 * a, "{a} {b}");
        assert_eq!(split_estimate_weighted(&first, 10, &all, 21, &w[..2]), None);
    }

    #[test]
    fn a_sample_keeps_every_stride_th_block_in_order() {
        for len in [0, 1, 16, 17, 1 << 18, (1 << 18) + 1, 1_870_000, 2_073_601] {
            let sample = SlotSample::new(len);
            let v: Vec<u32> = (0..len as u32).collect();
            let mut kept = Vec::new();
            sample.gather(&v, &mut kept);
            assert_eq!(kept.len(), sample.sampled(), "{len}");
            assert!(kept.len() <= MAX_ESTIMATE_SLOTS + 16, "{len}");
            for (k, &s) in kept.iter().enumerate() {
                assert_eq!(sample.place(s as usize), Some(k));
            }
            let placed = (0..len).filter(|&s| sample.place(s).is_some()).count();
            assert_eq!(placed, kept.len(), "{len}");
        }
        // Past the limit the estimate reads a sample, and it is the full sums' over it.
        let len = 3 * MAX_ESTIMATE_SLOTS + 5;
        let all: Vec<u32> = (0..len)
            .map(|i| (i * 2654435761usize % 97) as u32 + 5)
            .collect();
        let first: Vec<u32> = all.iter().map(|&a| a / 2 + (a & 1)).collect();
        let w: Vec<u32> = (0..len).map(|i| 1 + (i % 3) as u32).collect();
        let sample = SlotSample::new(len);
        let (mut f, mut ws) = (Vec::new(), Vec::new());
        sample.gather(&first, &mut f);
        sample.gather(&w, &mut ws);
        let mut all_s = Vec::new();
        sample.gather(&all, &mut all_s);
        let expand = |v: &[u32]| -> Vec<u32> {
            v.iter()
                .zip(&ws)
                .flat_map(|(&c, &k)| std::iter::repeat_n(c, k as usize))
                .collect()
        };
        let a = split_estimate(&expand(&f), 1000, &expand(&all_s), 2000).unwrap();
        let b = split_estimate_weighted(&first, 1000, &all, 2000, &w).unwrap();
        assert!((a - b).abs() <= 1e-9 * a, "{a} {b}");
    }

    #[test]
    fn two_snapshots_give_the_best_split_of_all() {
        // Snapshots at doublings, photons arriving in uneven batches: the estimate from the
        // two kept is the one from the best of every snapshot ever taken.
        let table = CameraTable {
            width: 3,
            rows: 1,
            cells: vec![Some([0, 0, 0]), Some([1, 0, 0]), Some([2, 0, 0])],
            steps: 0,
        };
        let mut h = HalfSplit::new(&table);
        let mut map = HashCells::new();
        let mut history: Vec<(u64, Vec<u32>)> = Vec::new();
        let (mut n, mut s) = (0u64, 7u64);
        for _ in 0..200 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let batch = 1 + (s >> 58);
            for _ in 0..batch {
                n += 1;
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
                map.add([(s >> 62) as i32 % 3, 0, 0]);
            }
            let best = history
                .iter()
                .filter(|p| p.0 < n)
                .max_by_key(|p| p.0 as u128 * (n - p.0) as u128)
                .and_then(|(m, f)| split_estimate(f, *m, &counts(&h.cells, &map), n));
            assert_eq!(h.estimate(&map, n), best, "at {n}");
            h.observe(&map, n);
            if history.last().is_none_or(|l| n >= 2 * l.0) {
                history.push((n, counts(&h.cells, &map)));
            }
            assert!(h.snaps.len() <= HalfSplit::KEEP);
        }
    }

    #[test]
    fn split_estimate_of_poisson_noise() {
        // Independent Poisson-like counts (sums of Bernoulli photons): each pixel's relative
        // error after n photons is √((1−p)/(np)); the split must find it from the run alone.
        let mut s = 99u64;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let (pix, n, m) = (2000usize, 4000u64, 1000u64);
        let p = 0.05;
        let (mut first, mut all) = (vec![0u32; pix], vec![0u32; pix]);
        for k in 0..n {
            for i in 0..pix {
                if rnd() < p {
                    all[i] += 1;
                    first[i] += (k < m) as u32;
                }
            }
        }
        let truth = ((1.0 - p) / (n as f64 * p)).sqrt();
        let est = split_estimate(&first, m, &all, n).unwrap();
        assert!((est / truth - 1.0).abs() < 0.06, "{est} vs {truth}");
        assert!(split_estimate(&first, 0, &all, n).is_none());
        assert!(split_estimate(&first, n, &all, n).is_none());
    }

    #[test]
    fn half_split_snapshots_at_doublings() {
        let table = CameraTable {
            width: 2,
            rows: 1,
            cells: vec![Some([0, 0, 0]), Some([1, 0, 0])],
            steps: 0,
        };
        let mut h = HalfSplit::new(&table);
        let mut map = HashCells::new();
        for n in 1..=64u64 {
            map.add([(n % 2) as i32, 0, 0]);
            map.add([0, 0, 0]);
            h.observe(&map, n);
        }
        let kept: Vec<u64> = h.snaps.iter().map(|s| s.0).collect();
        assert_eq!(kept, vec![32, 64]);
        // At 64 photons the snapshot at 32 is the best split; the image is noise-free here
        // (every photon adds exactly the same), up to the alternation of the second cell.
        let e = h.estimate(&map, 64).unwrap();
        assert!(e < 0.05, "{e}");
        assert!(h.cached().is_some());
    }
}
