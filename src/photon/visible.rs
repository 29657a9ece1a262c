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
//! each row's first slot, first and last X keys and the lengths of the runs of consecutive
//! keys it starts and ends with, in one 20-byte entry ([`Row`]). A row whose X keys are
//! consecutive (a wall, the floor, a face of the block) finds the slot by subtraction, from
//! that entry and the next row's start alone: one cache line, then the count's. So does a
//! row of two runs (the two side walls, the floor on either side of the block). A row with
//! keys between its runs (a far wall or floor, where neighbouring pixels see every other
//! cell) has a span table, one `u16` per X key from its first to its last, read at the key.
//! A landing outside the box, or in a row with no visible cell (every landing deeper than
//! the first layer of a side wall), is rejected after that one load. At scale 15 the
//! structure takes 47.7 MB (measured with [`VisibleMap::heap_bytes`]): 20 bytes per (Y, Z)
//! row, 4 + 4 bytes per visible cell for its X key and its count, the span tables of about
//! a thousand rows, and 4 bytes per pixel for the pixel's slot ([`VisibleMap::pixel_slots`]),
//! which the pixel pass reads instead of looking anything up.

use super::camera::CameraTable;
use super::map::{add_indices, Batch, CellMap};
use super::march::Cell;
use rayon::slice::ParallelSliceMut;

/// A pixel that shows no cell (its ray hit nothing).
pub const NO_SLOT: u32 = u32::MAX;

/// A (Y, Z) row of the slot table: its first slot, the X keys of its first and last, and the
/// lengths of the consecutive runs of keys it starts and ends with.
#[derive(Debug, Clone, Copy, Default)]
struct Row {
    /// The row's first slot.
    start: u32,
    /// The X key of the row's first slot (0 for a row with none).
    x0: i32,
    /// The X key of the row's last slot.
    x1: i32,
    /// The lengths of the leading (low 16 bits) and trailing (high 16 bits) runs of
    /// consecutive keys of a gapped row (keys not all consecutive), each capped at
    /// `u16::MAX`; 0 for a row whose keys are consecutive (or that has none).
    runs: u32,
    /// For a gapped row with keys between its runs: where its span's entries start in
    /// [`VisibleMap::spans`]; else [`NO_SPAN`].
    span: u32,
}

/// [`Row::span`] of a row that has no span table.
const NO_SPAN: u32 = u32::MAX;

/// An entry of [`VisibleMap::spans`] for an X key with no slot.
const NO_KEY: u16 = u16::MAX;

/// Counts for the cells a camera table reads.
#[derive(Debug, Clone)]
pub struct VisibleMap {
    /// The lowest Y and Z keys of the visible cells.
    ylo: i32,
    zlo: i32,
    /// Rows (Y keys) and layers (Z keys) of the (Y, Z) table.
    ny: u32,
    nz: u32,
    /// Row `r = (z - zlo) * ny + (y - ylo)` holds the slots from `rows[r]`'s start to
    /// `rows[r + 1]`'s (the last entry closes the last row).
    rows: Vec<Row>,
    /// The X key of every slot, increasing within a row.
    xs: Vec<i32>,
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

impl VisibleMap {
    /// The map of the cells `table` reads, all at 0.
    pub fn new(table: &CameraTable) -> VisibleMap {
        let mut cells: Vec<Cell> = table.cells.iter().flatten().copied().collect();
        cells.par_sort_unstable_by_key(|c| (c[2], c[1], c[0]));
        cells.dedup();
        let (mut ylo, mut yhi, mut zlo, mut zhi) = (0, -1, 0, -1);
        if let (Some(first), Some(last)) = (cells.first(), cells.last()) {
            (zlo, zhi) = (first[2], last[2]);
            ylo = cells.iter().map(|c| c[1]).min().unwrap_or(0);
            yhi = cells.iter().map(|c| c[1]).max().unwrap_or(-1);
        }
        let ny = (yhi as i64 - ylo as i64 + 1).max(0) as u32;
        let nz = (zhi as i64 - zlo as i64 + 1).max(0) as u32;
        let rows = ny as usize * nz as usize;
        let mut row_start = vec![0u32; rows + 1];
        for c in &cells {
            let r = (c[2] - zlo) as usize * ny as usize + (c[1] - ylo) as usize;
            row_start[r + 1] += 1;
        }
        for r in 0..rows {
            row_start[r + 1] += row_start[r];
        }
        let xs: Vec<i32> = cells.iter().map(|c| c[0]).collect();
        // Slots fit below NO_SLOT: a camera table has at most MAX_AREA pixels, far fewer.
        assert!(cells.len() < NO_SLOT as usize, "too many visible cells");
        let slots = cells.len();
        drop(cells); // the X keys and the rows are all the look-up needs
        let mut spans = Vec::new();
        let rows = (0..=rows)
            .map(|r| {
                let (a, b) = (
                    row_start[r],
                    row_start.get(r + 1).copied().unwrap_or(row_start[r]),
                );
                let run = &xs[a as usize..b as usize];
                let gapped = run.len() > 1
                    && run[run.len() - 1].wrapping_sub(run[0]) as u32 != run.len() as u32 - 1;
                // The runs of a gapped row: they cannot meet, as its keys are not all consecutive.
                let lead = run.windows(2).take_while(|w| w[1] == w[0] + 1).count() + 1;
                let trail = run
                    .windows(2)
                    .rev()
                    .take_while(|w| w[1] == w[0] + 1)
                    .count()
                    + 1;
                let cap = |n: usize| n.min(u16::MAX as usize) as u32;
                let mut span = NO_SPAN;
                if gapped && lead + trail < run.len() && run.len() < NO_KEY as usize {
                    // Keys between the runs: one entry per X key of the row's span.
                    span = spans.len() as u32;
                    let x0 = run[0];
                    spans.resize(spans.len() + (run[run.len() - 1] - x0) as usize + 1, NO_KEY);
                    for (i, &x) in run.iter().enumerate() {
                        spans[span as usize + (x - x0) as usize] = i as u16;
                    }
                }
                Row {
                    start: a,
                    x0: run.first().copied().unwrap_or(0),
                    x1: run.last().copied().unwrap_or(0),
                    runs: if gapped {
                        cap(lead) | cap(trail) << 16
                    } else {
                        0
                    },
                    span,
                }
            })
            .collect();
        let mut m = VisibleMap {
            ylo,
            zlo,
            ny,
            nz,
            rows,
            xs,
            spans,
            counts: vec![0; slots],
            total: 0,
            pixel_slots: Vec::new(),
        };
        m.pixel_slots = table
            .cells
            .iter()
            .map(|c| c.and_then(|c| m.slot(c)).unwrap_or(NO_SLOT))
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
        let d = c[0].wrapping_sub(row.x0) as u32;
        if row.runs == 0 {
            // Consecutive keys (or none): the slot by subtraction.
            return (d < b - a).then(|| a + d);
        }
        // A gapped row is most often two runs: the two side walls, or the floor on either
        // side of the block. Each finds the slot by subtraction; keys between are searched.
        let (lead, trail) = (row.runs & 0xffff, row.runs >> 16);
        if d < lead {
            return Some(a + d);
        }
        let e = row.x1.wrapping_sub(c[0]) as u32;
        if e < trail {
            return Some(b - 1 - e);
        }
        if d >= row.x1.wrapping_sub(row.x0) as u32 {
            return None;
        }
        if row.span != NO_SPAN {
            let o = self.spans[row.span as usize + d as usize];
            return (o != NO_KEY).then_some(a + o as u32);
        }
        self.xs[(a + lead) as usize..(b - trail) as usize]
            .binary_search(&c[0])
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
            + 4 * (self.xs.capacity() + self.counts.capacity() + self.pixel_slots.capacity())
            + 2 * self.spans.capacity()
    }

    /// The cell of `slot`.
    fn cell_of_slot(&self, slot: u32) -> Cell {
        // The row whose run holds the slot: the last row starting at or before it.
        let r = self.rows.partition_point(|row| row.start <= slot) - 1;
        let (z, y) = (r / self.ny as usize, r % self.ny as usize);
        [
            self.xs[slot as usize],
            self.ylo + y as i32,
            self.zlo + z as i32,
        ]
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
            match (row.runs != 0, row.span != NO_SPAN) {
                (false, _) => plain += 1,
                (true, false) => two_runs += 1,
                (true, true) => spans += 1,
            }
            let (y, z) = (
                m.ylo + (r % m.ny as usize) as i32,
                m.zlo + (r / m.ny as usize) as i32,
            );
            for x in row.x0 - 3..=row.x1 + 3 {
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
