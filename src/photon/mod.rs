//! The photon-mapping dweet, ported: photons forward-traced from a light by random marching,
//! counted into a map of unit cells, and read back through a camera.
//!
//! The parts, top-down:
//! - [`scene`]: the room, block, light and camera, and the dweet's bitwise solid test;
//! - [`march`]: the kernel, one photon's flight with rattles and absorption;
//! - [`models`]: how a step is chosen (`dweet`, `cube`, `ideal`, `fast`);
//! - [`crate::jsmath`]: V8's `Math.sin`, bit for bit, for the `dweet` model's PRNG;
//! - [`map`]: the counts, in a dense grid or a hash map;
//! - [`camera`]: the pixel → cell table, marched once;
//! - [`tone`]: count → grey → ink;
//! - [`brdf`]: the instrument that measures what a flat surface does with photons;
//! - [`error`], [`reference`], [`converge`]: how good an image is against a cached reference
//!   after a given run time, and the cheap estimate the window title shows.
//! - [`bench`]: the speed measurements of `dweet bench photon`.
//!
//! [`PhotonDweet`] is the [`Dweet`]: each `u(t)` call traces a fixed number of photons
//! (default [`DEFAULT_PHOTONS`], one per pixel as in the dweet) and redraws every pixel. With
//! the `dweet` model at scale 1, the default photon count and the default tone, a frame is the
//! JavaScript's, operation by operation: photon `i` is traced just before pixel `i` is read, and
//! the pixel is inked with the JavaScript's own height. Otherwise all photons are traced first
//! and the pixels are written straight into the pixmap with [`tone::Tone`].
//!
//! In a live window ([`Dweet::set_live_budget`]) a frame instead spends the time it is given on
//! photons, in batches, so it converges as fast as the machine allows; headless frames never
//! do, so they depend only on the frame number and the settings. The `cube`, `ideal` and `fast` models
//! seed each photon from its index and trace batches on a thread pool; counts are integers added
//! in any order, so the pixels are the same for any thread count.

pub mod bench;
pub mod brdf;
pub mod camera;
pub mod converge;
pub mod error;
pub mod feedback;
pub mod map;
pub mod march;
pub mod models;
pub mod reference;
pub mod scene;
pub mod tone;

use crate::canvas::Context;
use crate::program::Dweet;
use crate::settings::Settings;
use anyhow::{bail, Context as _, Result};
use camera::CameraTable;
use map::CellMap;
use march::{cell_of, fly, Event, Limits};
use models::{cube::CubeModel, dweet::DweetModel, ideal::IdealModel, Model, ModelKind};
use rayon::prelude::*;
use scene::{solid_js, solid_js_fast, Scene, Vec3};
use std::time::{Duration, Instant};
use tone::Tone;

/// Photons per `u(t)` call in headless runs: 8320, one per pixel, as the dweet traces them.
pub const DEFAULT_PHOTONS: u64 = 8320;
/// The largest `--photons`.
pub const MAX_PHOTONS: u64 = 100_000_000;
/// Photons per batch for the thread pool, and per budget check in live mode.
pub const BATCH: u64 = 2048;

/// The photon dweet's settings, read once from [`Settings`].
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// `--model`. Default: dweet.
    pub model: ModelKind,
    /// `--photons`, per `u(t)` call. Default: [`DEFAULT_PHOTONS`].
    pub photons: u64,
    /// `--scale`, cells per unit. Default: 1.
    pub scale: u32,
    /// `--exposure` and `--gamma`. Default: 1 and 2.
    pub tone: Tone,
    /// `--threads` for the cube, ideal and fast models; 0 = all cores. Default: 0.
    pub threads: usize,
    /// `rattles` (setting only): consecutive landings before absorption. Default: 1.
    pub rattles: u32,
    /// `seed` (setting only) of the cube and ideal models' per-photon PRNG. Default: 0.
    pub seed: u64,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            model: ModelKind::Dweet,
            photons: DEFAULT_PHOTONS,
            scale: 1,
            tone: Tone::default(),
            threads: 0,
            rattles: 1,
            seed: 0,
        }
    }
}

impl Config {
    /// Reads and checks the settings; every error names its flag.
    pub fn from_settings(s: &Settings) -> Result<Config> {
        let d = Config::default();
        let model = match s.get_str("model") {
            Some(m) => ModelKind::parse(m)?,
            None => d.model,
        };
        let photons = s.get::<u64>("photons")?.unwrap_or(d.photons);
        if photons > MAX_PHOTONS {
            bail!("--photons {photons} is over the limit of {MAX_PHOTONS} per frame");
        }
        let scale = s.get::<u32>("scale")?.unwrap_or(d.scale);
        if !(1..=scene::MAX_SCALE).contains(&scale) {
            bail!(
                "--scale must be 1 to {} (cells per unit; 15 gives a 1920-pixel-wide image), not {scale}",
                scene::MAX_SCALE
            );
        }
        let tone = Tone::new(
            s.get("exposure")?.unwrap_or(d.tone.exposure),
            s.get("gamma")?.unwrap_or(d.tone.gamma),
        )?;
        let rattles = s.get::<u32>("rattles")?.unwrap_or(d.rattles);
        if rattles > 1000 {
            bail!("--rattles must be at most 1000, not {rattles}");
        }
        Ok(Config {
            model,
            photons,
            scale,
            tone,
            threads: s.get("threads")?.unwrap_or(d.threads),
            rattles,
            seed: s.get("seed")?.unwrap_or(d.seed),
        })
    }

    /// True when a headless frame is the JavaScript's, operation by operation.
    pub fn is_js_exact(&self) -> bool {
        self.model == ModelKind::Dweet
            && self.scale == 1
            && self.photons == DEFAULT_PHOTONS
            && self.tone == Tone::default()
            && self.rattles == 1
    }
}

/// The photon dweet: its scene, camera table, map and photon state.
#[derive(Debug)]
pub struct PhotonDweet {
    cfg: Config,
    scene: Scene,
    table: CameraTable,
    map: Box<dyn CellMap>,
    /// Why the map is not a dense grid, if it is not.
    pub map_note: Option<String>,
    dweet: DweetModel,
    emitted: u64,
    steps: u64,
    capped: u64,
    budget: Option<Duration>,
    rate: f64,
    pool: rayon::ThreadPool,
    heights: Vec<f64>,
    half: error::HalfSplit,
}

impl PhotonDweet {
    /// A fresh dweet with these settings.
    pub fn new(cfg: Config) -> Result<PhotonDweet> {
        let scene = Scene::scaled(cfg.scale).context("--scale")?;
        Self::with_scene(cfg, scene)
    }

    /// A fresh dweet in another scene (e.g. [`Scene::boxed`]); `cfg.scale` is not used. Only
    /// the dweet's own scene ([`Scene::is_dweet`]) uses the bitwise solid test and can be
    /// JavaScript-exact.
    pub fn with_scene(cfg: Config, scene: Scene) -> Result<PhotonDweet> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(cfg.threads)
            .build()
            .context("building the thread pool")?;
        let table = pool.install(|| {
            if scene.is_dweet() {
                camera::build(&scene, solid_js)
            } else {
                camera::build(&scene, |p| scene.solid(p))
            }
        });
        let (lo, hi) = scene.key_bounds(cfg.rattles as f64 + 2.0);
        let (map, map_note) = map::for_bounds(lo, hi);
        let half = error::HalfSplit::new(&table);
        Ok(PhotonDweet {
            cfg,
            scene,
            table,
            map,
            map_note,
            dweet: DweetModel::new(),
            emitted: 0,
            steps: 0,
            capped: 0,
            budget: None,
            rate: 0.0,
            pool,
            heights: Vec::new(),
            half,
        })
    }

    /// The settings.
    pub fn config(&self) -> &Config {
        &self.cfg
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The map so far.
    pub fn map(&self) -> &dyn CellMap {
        self.map.as_ref()
    }

    /// The pixel → cell table.
    pub fn table(&self) -> &CameraTable {
        &self.table
    }

    /// Photons emitted so far.
    pub fn emitted(&self) -> u64 {
        self.emitted
    }

    /// March steps taken so far by photons.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Photons stopped by the step cap so far.
    pub fn capped(&self) -> u64 {
        self.capped
    }

    /// The `v` of every pixel in the last JavaScript-exact frame (NaN where `fillRect` drew
    /// nothing); empty if there was none.
    pub fn js_heights(&self) -> &[f64] {
        &self.heights
    }

    /// The step the next photon of the `dweet` model starts with (`a`, `b`, `z`).
    pub fn dweet_step(&self) -> Vec3 {
        self.dweet.carry
    }

    /// Sets the step the next photon of the `dweet` model starts with (to test stiff steps).
    pub fn set_dweet_step(&mut self, step: Vec3) {
        self.dweet.carry = step;
    }

    /// The window title's error estimate, computed now: the relative RMSE of the image as
    /// measured by [`error::HalfSplit`] from the run itself (`None` before it has a snapshot).
    pub fn error_estimate(&self) -> Option<f64> {
        self.half.estimate(self.map.as_ref(), self.emitted)
    }

    /// Traces `n` more photons with the configured model.
    pub fn trace(&mut self, n: u64) {
        match self.cfg.model {
            ModelKind::Dweet => self.trace_dweet(n),
            ModelKind::Cube => self.trace_scalar(n, CubeModel::new),
            ModelKind::Ideal => self.trace_scalar(n, IdealModel::new),
            ModelKind::Fast => {
                let (limits, seed, scene) = (self.limits(), self.cfg.seed, self.scene);
                #[cfg(target_arch = "x86_64")]
                if let Some(g) = self.map.grid_index() {
                    use models::fast_x4;
                    if fast_x4::available() && !models::fast::scalar_forced() {
                        // The lanes write the grid's indices themselves (no prepare pass).
                        return self.trace_batches_with(n, |from, to, _| {
                            let mut b = map::Batch {
                                indices: Vec::with_capacity(3 * (to - from) as usize),
                                cells: Vec::new(),
                            };
                            let t = fast_x4::trace_range_indexed(
                                &scene, seed, from, to, limits, g, &mut b,
                            )
                            .expect("AVX2 was checked");
                            (b, t.steps, t.capped)
                        });
                    }
                }
                self.trace_batches(n, |from, to, hits| {
                    let t = models::fast::trace(&scene, seed, from, to, limits, hits);
                    (t.steps, t.capped)
                })
            }
            ModelKind::Lanes => {
                let (limits, seed, scene) = (self.limits(), self.cfg.seed, self.scene);
                self.trace_batches(n, |from, to, hits| {
                    let t = models::lanes::trace_range(&scene, seed, from, to, limits, hits);
                    (t.steps, t.capped)
                })
            }
        }
    }

    fn limits(&self) -> Limits {
        Limits {
            rattles: self.cfg.rattles,
            ..Limits::default()
        }
    }

    /// The dweet model: in order, each photon starting with the step the last one ended with.
    fn trace_dweet(&mut self, n: u64) {
        if self.scene.is_dweet() {
            self.trace_dweet_with(n, solid_js_fast)
        } else {
            let s = self.scene;
            self.trace_dweet_with(n, move |p| s.solid(p))
        }
    }

    fn trace_dweet_with(&mut self, n: u64, solid: impl Fn(Vec3) -> bool + Copy) {
        let limits = self.limits();
        let light = self.scene.light;
        for _ in 0..n {
            let (off, step) = self.dweet.emit();
            let start = [light[0] + off[0], light[1] + off[1], light[2] + off[2]];
            let map = &mut self.map;
            let f = fly(solid, &mut self.dweet, start, step, limits, |e| {
                if let Event::Hit(p) = e {
                    map.add(cell_of(p));
                }
                true
            });
            // A capped photon's step is near zero (or it is lost): carried on, it would cap
            // every photon after it, as the JavaScript hangs. The chain restarts from the
            // first step instead (a named departure; capped photons are counted).
            self.dweet.carry = if f.end == march::End::StepCap {
                models::dweet::FIRST_STEP
            } else {
                f.step
            };
            self.steps += f.steps;
            self.capped += (f.end == march::End::StepCap) as u64;
            self.emitted += 1;
        }
    }

    /// The cube and ideal models: the scalar f64 kernel over each batch.
    fn trace_scalar<M: Model>(&mut self, n: u64, make: impl Fn(u64, u64) -> M + Sync) {
        let (limits, seed, scene) = (self.limits(), self.cfg.seed, self.scene);
        self.trace_batches(n, |from, to, hits| {
            let (mut steps, mut capped) = (0, 0);
            for i in from..to {
                let mut m = make(seed, i);
                let (off, step) = m.emit();
                let l = scene.light;
                let start = [l[0] + off[0], l[1] + off[1], l[2] + off[2]];
                let f = fly(
                    |p| scene.solid(p),
                    &mut m,
                    start,
                    step,
                    limits,
                    |e| {
                        if let Event::Hit(p) = e {
                            hits.push(cell_of(p));
                        }
                        true
                    },
                );
                steps += f.steps;
                capped += (f.end == march::End::StepCap) as u64;
            }
            (steps, capped)
        });
    }

    /// Photons `emitted..emitted + n` in batches of [`BATCH`] on the thread pool: `run(from, to,
    /// hits)` traces one batch, pushes the cell of every landing and returns (steps, capped).
    /// Batches depend only on photon indices, and counts are integers added in any order, so
    /// the map is the same for any thread count.
    fn trace_batches(
        &mut self,
        n: u64,
        run: impl Fn(u64, u64, &mut Vec<march::Cell>) -> (u64, u64) + Sync,
    ) {
        self.trace_batches_with(n, |from, to, grid| {
            let mut hits = Vec::with_capacity(4 * (to - from) as usize);
            let (steps, capped) = run(from, to, &mut hits);
            (grid.prepare(hits), steps, capped)
        })
    }

    /// [`trace_batches`](Self::trace_batches) with `run` making each batch's
    /// [`map::Batch`] itself (from the map it is given), with (steps, capped).
    fn trace_batches_with(
        &mut self,
        n: u64,
        run: impl Fn(u64, u64, &dyn CellMap) -> (map::Batch, u64, u64) + Sync,
    ) {
        let first = self.emitted;
        let batches: Vec<(u64, u64)> = (0..n.div_ceil(BATCH))
            .map(|b| (first + b * BATCH, (first + n).min(first + (b + 1) * BATCH)))
            .collect();
        let map = &mut self.map;
        let (steps, capped) = self.pool.install(|| {
            let grid: &dyn CellMap = map.as_ref();
            let results: Vec<(map::Batch, u64, u64)> = batches
                .par_iter()
                .map(|&(from, to)| run(from, to, grid))
                .collect();
            let (hits, tallies): (Vec<_>, Vec<_>) =
                results.into_iter().map(|(h, s, c)| (h, (s, c))).unzip();
            map.add_batches(&hits);
            tallies
                .into_iter()
                .fold((0, 0), |(s, c), (ds, dc)| (s + ds, c + dc))
        });
        self.steps += steps;
        self.capped += capped;
        self.emitted += n;
    }

    /// One `u(t)` call the JavaScript's way: photon `i`, then pixel `i`, for i from 8319 down.
    fn frame_js(&mut self, t: f64, x: &mut Context) {
        let w = self.table.width;
        let px = x.pixels_mut();
        self.heights.resize(self.table.cells.len(), f64::NAN);
        for i in (0..self.table.cells.len() as u32).rev() {
            self.trace_dweet_with(1, solid_js_fast);
            let count = self.table.cells[i as usize].map_or(0, |c| self.map.get(c));
            let v = tone::js_height(count, t);
            self.heights[i as usize] = v;
            tone::ink_column(px, w, i % w, i / w, v);
        }
    }

    /// The dweet's own pixel pass without photons: sizes and styles the canvas as `u(t)` does,
    /// then writes every pixel from the map with the tone curve (what a frame draws after
    /// tracing, outside the JavaScript-exact path).
    pub fn draw_pixels(&self, x: &mut Context) {
        x.set_canvas_width(self.scene.width as f64);
        x.set_style("filter:invert(1");
        self.draw(x);
    }

    /// Threads in the pool.
    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Writes every pixel from the map with the tone curve.
    fn draw(&self, x: &mut Context) {
        let w = self.table.width as usize;
        let px = x.pixels_mut();
        let (tone, photons, k) = (self.cfg.tone, self.emitted, self.scene.scale);
        for (i, cell) in self.table.cells.iter().enumerate() {
            let Some(p) = px.get_mut(i) else { break };
            if i / w >= self.table.rows as usize {
                break;
            }
            let v = cell.map_or(0.0, |c| tone.value(self.map.get(c), photons, k));
            tone::ink(p, v);
        }
    }
}

impl Dweet for PhotonDweet {
    fn frame(&mut self, t: f64, x: &mut Context) {
        // c.width&=i=8320 (1920 & 8320 = 128), or the scaled width; either clears the canvas.
        if self.scene.scale == 1 {
            let w = march::to_int32(x.canvas_width() as f64) & 8320;
            x.set_canvas_width(w as f64);
        } else {
            x.set_canvas_width(self.scene.width as f64);
        }
        x.set_style("filter:invert(1"); // c.style='filter:invert(1'
        if t == 0.0 {
            self.dweet.carry = models::dweet::FIRST_STEP; // t||(a=b=z=.5)
        }
        self.dweet.t = t;
        if x.canvas_width() != self.table.width {
            return; // someone else resized the canvas: nothing to draw into
        }
        let start = Instant::now();
        let before = self.emitted;
        match self.budget {
            None if self.cfg.is_js_exact() && self.scene.is_dweet() => self.frame_js(t, x),
            None => {
                self.trace(self.cfg.photons);
                self.draw(x);
            }
            Some(budget) => {
                loop {
                    self.trace(BATCH);
                    if start.elapsed() >= budget {
                        break;
                    }
                }
                self.draw(x);
            }
        }
        self.half.observe(self.map.as_ref(), self.emitted);
        let secs = start.elapsed().as_secs_f64();
        if secs > 0.0 {
            let now = (self.emitted - before) as f64 / secs;
            self.rate = if self.rate == 0.0 {
                now
            } else {
                0.8 * self.rate + 0.2 * now
            };
        }
    }

    fn status(&self) -> Option<String> {
        let err = match self.half.cached() {
            Some(e) => format!(", err~{:.1}%", 100.0 * e),
            None => String::new(),
        };
        let capped = match self.capped {
            0 => String::new(),
            n => format!(", {n} capped"),
        };
        let map = match self.map_note {
            Some(_) => format!(", {}", self.map.kind()),
            None => String::new(),
        };
        Some(format!(
            "{} photons, {}/s, model {}{err}{capped}{map}",
            si(self.emitted as f64),
            si(self.rate),
            self.cfg.model
        ))
    }

    fn set_live_budget(&mut self, budget: Option<Duration>) {
        self.budget = budget;
    }
}

/// A number with an SI suffix: 1234567 → "1.23M".
pub fn si(v: f64) -> String {
    let (d, s) = if v >= 1e9 {
        (1e9, "G")
    } else if v >= 1e6 {
        (1e6, "M")
    } else if v >= 1e3 {
        (1e3, "k")
    } else {
        return format!("{v:.0}");
    };
    format!("{:.2}{s}", v / d)
}

/// Builds the dweet for the registry.
pub fn build(settings: &Settings) -> Result<Box<dyn Dweet>> {
    let d = PhotonDweet::new(Config::from_settings(settings)?)?;
    if let Some(note) = &d.map_note {
        eprintln!("photon: {note}");
    }
    Ok(Box::new(d))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_are_checked() {
        let c = Config::from_settings(&Settings::new()).unwrap();
        assert!(c.is_js_exact());
        let s = Settings::new()
            .with("model", "cube")
            .with("photons", 5)
            .with("scale", 2);
        let c = Config::from_settings(&s).unwrap();
        assert_eq!((c.model, c.photons, c.scale), (ModelKind::Cube, 5, 2));
        for (k, v, needle) in [
            ("model", "nope", "models are"),
            ("scale", "0", "--scale"),
            ("scale", "16", "--scale"),
            ("exposure", "-1", "--exposure"),
            ("gamma", "0", "--gamma"),
            ("photons", "x", "--photons"),
            ("photons", "1000000000", "--photons"),
        ] {
            let e = Config::from_settings(&Settings::new().with(k, v)).unwrap_err();
            assert!(e.to_string().contains(needle), "{k}={v}: {e}");
        }
    }

    #[test]
    fn si_suffixes() {
        assert_eq!(si(999.0), "999");
        assert_eq!(si(1234567.0), "1.23M");
        assert_eq!(si(2.5e9), "2.50G");
    }
}
