//! The map of what the image needs: counts for the cells some camera pixel reads, and nothing
//! else.
//!
//! The image reads one cell per pixel ([`CameraTable`]), so at scale 15 it needs at most
//! 1920 × 975 counts, where the room's volume has 573 million cells. [`VisibleMap`] keeps a
//! count for each distinct cell of the table, in a flat `Vec<u32>`; a landing anywhere else
//! counts in [`CellMap::total`] but is not stored. Counts of the cells it keeps are exactly
//! those of the full map for the same photons (tested in `tests/photon_visible.rs`).
//!
//! **Finding a cell's slot** without a hash map: the visible cells are sorted by (Z, Y, X)
//! key, and a table indexed by the (Y, Z) keys, over the box the visible cells span, gives
//! each row's run of X keys. A row whose X keys are consecutive (a wall, the floor, a face of
//! the block) finds the slot by subtraction; any other row (a few cells at an edge, or on
//! both side walls) by binary search in its few keys. A landing outside the box, or in a row
//! with no visible cell (every landing deeper than the first layer of a side wall), is
//! rejected after one or two loads. At scale 15 the structure takes about 20 MiB:
//! 4 bytes per (Y, Z) row, and 4 + 4 bytes per visible cell for its X key and its count, plus
//! 4 bytes per pixel for the pixel's slot ([`VisibleMap::pixel_slots`]), which the pixel pass
//! reads instead of looking anything up.

use super::camera::CameraTable;
use super::map::{add_indices, Batch, CellMap};
use super::march::Cell;

/// A pixel that shows no cell (its ray hit nothing).
pub const NO_SLOT: u32 = u32::MAX;

/// Counts for the cells a camera table reads.
#[derive(Debug, Clone)]
pub struct VisibleMap {
    /// The lowest Y and Z keys of the visible cells.
    ylo: i32,
    zlo: i32,
    /// Rows (Y keys) and layers (Z keys) of the (Y, Z) table.
    ny: u32,
    nz: u32,
    /// `row_start[r]..row_start[r + 1]`: the slots of row `r = (z - zlo) * ny + (y - ylo)`.
    row_start: Vec<u32>,
    /// The X key of every slot, increasing within a row.
    xs: Vec<i32>,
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
        cells.sort_unstable_by_key(|c| (c[2], c[1], c[0]));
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
        let mut m = VisibleMap {
            ylo,
            zlo,
            ny,
            nz,
            row_start,
            xs,
            counts: vec![0; cells.len()],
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
        let (a, b) = (self.row_start[r], self.row_start[r + 1]);
        if a == b {
            return None;
        }
        let row = &self.xs[a as usize..b as usize];
        let first = row[0];
        let d = c[0].wrapping_sub(first) as u32;
        if row[row.len() - 1].wrapping_sub(first) as u32 == row.len() as u32 - 1 {
            // Consecutive keys: the slot by subtraction.
            return if d < row.len() as u32 {
                Some(a + d)
            } else {
                None
            };
        }
        row.binary_search(&c[0]).ok().map(|i| a + i as u32)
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
        4 * (self.row_start.capacity()
            + self.xs.capacity()
            + self.counts.capacity()
            + self.pixel_slots.capacity())
    }

    /// The cell of `slot`.
    fn cell_of_slot(&self, slot: u32) -> Cell {
        // The row whose run holds the slot: the last row starting at or before it.
        let r = self.row_start.partition_point(|&s| s <= slot) - 1;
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
        let indices: Vec<u32> = hits.iter().filter_map(|&c| self.slot(c)).collect();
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
}
