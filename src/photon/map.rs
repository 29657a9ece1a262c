//! The photon map: a count per cell, behind the small [`CellMap`] trait.
//!
//! The dweet keeps its map on `u`, the dweet function object, with string keys: `k=[~X,~Y,~Z]`
//! is coerced to `"-89,-13,-65"`, `u[k]|=z` turns a missing property into 0, and `u[k]++` counts.
//! None of that is needed here: a key is the three integers themselves ([`Cell`]), and a count
//! is a `u32`. The room is bounded, so the default map is a [`DenseGrid`] over the cells photons
//! can reach; [`HashCells`] (an Fx hash map) is the general one, used when a grid would be too
//! large, and kept to measure the grid against. Both give the same counts (tested).
//!
//! Counts saturate at `u32::MAX`: a cell that reaches it stays there (and its pixel at full
//! grey), while [`CellMap::total`], a `u64`, goes on counting every landing. In the JavaScript,
//! `u[k]|=z` would make a count past 2^31-1 negative (ToInt32), and the pixel black. The
//! brightest cell of the dweet's room, the ceiling over the light, gets 6.8·10⁻⁴ landings per
//! photon (`dweet` model; 7.8·10⁻⁴ for `ideal`; measured over 10 M photons), so it saturates
//! after 6.3·10^12 photons (5.5·10^12): six days at 10 M photons per second.
//! Tested from counts set near the limit ([`DenseGrid::set`], [`HashCells::set`]).

use super::march::Cell;
use rustc_hash::FxHashMap;

/// A map from cells to photon counts.
pub trait CellMap: Send + Sync + std::fmt::Debug {
    /// Adds one count to `cell` (`u[k]|=z,u[k]++`).
    fn add(&mut self, cell: Cell);
    /// Adds one count to each of `cells`.
    fn add_all(&mut self, cells: &[Cell]) {
        for &c in cells {
            self.add(c);
        }
    }
    /// Turns one batch of landings into what [`add_batches`](Self::add_batches) takes. Called
    /// on the tracing threads, right after the batch is traced, so a map may do its per-cell
    /// work there (the grid finds each cell's index). By default the cells are kept as they are.
    fn prepare(&self, hits: Vec<Cell>) -> Batch {
        Batch {
            indices: Vec::new(),
            cells: hits,
            skipped: 0,
        }
    }
    /// Adds one count for every landing of every batch, in any order (the counts are the same
    /// as adding them one by one). Called inside the tracing pool, so a map may spread the
    /// work over its threads.
    fn add_batches(&mut self, batches: &[Batch]) {
        for b in batches {
            debug_assert!(
                b.indices.is_empty(),
                "indices belong to the map that made them"
            );
            self.add_all(&b.cells);
        }
    }
    /// The count of `cell` (0 if never hit: the JavaScript's `undefined`).
    fn get(&self, cell: Cell) -> u32;
    /// Every cell with a count, sorted by key.
    fn cells(&self) -> Vec<(Cell, u32)>;
    /// The sum of all counts.
    fn total(&self) -> u64;
    /// A short name for messages and benchmarks.
    fn kind(&self) -> &'static str;
    /// The geometry of a dense grid, for a tracer that makes a [`Batch`]'s indices itself
    /// (the fast model's lanes); `None` for a map without one.
    fn grid_index(&self) -> Option<GridIndex> {
        None
    }
    /// The count each pixel of `table` shows (0 for a pixel that shows no cell), into `out`
    /// (cleared first): what the pixel pass reads. By default a [`get`](Self::get) per pixel;
    /// a map that knows the pixels' slots ([`super::visible::VisibleMap`]) reads them directly.
    fn pixel_counts(&self, table: &super::camera::CameraTable, out: &mut Vec<u32>) {
        pixel_counts_by_cell(self, table, out)
    }
    /// The map as a [`super::visible::VisibleMap`], if it is one (the pixel pass reads its
    /// pixels' slots).
    fn as_visible(&self) -> Option<&super::visible::VisibleMap> {
        None
    }
}

/// [`CellMap::pixel_counts`] by a [`CellMap::get`] per pixel.
pub fn pixel_counts_by_cell<M: CellMap + ?Sized>(
    map: &M,
    table: &super::camera::CameraTable,
    out: &mut Vec<u32>,
) {
    out.clear();
    out.extend(table.cells.iter().map(|c| c.map_or(0, |c| map.get(c))));
}

/// Adds one (saturating) to `counts[i]` for every index `i` of every batch, on the pool's
/// threads without atomics: the counts are cut into one contiguous part per thread, and each
/// thread adds the indices that fall in its own part, reading every batch's indices (a
/// sequential read of 4 bytes a landing). Saturating adds of one, so the counts do not depend
/// on the order. Returns the number of indices.
pub fn add_indices(counts: &mut [u32], batches: &[Batch]) -> u64 {
    use rayon::prelude::*;
    let parts = rayon::current_num_threads().max(1);
    let n: usize = batches.iter().map(|b| b.indices.len()).sum();
    let chunk = counts.len().div_ceil(parts).max(1);
    if parts == 1 || n < 4096 {
        for i in batches.iter().flat_map(|b| &b.indices) {
            let c = &mut counts[*i as usize];
            *c = c.saturating_add(1);
        }
    } else {
        counts
            .par_chunks_mut(chunk)
            .enumerate()
            .for_each(|(k, part)| {
                let base = (k * chunk) as u32;
                for b in batches {
                    add_part(part, base, &b.indices);
                }
            });
    }
    n as u64
}

/// Adds the indices that fall in `part` (the counts from `base` on), fetching the count of an
/// index a few ahead while this one is added: a large map's counts are far from the cache.
#[inline]
fn add_part(part: &mut [u32], base: u32, indices: &[u32]) {
    const AHEAD: usize = 16;
    for (k, i) in indices.iter().enumerate() {
        #[cfg(target_arch = "x86_64")]
        if let Some(next) = indices.get(k + AHEAD) {
            let j = next.wrapping_sub(base) as usize;
            if j < part.len() {
                // SAFETY: SSE is part of x86_64; a prefetch is a hint that reads nothing into
                // the program, and the pointer is to an element of `part`, in bounds.
                unsafe {
                    use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
                    _mm_prefetch::<_MM_HINT_T0>(part.as_ptr().add(j) as *const i8);
                }
            }
        }
        let j = i.wrapping_sub(base) as usize;
        if j < part.len() {
            part[j] = part[j].saturating_add(1);
        }
    }
}

/// Where a [`DenseGrid`] keeps each cell: its key range and its row-major layout (x fastest).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridIndex {
    /// The lowest key on each axis.
    pub lo: Cell,
    /// Cells on each axis.
    pub dims: [u32; 3],
}

impl GridIndex {
    /// The index of `cell` in the grid, if it is inside.
    #[inline]
    pub fn index(&self, c: Cell) -> Option<u32> {
        let x = c[0].wrapping_sub(self.lo[0]) as u32;
        let y = c[1].wrapping_sub(self.lo[1]) as u32;
        let z = c[2].wrapping_sub(self.lo[2]) as u32;
        if x < self.dims[0] && y < self.dims[1] && z < self.dims[2] {
            Some((z * self.dims[1] + y) * self.dims[0] + x)
        } else {
            None
        }
    }
}

/// One traced batch's landings, prepared by a map ([`CellMap::prepare`]): grid indices for the
/// cells a grid holds, cells for the rest, and how many landings the map does not store.
#[derive(Debug, Clone, Default)]
pub struct Batch {
    /// Indices into the map that prepared the batch.
    pub indices: Vec<u32>,
    /// Cells counted one by one.
    pub cells: Vec<Cell>,
    /// Landings the map counts in its total only (cells no pixel reads, for a
    /// [`super::visible::VisibleMap`]).
    pub skipped: u64,
}

/// Where a tracer puts its landings: a list of cells for [`CellMap::prepare`] to turn into a
/// [`Batch`] later, or straight into a batch (`visible::SlotSink`), which spares the
/// list and lets the look-ups run beside the tracing.
pub trait Landings {
    /// One landing in `cell`.
    fn land(&mut self, cell: Cell);
}

impl Landings for Vec<Cell> {
    #[inline(always)]
    fn land(&mut self, cell: Cell) {
        self.push(cell);
    }
}

/// The largest dense grid, in bytes, before the map falls back to a hash map.
pub const MAX_GRID_BYTES: u64 = 512 << 20;

/// A dense grid of counts over a box of keys, with a hash map for any key outside it, so a
/// photon that strays past the bounds is still counted.
#[derive(Debug, Clone)]
pub struct DenseGrid {
    lo: Cell,
    dims: [usize; 3],
    counts: Vec<u32>,
    outside: FxHashMap<Cell, u32>,
    total: u64,
}

impl DenseGrid {
    /// A grid over the inclusive key range `lo..=hi`; `None` if it is empty or would take more
    /// than [`MAX_GRID_BYTES`].
    pub fn new(lo: Cell, hi: Cell) -> Option<DenseGrid> {
        let mut dims = [0usize; 3];
        for a in 0..3 {
            if hi[a] < lo[a] {
                return None;
            }
            dims[a] = (hi[a] as i64 - lo[a] as i64 + 1) as usize;
        }
        let n = dims
            .iter()
            .try_fold(1u64, |acc, &d| acc.checked_mul(d as u64))?;
        if n.checked_mul(4)? > MAX_GRID_BYTES {
            return None;
        }
        Some(DenseGrid {
            lo,
            dims,
            counts: vec![0; n as usize],
            outside: FxHashMap::default(),
            total: 0,
        })
    }

    /// The index of `cell` in the grid, if it is inside.
    #[inline]
    pub fn index(&self, c: Cell) -> Option<usize> {
        let x = c[0].wrapping_sub(self.lo[0]) as u32 as usize;
        let y = c[1].wrapping_sub(self.lo[1]) as u32 as usize;
        let z = c[2].wrapping_sub(self.lo[2]) as u32 as usize;
        if x < self.dims[0] && y < self.dims[1] && z < self.dims[2] {
            Some((z * self.dims[1] + y) * self.dims[0] + x)
        } else {
            None
        }
    }

    /// Sets the count of `cell` (to restore a map, or to start a test near the limit); the
    /// total changes by the difference.
    pub fn set(&mut self, cell: Cell, count: u32) {
        let old = match self.index(cell) {
            Some(i) => std::mem::replace(&mut self.counts[i], count),
            None => self.outside.insert(cell, count).unwrap_or(0),
        };
        self.total = (self.total + count as u64).saturating_sub(old as u64);
    }

    /// The count at a grid index from [`index`](Self::index).
    #[inline]
    pub fn at(&self, i: usize) -> u32 {
        self.counts[i]
    }
}

impl CellMap for DenseGrid {
    #[inline]
    fn add(&mut self, cell: Cell) {
        self.total += 1;
        match self.index(cell) {
            Some(i) => self.counts[i] = self.counts[i].saturating_add(1),
            None => {
                let c = self.outside.entry(cell).or_insert(0);
                *c = c.saturating_add(1);
            }
        }
    }

    fn add_all(&mut self, cells: &[Cell]) {
        for &c in cells {
            self.add(c);
        }
    }

    fn prepare(&self, hits: Vec<Cell>) -> Batch {
        let mut b = Batch {
            indices: Vec::with_capacity(hits.len()),
            cells: Vec::new(),
            skipped: 0,
        };
        for c in hits {
            match self.index(c) {
                Some(i) => b.indices.push(i as u32),
                None => b.cells.push(c),
            }
        }
        b
    }

    /// On the pool's threads, without atomics ([`add_indices`]); the cells outside the grid
    /// follow, in order.
    fn add_batches(&mut self, batches: &[Batch]) {
        self.total += add_indices(&mut self.counts, batches);
        for c in batches.iter().flat_map(|b| &b.cells) {
            self.add(*c);
        }
    }

    #[inline]
    fn get(&self, cell: Cell) -> u32 {
        match self.index(cell) {
            Some(i) => self.counts[i],
            None => self.outside.get(&cell).copied().unwrap_or(0),
        }
    }

    fn cells(&self) -> Vec<(Cell, u32)> {
        let [dx, dy, _] = self.dims;
        let mut v: Vec<(Cell, u32)> = self
            .counts
            .iter()
            .enumerate()
            .filter(|(_, &n)| n > 0)
            .map(|(i, &n)| {
                let (x, y, z) = (i % dx, (i / dx) % dy, i / (dx * dy));
                (
                    [
                        self.lo[0] + x as i32,
                        self.lo[1] + y as i32,
                        self.lo[2] + z as i32,
                    ],
                    n,
                )
            })
            .collect();
        v.extend(self.outside.iter().map(|(k, n)| (*k, *n)));
        v.sort_unstable();
        v
    }

    fn total(&self) -> u64 {
        self.total
    }

    fn kind(&self) -> &'static str {
        "dense grid"
    }

    fn grid_index(&self) -> Option<GridIndex> {
        Some(GridIndex {
            lo: self.lo,
            dims: self.dims.map(|d| d as u32),
        })
    }
}

/// A hash map of counts: any key, memory in proportion to the cells hit.
#[derive(Debug, Clone, Default)]
pub struct HashCells {
    counts: FxHashMap<Cell, u32>,
    total: u64,
}

impl HashCells {
    /// An empty map.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets the count of `cell`, as [`DenseGrid::set`].
    pub fn set(&mut self, cell: Cell, count: u32) {
        let old = self.counts.insert(cell, count).unwrap_or(0);
        self.total = (self.total + count as u64).saturating_sub(old as u64);
    }
}

impl CellMap for HashCells {
    #[inline]
    fn add(&mut self, cell: Cell) {
        self.total += 1;
        let c = self.counts.entry(cell).or_insert(0);
        *c = c.saturating_add(1);
    }

    #[inline]
    fn get(&self, cell: Cell) -> u32 {
        self.counts.get(&cell).copied().unwrap_or(0)
    }

    fn cells(&self) -> Vec<(Cell, u32)> {
        let mut v: Vec<(Cell, u32)> = self.counts.iter().map(|(k, n)| (*k, *n)).collect();
        v.sort_unstable();
        v
    }

    fn total(&self) -> u64 {
        self.total
    }

    fn kind(&self) -> &'static str {
        "hash map"
    }
}

/// The map for cells in `lo..=hi`: a dense grid when it fits in [`MAX_GRID_BYTES`], otherwise a
/// hash map, with the reason as the second value.
pub fn for_bounds(lo: Cell, hi: Cell) -> (Box<dyn CellMap>, Option<String>) {
    match DenseGrid::new(lo, hi) {
        Some(g) => (Box::new(g), None),
        None => {
            let cells: f64 = (0..3)
                .map(|a| (hi[a] as f64 - lo[a] as f64 + 1.0).max(0.0))
                .product();
            let why = format!(
                "a dense grid of {cells:.0} cells would take {:.0} MiB (limit {} MiB): using a hash map",
                cells * 4.0 / 1048576.0,
                MAX_GRID_BYTES >> 20
            );
            (Box::new(HashCells::new()), Some(why))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn batches_in_parallel_count_as_one_by_one() {
        // Also through the default (cells only) path of the hash map.
        let mut h = HashCells::new();
        let (lo, hi) = ([-10, -5, -3], [4, 2, 7]);
        let mut s = 99u64;
        let batches: Vec<Vec<Cell>> = (0..16)
            .map(|_| {
                (0..5000)
                    .map(|_| {
                        s = s
                            .wrapping_mul(6364136223846793005)
                            .wrapping_add(1442695040888963407);
                        // Mostly inside, some outside, many on the same few cells.
                        let r = |sh: u32, m: u64| ((s >> sh) % m) as i32;
                        [r(10, 18) - 12, r(20, 9) - 5, r(30, 12) - 4]
                    })
                    .collect()
            })
            .collect();
        let mut one = DenseGrid::new(lo, hi).unwrap();
        batches.iter().for_each(|b| one.add_all(b));
        for threads in [1, 2, 4] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut par = DenseGrid::new(lo, hi).unwrap();
            par.counts[0] = u32::MAX - 3; // saturates in parallel too
            pool.install(|| {
                let prepared: Vec<Batch> = batches.iter().map(|b| par.prepare(b.clone())).collect();
                par.add_batches(&prepared)
            });
            let mut expect = one.clone();
            expect.counts[0] = (u32::MAX - 3).saturating_add(one.counts[0]);
            assert_eq!(par.cells(), expect.cells(), "{threads} threads");
            assert_eq!(par.total(), one.total());
        }
        let prepared: Vec<Batch> = batches.iter().map(|b| h.prepare(b.clone())).collect();
        h.add_batches(&prepared);
        assert_eq!(h.cells(), one.cells());
        assert!(one.outside.len() > 10 && one.counts[0] > 4);
    }

    #[test]
    fn grid_and_hash_agree_inside_and_outside() {
        let mut g = DenseGrid::new([-10, -5, -3], [4, 2, 7]).unwrap();
        let mut h = HashCells::new();
        let mut s = 12345u64;
        for _ in 0..20_000 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let c = [
                ((s >> 33) % 20) as i32 - 12,
                ((s >> 40) % 10) as i32 - 6,
                ((s >> 50) % 14) as i32 - 4,
            ];
            g.add(c);
            h.add(c);
        }
        assert_eq!(g.cells(), h.cells());
        assert_eq!(g.total(), 20_000);
        assert_eq!(g.get([-12, -6, -4]), h.get([-12, -6, -4]));
        assert_eq!(g.get([100, 0, 0]), 0);
    }

    #[test]
    fn counts_saturate_and_totals_do_not() {
        let near = u32::MAX - 2;
        let mut g = DenseGrid::new([0; 3], [3; 3]).unwrap();
        let mut h = HashCells::new();
        // Inside the grid, in the grid's outside map, and in the hash map.
        for c in [[1, 2, 3], [50, 0, 0]] {
            g.set(c, near);
            h.set(c, near);
        }
        assert_eq!((g.total(), h.total()), (2 * near as u64, 2 * near as u64));
        for _ in 0..5 {
            for c in [[1, 2, 3], [50, 0, 0]] {
                g.add(c);
                h.add(c);
            }
        }
        for c in [[1, 2, 3], [50, 0, 0]] {
            assert_eq!((g.get(c), h.get(c)), (u32::MAX, u32::MAX));
        }
        // Every landing is in the total, past u32 and past the saturated counts.
        let total = 2 * near as u64 + 10;
        assert!(total > u32::MAX as u64);
        assert_eq!((g.total(), h.total()), (total, total));
        assert_eq!(g.cells(), h.cells());
        // Setting again replaces the count and moves the total by the difference.
        g.set([1, 2, 3], 7);
        assert_eq!(g.get([1, 2, 3]), 7);
        assert_eq!(g.total(), total - (u32::MAX as u64 - 7));
    }

    #[test]
    fn too_large_grids_fall_back() {
        assert!(DenseGrid::new([0; 3], [-1, 0, 0]).is_none());
        let (m, why) = for_bounds([0; 3], [4095; 3]);
        assert_eq!(m.kind(), "hash map");
        assert!(why.unwrap().contains("MiB"));
        let (m, why) = for_bounds([0; 3], [9; 3]);
        assert_eq!((m.kind(), why), ("dense grid", None));
    }
}
