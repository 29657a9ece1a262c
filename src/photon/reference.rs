//! The reference image a converge run is judged against, cached on disk.
//!
//! A reference is the same model and scene, driven the same way (`u(t)` calls of the same
//! photons per call), run with many more photons from independent randomness. It is kept as
//! two **halves** of equal photons, each with its own randomness, so that its own noise can be
//! measured ([`Reference::noise`], from [`error::split_estimate`]) and printed beside the
//! errors it judges.
//!
//! Independent randomness means, per model:
//! - `cube`, `ideal` (and any model seeded per photon): the halves use the seeds
//!   [`HALF_SEEDS`], where a run uses its configured seed (default 0). The PRNG is seeded by
//!   photon index and seed, so the streams share nothing.
//! - `dweet`: it has no seed. Its randomness is `S(X*1e3+t)*1e4%1`, a function of the landing
//!   position and the call's `t`. The halves run with `t` offset by [`HALF_T0`] (10⁶ and 2·10⁶
//!   seconds, past any run): the first photon flies as a run's would, but its first landing's
//!   new step already differs, and the feedback carries the difference into every photon
//!   after. Whether that makes the halves behave as independent samples is measured, not
//!   assumed: their difference is the noise a `1/√photons` model predicts, or it is not.
//!
//! Both halves are traced at the same time on two threads (the `dweet` model is sequential),
//! with a progress bar. The file is keyed by everything that decides its counts: format
//! version, model, scale, photons per call, photons, and the halves' seeds; it holds a JSON
//! header and the halves' per-pixel counts, and is written to a temporary file and renamed,
//! so a reader never sees half a file. A file whose header does not match is rebuilt.
//!
//! Where: a directory the host chooses ([`load_or_build`] takes it). The `dweet` binary uses
//! `$DWEET_CACHE_DIR` if set, else `$XDG_CACHE_HOME/dweet`, else `~/.cache/dweet`, else
//! `target/dweet-cache`.

use super::error;
use super::models::ModelKind;
use super::{Config, PhotonDweet};
use crate::canvas::Context;
use crate::program::Dweet;
use anyhow::{bail, Context as _, Result};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// The file format's version: part of the key, so a change rebuilds every reference. Also bumped
/// when a model's counts change (2: the `fast` model solves its flights in f64; 3: the
/// faithful model is named `replay`, and `chains` and the visible-cell map arrive).
pub const FORMAT_VERSION: u32 = 3;
/// The seeds of the two halves (runs use seed 0 unless told otherwise).
pub const HALF_SEEDS: [u64; 2] = [0x5EED_0001, 0x5EED_0002];
/// The `t` offsets, in seconds, of the two halves (for models whose randomness depends on `t`).
pub const HALF_T0: [f64; 2] = [1.0e6, 2.0e6];
/// The largest reference, in photons.
pub const MAX_REF_PHOTONS: u64 = 1 << 36;

/// What a reference is: everything that decides its counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RefKey {
    /// The model.
    pub model: ModelKind,
    /// The scene's scale (cells per unit).
    pub scale: u32,
    /// Photons per `u(t)` call.
    pub per_call: u64,
    /// Photons in all (both halves), rounded up to whole calls per half.
    pub photons: u64,
}

impl RefKey {
    /// A key, with `photons` rounded up to two halves of whole calls.
    pub fn new(model: ModelKind, scale: u32, per_call: u64, photons: u64) -> Result<RefKey> {
        if per_call == 0 {
            bail!("photons per call must be at least 1");
        }
        if photons > MAX_REF_PHOTONS {
            bail!("--ref-photons must be at most {MAX_REF_PHOTONS}, not {photons}");
        }
        let calls = photons.div_ceil(2 * per_call).max(1);
        Ok(RefKey {
            model,
            scale,
            per_call,
            photons: 2 * calls * per_call,
        })
    }

    /// `u(t)` calls per half.
    pub fn calls_per_half(&self) -> u64 {
        self.photons / 2 / self.per_call
    }

    /// The cache file's name.
    pub fn file_name(&self) -> String {
        format!(
            "photon-ref-v{FORMAT_VERSION}-{}-scale{}-call{}-n{}-seeds{:x}.{:x}.bin",
            self.model, self.scale, self.per_call, self.photons, HALF_SEEDS[0], HALF_SEEDS[1]
        )
    }

    fn header(&self, pixels: usize) -> serde_json::Value {
        serde_json::json!({
            "format": FORMAT_VERSION,
            "model": self.model.name(),
            "scale": self.scale,
            "per_call": self.per_call,
            "photons": self.photons,
            "seeds": HALF_SEEDS,
            "t0": HALF_T0,
            "pixels": pixels,
        })
    }
}

/// A built or loaded reference.
#[derive(Debug, Clone)]
pub struct Reference {
    /// What it is.
    pub key: RefKey,
    /// Per-pixel counts (pixels that see a surface) of each half.
    pub halves: [Vec<u32>; 2],
    /// Where it is cached, if it is.
    pub path: Option<PathBuf>,
    /// True when it was read from the cache rather than built.
    pub loaded: bool,
}

impl Reference {
    /// Photons of each half.
    pub fn half_photons(&self) -> u64 {
        self.key.photons / 2
    }

    /// Photons in all.
    pub fn photons(&self) -> u64 {
        self.key.photons
    }

    /// The summed per-pixel counts.
    pub fn counts(&self) -> Vec<u32> {
        let [a, b] = &self.halves;
        a.iter().zip(b).map(|(x, y)| x.saturating_add(*y)).collect()
    }

    /// The reference's own relative RMSE, measured from the difference of its halves.
    pub fn noise(&self) -> f64 {
        error::split_estimate(
            &self.halves[0],
            self.half_photons(),
            &self.counts(),
            self.photons(),
        )
        .unwrap_or(f64::NAN)
    }

    /// The relative RMSE of one half against the other, judged as a run would be: twice
    /// [`noise`](Self::noise) (each half has twice the variance of the whole, and the
    /// difference adds both).
    pub fn halves_rel_rmse(&self) -> f64 {
        let p = self.half_photons();
        error::rel_rmse(&self.halves[0], p, &self.halves[1], p)
    }
}

/// The config a half is traced with.
pub fn half_config(key: &RefKey, half: usize, threads: usize) -> Config {
    Config {
        model: key.model,
        photons: key.per_call,
        scale: key.scale,
        threads,
        seed: HALF_SEEDS[half],
        ..Config::default()
    }
}

/// Traces one half, counting finished calls in `done`.
fn trace_half(key: &RefKey, half: usize, threads: usize, done: &AtomicU64) -> Result<Vec<u32>> {
    let mut d = PhotonDweet::new(half_config(key, half, threads))?;
    let mut x = Context::new();
    for n in 0..key.calls_per_half() {
        x.set_frame(n + 1);
        d.frame(HALF_T0[half] + crate::clock::t_of(n), &mut x);
        done.fetch_add(1, Ordering::Relaxed);
    }
    let cells = error::surface_cells(d.table());
    Ok(error::counts(&cells, d.map()))
}

/// Builds a reference (both halves at once), calling `progress(done, total)` in calls now
/// and then from the calling thread.
pub fn build(key: RefKey, threads: usize, mut progress: impl FnMut(u64, u64)) -> Result<Reference> {
    let done = AtomicU64::new(0);
    let total = 2 * key.calls_per_half();
    let per_half = if threads == 0 { 0 } else { threads.div_ceil(2) };
    let (a, b) = std::thread::scope(|s| {
        let ha = s.spawn(|| trace_half(&key, 0, per_half, &done));
        let hb = s.spawn(|| trace_half(&key, 1, per_half, &done));
        while !(ha.is_finished() && hb.is_finished()) {
            progress(done.load(Ordering::Relaxed), total);
            std::thread::sleep(Duration::from_millis(100));
        }
        progress(total, total);
        let join = |h: std::thread::ScopedJoinHandle<'_, Result<Vec<u32>>>| {
            h.join()
                .map_err(|_| anyhow::anyhow!("a reference half panicked"))?
        };
        (join(ha), join(hb))
    });
    let halves = [a?, b?];
    if halves[0] == halves[1] {
        bail!(
            "the reference's two halves are identical: model {} ignores its seed and t",
            key.model
        );
    }
    Ok(Reference {
        key,
        halves,
        path: None,
        loaded: false,
    })
}

/// Writes `r` into `dir` atomically; returns the file's path.
pub fn save(r: &Reference, dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let path = dir.join(r.key.file_name());
    let header = serde_json::to_vec(&r.key.header(r.halves[0].len()))?;
    let mut bytes = Vec::with_capacity(12 + header.len() + 8 * r.halves[0].len());
    bytes.extend_from_slice(b"DWEETREF");
    bytes.extend_from_slice(&(header.len() as u32).to_le_bytes());
    bytes.extend_from_slice(&header);
    for h in &r.halves {
        for c in h {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    static WRITES: AtomicU64 = AtomicU64::new(0);
    let n = WRITES.fetch_add(1, Ordering::Relaxed);
    let tmp = path.with_extension(format!("partial.{}.{n}", std::process::id()));
    let w = std::fs::write(&tmp, &bytes).and_then(|_| std::fs::rename(&tmp, &path));
    if w.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    w.with_context(|| format!("writing {}", path.display()))?;
    Ok(path)
}

/// Reads the reference for `key` from `dir`, if a valid file is there.
pub fn load(key: RefKey, dir: &Path) -> Result<Option<Reference>> {
    let path = dir.join(key.file_name());
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).with_context(|| format!("reading {}", path.display())),
    };
    let parse = || -> Option<[Vec<u32>; 2]> {
        let rest = bytes.strip_prefix(b"DWEETREF")?;
        let len = u32::from_le_bytes(rest.get(..4)?.try_into().ok()?) as usize;
        let header: serde_json::Value = serde_json::from_slice(rest.get(4..4 + len)?).ok()?;
        let pixels = header.get("pixels")?.as_u64()? as usize;
        if header != key.header(pixels) {
            return None;
        }
        let body = rest.get(4 + len..)?;
        if body.len() != 8 * pixels {
            return None;
        }
        let mut words = body
            .chunks_exact(4)
            .map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]]));
        let a: Vec<u32> = words.by_ref().take(pixels).collect();
        let b: Vec<u32> = words.collect();
        Some([a, b])
    };
    Ok(parse().map(|halves| Reference {
        key,
        halves,
        path: Some(path),
        loaded: true,
    }))
}

/// The cached reference for `key`, built and saved if the cache has none or a stale one.
///
/// While it builds, `on_progress(done, total)` is told how many of the reference's calls are
/// done (the binary shows it as a progress bar); a cached reference calls it never.
pub fn load_or_build(
    key: RefKey,
    dir: &Path,
    threads: usize,
    mut on_progress: impl FnMut(u64, u64),
) -> Result<Reference> {
    if let Some(r) = load(key, dir)? {
        return Ok(r);
    }
    let total = 2 * key.calls_per_half();
    let mut r = build(key, threads, |done, _| on_progress(done, total))?;
    r.path = Some(save(&r, dir)?);
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_round_up_and_name_everything() {
        let k = RefKey::new(ModelKind::Ideal, 1, 1000, 2500).unwrap();
        assert_eq!((k.photons, k.calls_per_half()), (4000, 2));
        let name = k.file_name();
        for part in [
            &*format!("v{FORMAT_VERSION}"),
            "ideal",
            "scale1",
            "call1000",
            "n4000",
        ] {
            assert!(name.contains(part), "{name}");
        }
        assert!(RefKey::new(ModelKind::Ideal, 1, 0, 10).is_err());
        assert!(RefKey::new(ModelKind::Ideal, 1, 1, u64::MAX).is_err());
    }

    #[test]
    fn saves_loads_and_rejects_stale_files() {
        let dir = std::env::temp_dir().join(format!("dweet-ref-unit-{}", std::process::id()));
        let key = RefKey::new(ModelKind::Cube, 1, 2000, 8000).unwrap();
        let r = build(key, 1, |_, _| {}).unwrap();
        assert_eq!(r.halves[0].len(), 128 * 65);
        assert_ne!(r.halves[0], r.halves[1]);
        let path = save(&r, &dir).unwrap();
        let back = load(key, &dir).unwrap().unwrap();
        assert_eq!(back.halves, r.halves);
        assert!(back.loaded);
        // A file whose header says something else is not used.
        let other = RefKey::new(ModelKind::Ideal, 1, 2000, 8000).unwrap();
        std::fs::copy(&path, dir.join(other.file_name())).unwrap();
        assert!(load(other, &dir).unwrap().is_none());
        // Nor a truncated one.
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..bytes.len() - 4]).unwrap();
        assert!(load(key, &dir).unwrap().is_none());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
