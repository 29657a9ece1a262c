//! Batch scheduling: how photons are cut into tasks for the thread pool, and how their
//! landings reach the map, so that the counts depend on the photons only, never on the
//! thread count or the order tasks finish in.
//!
//! - Models seeded per photon (`cube`, `ideal`, `fast`, `lanes`): photons `first..first + n`
//!   in batches of [`BATCH`] by index ([`trace_batches`]).
//! - The `chains` model: one task per chain, each tracing its own photons in order
//!   ([`trace_chains`]).
//!
//! Each task hands its landings to the map's [`CellMap::prepare`] on its own thread; the map
//! adds all of them at once ([`CellMap::add_batches`]). Counts are integers added in any order.

use super::map::{Batch, CellMap};
use super::march::{Cell, Limits};
use super::models::chains::{self, Chains, CHAINS, CHAIN_T_STEP};
use super::scene::Scene;
use rayon::prelude::*;

/// Photons per batch for the thread pool.
pub const BATCH: u64 = 2048;

/// Photons `first..first + n` in batches of [`BATCH`] on `pool`: `run(from, to, map)` traces
/// one batch and returns its [`Batch`] (made with the map's `prepare`), its steps and its
/// capped photons. Returns the steps and capped photons of all.
pub fn trace_batches(
    pool: &rayon::ThreadPool,
    map: &mut dyn CellMap,
    first: u64,
    n: u64,
    run: impl Fn(u64, u64, &dyn CellMap) -> (Batch, u64, u64) + Sync,
) -> (u64, u64) {
    let batches: Vec<(u64, u64)> = (0..n.div_ceil(BATCH))
        .map(|b| (first + b * BATCH, (first + n).min(first + (b + 1) * BATCH)))
        .collect();
    pool.install(|| {
        let grid: &dyn CellMap = map;
        let results: Vec<(Batch, u64, u64)> = batches
            .par_iter()
            .map(|&(from, to)| run(from, to, grid))
            .collect();
        add_all(map, results)
    })
}

/// Photons `first..first + n` of the `chains` model on `pool`: chain `c` traces its photons
/// (those with index `i % CHAINS == c`) in order, from its carried step, at the clock
/// `t + c·CHAIN_T_STEP`. Returns the steps and capped photons of all.
pub fn trace_chains(
    pool: &rayon::ThreadPool,
    map: &mut dyn CellMap,
    state: &mut Chains,
    (scene, limits, t): (&Scene, Limits, f64),
    first: u64,
    n: u64,
) -> (u64, u64) {
    debug_assert_eq!(state.carry.len(), CHAINS);
    pool.install(|| {
        let grid: &dyn CellMap = map;
        let results: Vec<(Batch, u64, u64)> = state
            .carry
            .par_iter_mut()
            .enumerate()
            .map(|(c, carry)| {
                let photons = chains::photons_of(c, first, first + n);
                let mut hits: Vec<Cell> = Vec::with_capacity(3 * photons as usize);
                let ct = t + c as f64 * CHAIN_T_STEP;
                let tally = chains::trace_chain(scene, carry, ct, photons, limits, &mut hits);
                (grid.prepare(hits), tally.steps, tally.capped)
            })
            .collect();
        add_all(map, results)
    })
}

fn add_all(map: &mut dyn CellMap, results: Vec<(Batch, u64, u64)>) -> (u64, u64) {
    let (hits, tallies): (Vec<_>, Vec<_>) =
        results.into_iter().map(|(h, s, c)| (h, (s, c))).unzip();
    map.add_batches(&hits);
    tallies
        .into_iter()
        .fold((0, 0), |(s, c), (ds, dc)| (s + ds, c + dc))
}
