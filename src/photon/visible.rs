//! The map of what the image needs: counts for the cells some camera pixel reads, and nothing
//! else.
//!
//! The image reads one cell per pixel ([`CameraTable`]), so at scale 15 it needs at most
//! 1920 × 975 counts, where the room's volume has 573 million cells. [`VisibleMap`] keeps a
//! count for each distinct cell of the table, in a flat `Vec<u32>`; a landing anywhere else
//! counts in [`CellMap::total`] but is not stored. Counts of the cells it keeps are exactly
//! those of the full map for the same photons (tested in `tests/photon/visible.rs`).
//!
//! **Finding a cell's slot** without a hash map: the visible cells are sorted by (Z, Y, X)
//! key, and a table indexed by the (Y, Z) keys, over the box the visible cells span, gives
//! each row's first slot, first and last X keys and what kind of row it is, in one 12-byte
//! entry ([`Row`]). A row whose X keys are consecutive (a wall, the floor, a face of the
//! block) finds the slot by subtraction, from that entry and the next row's start alone: one
//! cache line, then the count's. So does a row of two runs (the two side walls, the floor on
//! either side of the block), from the runs' lengths. A row with keys between its runs (a far
//! wall or floor, where neighbouring pixels see every other cell) has a span table instead,
//! one `u16` per X key from its first to its last, read at the key. A landing outside the
//! box, or in a row with no visible cell (every landing deeper than the first layer of a side
//! wall), is rejected after that one load.
//!
//! **Memory** at scale 15 ([`VisibleMap::heap_bytes`]: 35.4 MB, against 47.6 with 20-byte
//! rows and 4-byte X keys): 12 bytes per (Y, Z) row (13.0 MB), 2 bytes per visible cell for
//! its X key (less the lowest) and 4 for its count (10.9 MB), the span tables of about a
//! thousand rows (3.1 MB), and 4 bytes per pixel for the pixel's slot
//! ([`VisibleMap::pixel_slots`], 8.3 MB), which the pixel pass reads instead of looking
//! anything up. A scaled scene's map is built from the rays' cells packed in 8 bytes as the
//! rays find them ([`VisibleMap::from_boxes`]), so the 16-byte-a-pixel camera table (30 MB)
//! is never built beside it.

use super::camera::CameraTable;
use super::map::{add_indices, Batch, CellMap};
use super::march::Cell;
use rayon::slice::ParallelSliceMut;

/// A pixel that shows no cell (its ray hit nothing).
pub const NO_SLOT: u32 = u32::MAX;

/// A (Y, Z) row of the slot table, in 12 bytes: its first slot, the X keys of its first and
/// last slots (less [`VisibleMap`]'s lowest X key), and what kind of row it is.
#[derive(Debug, Clone, Copy, Default)]
struct Row {
    /// The row's first slot.
    start: u32,
    /// The X key of the row's first slot, less the map's lowest (0 for a row with none).
    x0: u16,
    /// The X key of the row's last slot, less the map's lowest.
    x1: u16,
    /// Both 0: the row's keys are consecutive (or it has none). Else the row is gapped, and
    /// either `lead` (below [`SPAN_FLAG`]) and `trail` are the lengths of the consecutive runs
    /// of keys it starts and ends with (each at least 1, capped), or `lead` has [`SPAN_FLAG`]
    /// set and the row has a span table in [`VisibleMap::spans`], which starts at
    /// `(lead & !SPAN_FLAG) << 16 | trail`.
    lead: u16,
    trail: u16,
}

/// [`Row::lead`]'s mark of a row with a span table.
const SPAN_FLAG: u16 = 1 << 15;

/// An entry of [`VisibleMap::spans`] for an X key with no slot.
const NO_KEY: u16 = u16::MAX;

/// Counts for the cells a camera table reads.
#[derive(Debug, Clone)]
pub struct VisibleMap {
    /// The lowest X, Y and Z keys of the visible cells.
    xlo: i32,
    ylo: i32,
    zlo: i32,
    /// Rows (Y keys) and layers (Z keys) of the (Y, Z) table.
    ny: u32,
    nz: u32,
    /// Row `r = (z - zlo) * ny + (y - ylo)` holds the slots from `rows[r]`'s start to
    /// `rows[r + 1]`'s (the last entry closes the last row).
    rows: Vec<Row>,
    /// The X key of every slot less `xlo`, increasing within a row.
    xs: Vec<u16>,
    /// For each row with keys between its first and last runs (a far wall or floor, where
    /// neighbouring pixels see every other cell): an entry per X key from its first to its
    /// last, the key's slot less the row's first, or [`NO_KEY`].
    spans: Vec<u16>,
    /// The count of every slot.
    counts: Vec<u32>,
    /// Every landing, stored or not.
    total: u64,
    /// The slot each pixel reads, or [`NO_SLOT`].
    pixel_slots: Vec<u32>,
}

/// Bits of each coordinate in a packed (Z, Y, X) sort key.
const KEY_BITS: u32 = 21;

/// The packed key of a pixel that shows no cell.
const NO_PIXEL_KEY: u64 = u64::MAX;

/// `cell` packed as (Z, Y, X) keys above `lo`, [`KEY_BITS`] each, sorting as (Z, Y, X) do;
/// `None` when a key is below `lo` or too far above it.
fn pack(cell: Cell, lo: [i32; 3]) -> Option<u64> {
    let d = |a: usize| {
        let d = cell[a] as i64 - lo[a] as i64;
        (0..1 << KEY_BITS).contains(&d).then_some(d as u64)
    };
    Some(d(2)? << (2 * KEY_BITS) | d(1)? << KEY_BITS | d(0)?)
}

impl VisibleMap {
    /// The map of the cells `table` reads, all at 0.
    ///
    /// The visible cells must span fewer than 2^15 X keys and 2^21 Y and Z keys; the scenes
    /// a [`crate::photon::Config`] can ask for span at most a few thousand.
    pub fn new(table: &CameraTable) -> VisibleMap {
        let (lo, pixel_keys) = Self::pixel_keys(table);
        Self::build(lo, pixel_keys)
    }

    /// [`VisibleMap::new`], freeing the table (16 bytes a pixel) as soon as its cells are
    /// packed (8), so that the two are never held together with the map.
    pub fn from_table(table: CameraTable) -> VisibleMap {
        let (lo, pixel_keys) = Self::pixel_keys(&table);
        drop(table);
        Self::build(lo, pixel_keys)
    }

    /// The map of the cells a scaled scene's camera reads (the table of
    /// `camera::build_from_boxes`), built without that table: each pixel's cell is
    /// packed into 8 bytes as its ray finds it. `None` if a cell falls outside the packing's
    /// range (no shipped scene's does); [`VisibleMap::from_table`] then serves.
    pub fn from_boxes(scene: &super::scene::Scene) -> Option<VisibleMap> {
        use std::sync::atomic::{AtomicBool, Ordering};
        // Every cell a camera ray finds is within a step of the room: above these keys.
        let lo = scene.key_bounds(2.0).0;
        let outside = AtomicBool::new(false);
        let keys = super::camera::per_pixel_from_boxes(scene, NO_PIXEL_KEY, |c| {
            pack(c, lo).unwrap_or_else(|| {
                outside.store(true, Ordering::Relaxed);
                NO_PIXEL_KEY
            })
        });
        (!outside.into_inner()).then(|| Self::build(lo, keys))
    }

    /// The lowest key of the visible cells on each axis, and each pixel's cell packed above
    /// those ([`pack`]), or [`NO_PIXEL_KEY`].
    fn pixel_keys(table: &CameraTable) -> ([i32; 3], Vec<u64>) {
        let mut lo = [i32::MAX; 3];
        for c in table.cells.iter().flatten() {
            for k in 0..3 {
                lo[k] = lo[k].min(c[k]);
            }
        }
        let keys = table
            .cells
            .iter()
            .map(|c| {
                c.map_or(NO_PIXEL_KEY, |c| {
                    pack(c, lo).expect("the visible cells span more keys than a map holds")
                })
            })
            .collect();
        (lo, keys)
    }

    /// The map of the pixels' packed cells `pixel_keys`, packed above `base`.
    fn build(base: [i32; 3], pixel_keys: Vec<u64>) -> VisibleMap {
        let mask = (1u64 << KEY_BITS) - 1;
        let field = |k: u64, axis: u32| ((k >> (axis * KEY_BITS)) & mask) as u32;
        // The distinct cells, sorted by (Z, Y, X).
        let mut keys: Vec<u64> = pixel_keys
            .iter()
            .copied()
            .filter(|&k| k != NO_PIXEL_KEY)
            .collect();
        keys.par_sort_unstable();
        keys.dedup();
        // Keys from the lowest of each axis, and the box they span.
        let (mut dlo, mut dhi) = ([u32::MAX; 3], [0u32; 3]);
        for &k in &keys {
            for a in 0..3 {
                dlo[a] = dlo[a].min(field(k, a as u32));
                dhi[a] = dhi[a].max(field(k, a as u32));
            }
        }
        if keys.is_empty() {
            (dlo, dhi) = ([0; 3], [0; 3]);
        }
        let shift = (dlo[2] as u64) << (2 * KEY_BITS) | (dlo[1] as u64) << KEY_BITS | dlo[0] as u64;
        for k in &mut keys {
            *k -= shift; // no field is below its lowest, so nothing borrows across fields
        }
        let lo: [i32; 3] = std::array::from_fn(|a| base[a] + dlo[a] as i32);
        assert!(
            dhi[0] - dlo[0] < SPAN_FLAG as u32 - 1,
            "the visible cells span {} X keys, more than the slot table holds",
            dhi[0] - dlo[0] + 1
        );
        let (ny, nz) = if keys.is_empty() {
            (0, 0)
        } else {
            (dhi[1] - dlo[1] + 1, dhi[2] - dlo[2] + 1)
        };
        // Slots fit below NO_SLOT: a camera table has at most MAX_AREA pixels, far fewer.
        assert!(keys.len() < NO_SLOT as usize, "too many visible cells");
        let nrows = ny as usize * nz as usize;
        let mut rows = vec![Row::default(); nrows + 1];
        for &k in &keys {
            let (z, y) = (
                (k >> (2 * KEY_BITS)) as usize,
                ((k >> KEY_BITS) & mask) as usize,
            );
            rows[z * ny as usize + y + 1].start += 1;
        }
        for r in 0..nrows {
            rows[r + 1].start += rows[r].start;
        }
        let xs: Vec<u16> = keys.iter().map(|&k| (k & mask) as u16).collect();
        let slots = keys.len();
        drop(keys); // the X keys and the rows are all the look-up needs
        let mut spans = Vec::new();
        for r in 0..=nrows {
            let (a, b) = (
                rows[r].start,
                rows.get(r + 1).map_or(rows[r].start, |n| n.start),
            );
            let run = &xs[a as usize..b as usize];
            let (Some(&x0), Some(&x1)) = (run.first(), run.last()) else {
                continue;
            };
            let row = &mut rows[r];
            (row.x0, row.x1) = (x0, x1);
            if (x1 - x0) as usize == run.len() - 1 {
                continue; // consecutive keys: the slot by subtraction
            }
            // A gapped row: its runs cannot meet, as its keys are not all consecutive.
            let lead = run.windows(2).take_while(|w| w[1] == w[0] + 1).count() + 1;
            let trail = run
                .windows(2)
                .rev()
                .take_while(|w| w[1] == w[0] + 1)
                .count()
                + 1;
            if lead + trail < run.len() && run.len() < NO_KEY as usize {
                // Keys between the runs: one entry per X key of the row's span.
                let at = spans.len();
                assert!(at < 1 << 31, "span tables too long");
                (row.lead, row.trail) = (SPAN_FLAG | (at >> 16) as u16, at as u16);
                spans.resize(at + (x1 - x0) as usize + 1, NO_KEY);
                for (i, &x) in run.iter().enumerate() {
                    spans[at + (x - x0) as usize] = i as u16;
                }
            } else {
                let cap = |n: usize, max: u16| n.min(max as usize) as u16;
                (row.lead, row.trail) = (cap(lead, SPAN_FLAG - 1), cap(trail, u16::MAX));
            }
        }
        let mut m = VisibleMap {
            xlo: lo[0],
            ylo: lo[1],
            zlo: lo[2],
            ny,
            nz,
            rows,
            xs,
            spans,
            counts: vec![0; slots],
            total: 0,
            pixel_slots: Vec::new(),
        };
        m.pixel_slots = pixel_keys
            .iter()
            .map(|&k| {
                if k == NO_PIXEL_KEY {
                    return NO_SLOT;
                }
                let c: Cell = std::array::from_fn(|a| base[a] + field(k, a as u32) as i32);
                m.slot(c).unwrap_or(NO_SLOT)
            })
            .collect();
        m
    }

    /// The slot of `cell`, if a pixel reads it.
    #[inline]
    pub fn slot(&self, c: Cell) -> Option<u32> {
        let y = c[1].wrapping_sub(self.ylo) as u32;
        let z = c[2].wrapping_sub(self.zlo) as u32;
        if y >= self.ny || z >= self.nz {
            return None;
        }
        let r = z as usize * self.ny as usize + y as usize;
        let (row, next) = (self.rows[r], self.rows[r + 1]);
        let (a, b) = (row.start, next.start);
        let x = c[0].wrapping_sub(self.xlo);
        let d = x.wrapping_sub(row.x0 as i32) as u32;
        if row.lead == 0 {
            // Consecutive keys (or none): the slot by subtraction.
            return (d < b - a).then(|| a + d);
        }
        if d > (row.x1 - row.x0) as u32 {
            return None;
        }
        if row.lead & SPAN_FLAG != 0 {
            let at = ((row.lead & !SPAN_FLAG) as usize) << 16 | row.trail as usize;
            let o = self.spans[at + d as usize];
            return (o != NO_KEY).then_some(a + o as u32);
        }
        // A gapped row is most often two runs: the two side walls, or the floor on either
        // side of the block. Each finds the slot by subtraction; keys between are searched.
        let (lead, trail) = (row.lead as u32, row.trail as u32);
        if d < lead {
            return Some(a + d);
        }
        let e = (row.x1 as i32 - x) as u32; // d ≤ x1 - x0, so x ≤ x1
        if e < trail {
            return Some(b - 1 - e);
        }
        self.xs[(a + lead) as usize..(b - trail) as usize]
            .binary_search(&(x as u16))
            .ok()
            .map(|i| a + lead + i as u32)
    }

    /// Asks the CPU to bring `c`'s row entry into the cache (a hint, with no effect on any
    /// result; nothing on other targets).
    #[inline]
    fn prefetch_row(&self, c: Cell) {
        let y = c[1].wrapping_sub(self.ylo) as u32;
        let z = c[2].wrapping_sub(self.zlo) as u32;
        if y < self.ny && z < self.nz {
            let r = z as usize * self.ny as usize + y as usize;
            #[cfg(target_arch = "x86_64")]
            // SAFETY: SSE is part of x86_64; a prefetch reads nothing into the program, and
            // the pointer is to an element of `rows`, in bounds (r + 1 < rows.len()).
            unsafe {
                use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
                _mm_prefetch::<_MM_HINT_T0>(self.rows.as_ptr().add(r) as *const i8);
            }
            #[cfg(not(target_arch = "x86_64"))]
            let _ = r;
        }
    }

    /// Cells kept (distinct cells the camera reads).
    pub fn len(&self) -> usize {
        self.counts.len()
    }

    /// True when no pixel reads a cell.
    pub fn is_empty(&self) -> bool {
        self.counts.is_empty()
    }

    /// The slot each pixel of the table reads ([`NO_SLOT`] for none), row-major.
    pub fn pixel_slots(&self) -> &[u32] {
        &self.pixel_slots
    }

    /// The count of every slot.
    pub fn slot_counts(&self) -> &[u32] {
        &self.counts
    }

    /// Bytes held by the map's vectors (for the memory figures).
    pub fn heap_bytes(&self) -> usize {
        std::mem::size_of::<Row>() * self.rows.capacity()
            + 4 * (self.counts.capacity() + self.pixel_slots.capacity())
            + 2 * (self.xs.capacity() + self.spans.capacity())
    }

    /// The cell of `slot`.
    fn cell_of_slot(&self, slot: u32) -> Cell {
        // The row whose run holds the slot: the last row starting at or before it.
        let r = self.rows.partition_point(|row| row.start <= slot) - 1;
        let (z, y) = (r / self.ny as usize, r % self.ny as usize);
        [
            self.xlo + self.xs[slot as usize] as i32,
            self.ylo + y as i32,
            self.zlo + z as i32,
        ]
    }
}

/// Landings counted into a [`Batch`] of `map`'s slots as they happen: the batch
/// [`CellMap::prepare`] would make of the same landings. As there, each landing's row is
/// fetched a few landings before it is looked up ([`SlotSink::AHEAD`]) when the rows are too
/// big for a core's cache ([`SlotSink::FETCH_PAST`]); smaller rows are looked up at once.
#[derive(Debug)]
pub struct SlotSink<'a> {
    map: &'a VisibleMap,
    batch: Batch,
    /// The last landings, fetched and not yet looked up: `pending[(head + i) % AHEAD]`.
    pending: [Cell; SlotSink::AHEAD],
    head: usize,
    len: usize,
    /// True when rows are fetched ahead.
    ahead: bool,
}

impl<'a> SlotSink<'a> {
    /// Landings between a row's fetch and its look-up.
    pub const AHEAD: usize = 8;

    /// Row tables of more bytes than this are fetched ahead (at scale 15 it is 13 MB; at
    /// scale 1, 100 kB, always in cache, where the fetch would only cost).
    pub const FETCH_PAST: usize = 512 << 10;

    /// An empty batch of `map`'s slots, with room for `landings`.
    pub fn new(map: &'a VisibleMap, landings: usize) -> Self {
        SlotSink {
            map,
            batch: Batch {
                indices: Vec::with_capacity(landings),
                ..Batch::default()
            },
            pending: [[0; 3]; Self::AHEAD],
            head: 0,
            len: 0,
            ahead: std::mem::size_of::<Row>() * map.rows.len() > Self::FETCH_PAST,
        }
    }

    #[inline(always)]
    fn look_up(&mut self, cell: Cell) {
        match self.map.slot(cell) {
            Some(s) => self.batch.indices.push(s),
            None => self.batch.skipped += 1,
        }
    }

    /// The batch of every landing.
    pub fn finish(mut self) -> Batch {
        for i in 0..self.len {
            let c = self.pending[(self.head + i) % Self::AHEAD];
            self.look_up(c);
        }
        self.batch
    }
}

impl super::map::Landings for SlotSink<'_> {
    #[inline(always)]
    fn land(&mut self, cell: Cell) {
        if !self.ahead {
            return self.look_up(cell);
        }
        self.map.prefetch_row(cell);
        if self.len == Self::AHEAD {
            let oldest = self.pending[self.head];
            self.look_up(oldest);
            self.pending[self.head] = cell;
            self.head = (self.head + 1) % Self::AHEAD;
        } else {
            self.pending[(self.head + self.len) % Self::AHEAD] = cell;
            self.len += 1;
        }
    }
}

impl CellMap for VisibleMap {
    #[inline]
    fn add(&mut self, cell: Cell) {
        self.total += 1;
        if let Some(s) = self.slot(cell) {
            let c = &mut self.counts[s as usize];
            *c = c.saturating_add(1);
        }
    }

    fn prepare(&self, hits: Vec<Cell>) -> Batch {
        // The row of a landing a few ahead is fetched while this one is looked up: at scale 15
        // the rows (21 MB at scale 15) are far bigger than a core's cache, and the look-up waits on them.
        const AHEAD: usize = 12;
        let mut indices = Vec::with_capacity(hits.len());
        for (i, &c) in hits.iter().enumerate() {
            if let Some(&next) = hits.get(i + AHEAD) {
                self.prefetch_row(next);
            }
            if let Some(s) = self.slot(c) {
                indices.push(s);
            }
        }
        Batch {
            skipped: (hits.len() - indices.len()) as u64,
            indices,
            cells: Vec::new(),
        }
    }

    fn add_batches(&mut self, batches: &[Batch]) {
        let n = add_indices(&mut self.counts, batches);
        self.total += n;
        for b in batches {
            self.total += b.skipped;
            for &c in &b.cells {
                self.add(c);
            }
        }
    }

    #[inline]
    fn get(&self, cell: Cell) -> u32 {
        self.slot(cell).map_or(0, |s| self.counts[s as usize])
    }

    fn cells(&self) -> Vec<(Cell, u32)> {
        let mut v: Vec<(Cell, u32)> = (0..self.counts.len() as u32)
            .filter(|&s| self.counts[s as usize] > 0)
            .map(|s| (self.cell_of_slot(s), self.counts[s as usize]))
            .collect();
        v.sort_unstable();
        v
    }

    fn total(&self) -> u64 {
        self.total
    }

    fn kind(&self) -> &'static str {
        "visible cells"
    }

    fn as_visible(&self) -> Option<&VisibleMap> {
        Some(self)
    }

    fn pixel_counts(&self, table: &CameraTable, out: &mut Vec<u32>) {
        if self.pixel_slots.len() != table.cells.len() {
            return super::map::pixel_counts_by_cell(self, table, out);
        }
        out.clear();
        out.extend(
            self.pixel_slots
                .iter()
                .map(|&s| self.counts.get(s as usize).copied().unwrap_or(0)),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photon::camera;
    use crate::photon::scene::{solid_js, Scene};

    #[test]
    fn every_pixel_cell_has_a_slot_and_others_do_not() {
        for scene in [Scene::dweet(), Scene::scaled(3).unwrap()] {
            let t = if scene.is_dweet() {
                camera::build(&scene, solid_js)
            } else {
                camera::build(&scene, |p| scene.solid(p))
            };
            let m = VisibleMap::new(&t);
            let mut distinct: Vec<Cell> = t.cells.iter().flatten().copied().collect();
            distinct.sort_unstable();
            distinct.dedup();
            assert_eq!(m.len(), distinct.len());
            for (i, c) in t.cells.iter().enumerate() {
                let s = m.slot(c.unwrap()).expect("a pixel's cell has a slot");
                assert_eq!(m.pixel_slots()[i], s);
                assert_eq!(m.cell_of_slot(s), c.unwrap());
            }
            // Cells one layer deeper than a wall, and far outside, have none.
            let mut outside = 0;
            for c in &distinct {
                for d in [[0, 0, -1], [0, -1, 0], [-1, 0, 0], [1, 0, 0], [0, 1, 0]] {
                    let o = [c[0] + d[0], c[1] + d[1], c[2] + d[2]];
                    match m.slot(o) {
                        Some(s) => assert_eq!(m.cell_of_slot(s), o),
                        None => outside += 1,
                    }
                }
            }
            assert!(outside > distinct.len());
            assert_eq!(m.slot([i32::MAX, i32::MIN, 0]), None);
        }
    }

    #[test]
    fn a_map_from_the_boxes_is_the_map_from_the_table() {
        for k in [1, 3, 8] {
            let scene = Scene::scaled(k).unwrap();
            let t = camera::build_from_boxes(&scene);
            let a = VisibleMap::new(&t);
            let b = VisibleMap::from_boxes(&scene).expect("the scene packs");
            assert_eq!(a.pixel_slots(), b.pixel_slots(), "scale {k}");
            assert_eq!(a.len(), b.len());
            assert_eq!(
                (a.xlo, a.ylo, a.zlo, a.ny, a.nz),
                (b.xlo, b.ylo, b.zlo, b.ny, b.nz)
            );
            assert_eq!(a.spans, b.spans);
            for s in 0..a.len() as u32 {
                assert_eq!(a.cell_of_slot(s), b.cell_of_slot(s));
            }
            let c = VisibleMap::from_table(t);
            assert_eq!(c.pixel_slots(), a.pixel_slots());
        }
    }

    #[test]
    fn every_kind_of_row_finds_exactly_its_keys() {
        // At scale 3 the table has all three kinds of row: consecutive keys (near walls),
        // two runs (the side walls), and keys between runs (the far wall, every other cell).
        let scene = Scene::scaled(3).unwrap();
        let t = camera::build(&scene, |p| scene.solid(p));
        let m = VisibleMap::new(&t);
        let keys: std::collections::BTreeSet<Cell> = t.cells.iter().flatten().copied().collect();
        let (mut plain, mut two_runs, mut spans) = (0, 0, 0);
        for r in 0..m.rows.len() - 1 {
            let (row, next) = (m.rows[r], m.rows[r + 1]);
            if row.start == next.start {
                continue;
            }
            match (row.lead != 0, row.lead & SPAN_FLAG != 0) {
                (false, _) => plain += 1,
                (true, false) => two_runs += 1,
                (true, true) => spans += 1,
            }
            let (y, z) = (
                m.ylo + (r % m.ny as usize) as i32,
                m.zlo + (r / m.ny as usize) as i32,
            );
            let x0 = m.xlo + row.x0 as i32;
            for x in x0 - 3..=m.xlo + row.x1 as i32 + 3 {
                let c = [x, y, z];
                match m.slot(c) {
                    Some(s) => assert_eq!(m.cell_of_slot(s), c),
                    None => assert!(!keys.contains(&c), "{c:?} has no slot"),
                }
            }
        }
        assert!(
            plain > 0 && two_runs > 0 && spans > 0,
            "{plain} {two_runs} {spans}"
        );
    }
}
