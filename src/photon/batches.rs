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

use super::map::{Batch, CellMap, Landings};
use super::march::Limits;
use super::models::chains::{self, Chains, CHAINS, CHAIN_T_STEP};
use super::scene::{Scene, Vec3};
use super::visible::SlotSink;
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
    (scene, limits, t, scalar): (&Scene, Limits, f64, bool),
    first: u64,
    n: u64,
) -> (u64, u64) {
    debug_assert_eq!(state.carry.len(), CHAINS);
    let jobs = (scene, limits, t, first, n, scalar);
    pool.install(|| {
        let grid: &dyn CellMap = map;
        let results = match grid.as_visible() {
            // Into the slots as the photons land (no list of cells, no second pass).
            Some(v) => group_chains(
                &mut state.carry,
                jobs,
                |c| SlotSink::new(v, c),
                SlotSink::finish,
            ),
            None => group_chains(&mut state.carry, jobs, Vec::with_capacity, |h| {
                grid.prepare(h)
            }),
        };
        add_all(map, results)
    })
}

/// The chains of `carries` in groups of [`chains::INTERLEAVE`], each group traced side by
/// side in one task (in AVX2 lanes, [`super::models::chains_x4`], unless the CPU lacks them or
/// `scalar` is asked for; else [`chains::trace_interleaved`]: the same landings either way),
/// landings into `sink(capacity)` and batched by `batch`: one batch per chain, in chain order.
fn group_chains<L: Landings + Send>(
    carries: &mut [Vec3],
    (scene, limits, t, first, n, scalar): (&Scene, Limits, f64, u64, u64, bool),
    sink: impl Fn(usize) -> L + Sync,
    batch: impl Fn(L) -> Batch + Sync,
) -> Vec<(Batch, u64, u64)> {
    carries
        .par_chunks_mut(chains::INTERLEAVE)
        .enumerate()
        .flat_map_iter(|(g, carries)| {
            let mut jobs: Vec<chains::Job<L>> = carries
                .iter()
                .enumerate()
                .map(|(i, &carry)| {
                    let c = g * chains::INTERLEAVE + i;
                    let photons = chains::photons_of(c, first, first + n);
                    let hits = sink(3 * photons as usize);
                    chains::Job::new(carry, t + c as f64 * CHAIN_T_STEP, photons, hits)
                })
                .collect();
            #[cfg(target_arch = "x86_64")]
            let lanes = !scalar && super::models::chains_x4::trace(scene, &mut jobs, limits);
            #[cfg(not(target_arch = "x86_64"))]
            let lanes = false;
            if !lanes {
                let _ = scalar;
                chains::trace_interleaved(scene, &mut jobs, limits);
            }
            for (carry, j) in carries.iter_mut().zip(&jobs) {
                *carry = j.carry;
            }
            jobs.into_iter()
                .map(|j| (batch(j.hits), j.tally.steps, j.tally.capped))
                .collect::<Vec<_>>()
        })
        .collect()
}

fn add_all(map: &mut dyn CellMap, results: Vec<(Batch, u64, u64)>) -> (u64, u64) {
    let (hits, tallies): (Vec<_>, Vec<_>) =
        results.into_iter().map(|(h, s, c)| (h, (s, c))).unzip();
    map.add_batches(&hits);
    tallies
        .into_iter()
        .fold((0, 0), |(s, c), (ds, dc)| (s + ds, c + dc))
}
