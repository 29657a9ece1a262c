//! [`PhotonDweet`], the photon dweet as a [`Dweet`]: its scene, camera table, map and photon
//! state, what one `u(t)` call does headless and live, and the pixel pass.
//!
//! Each headless `u(t)` call traces a fixed number of photons ([`Config::photons`]) and
//! redraws every pixel. With the `replay` model at scale 1, the default photon count and the
//! default tone, a frame is the JavaScript's, operation by operation: photon `i` is traced just
//! before pixel `i` is read, and the pixel is inked with the JavaScript's own height. Otherwise
//! all photons are traced first and the pixels are written straight into the pixmap, through an
//! [`AlphaTable`] (the tone curve's alpha per count, exact, without a `powf` per pixel), rows
//! in parallel.
//!
//! In a live window ([`Dweet::set_live_budget`]) a frame spends the time it is given on
//! photons, less what the rest of its recent frames took (clearing, the pixel pass, the
//! error estimate), in chunks sized from the measured rate to
//! fill half the time left each, so it converges as fast as the machine allows and hands the
//! frame back on time; headless frames never do, so they depend only on the frame number and
//! the settings.

use super::batches::{self, BATCH};
use super::camera::{self, CameraTable};
use super::config::Config;
use super::map::{self, CellMap};
use super::march::{self, cell_of, fly, Event, Limits};
use super::models::{
    self, chains::Chains, cube::CubeModel, ideal::IdealModel, replay::ReplayModel, Model, ModelKind,
};
use super::scene::{solid_js, solid_js_fast, Scene, Vec3};
use super::tone::{self, AlphaTable};
use super::visible::VisibleMap;
use super::{error, si};
use crate::canvas::Context;
use crate::program::Dweet;
use anyhow::{Context as _, Result};
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// The camera table of `scene`: marched with the dweet's bitwise solid test in its own scene,
/// from the boxes' planes in a scaled one (the same cells, tested in `camera`).
fn build_table(scene: &Scene) -> CameraTable {
    if scene.is_dweet() {
        camera::build(scene, solid_js)
    } else {
        camera::build_from_boxes(scene)
    }
}

/// The photon dweet: its scene, camera table, map and photon state.
#[derive(Debug)]
pub struct PhotonDweet {
    cfg: Config,
    scene: Scene,
    /// The pixel → cell table, 16 bytes a pixel (30 MB at scale 15). Beside a full map the
    /// pixel pass reads the cells through it, so it is kept. Beside a visible map the pixels
    /// read the map's own slots, so the table is dropped once the map is built, and
    /// [`PhotonDweet::table`] builds it again (the same table: the scene never changes) only
    /// if someone asks for it.
    table: std::sync::OnceLock<CameraTable>,
    /// The table's size (the canvas the pixel pass writes): pixels per row, and rows.
    width: u32,
    rows: u32,
    map: Box<dyn CellMap>,
    /// Why the map is not a dense grid or a visible map, if it is not.
    pub map_note: Option<String>,
    notes: Vec<String>,
    replay: ReplayModel,
    chains: Chains,
    emitted: u64,
    steps: u64,
    capped: u64,
    budget: Option<Duration>,
    rate: f64,
    trace_rate: f64,
    /// The part of a live frame that is not tracing (clearing the canvas, the pixel pass,
    /// the error estimate's refresh), recently: the slowest, decaying.
    rest_time: Duration,
    /// Time spent tracing in the current live frame.
    traced: Duration,
    pool: rayon::ThreadPool,
    heights: Vec<f64>,
    half: error::HalfSplit,
    /// The pixel pass's alpha of every visible slot, kept from frame to frame.
    scratch: std::sync::Mutex<Vec<u8>>,
}

impl PhotonDweet {
    /// A fresh dweet with these settings.
    pub fn new(cfg: Config) -> Result<PhotonDweet> {
        let scene = Scene::scaled(cfg.scale).ok_or_else(|| {
            super::SettingError::new(
                "scale",
                format!(
                    "must be 1 to {} (cells per unit; 15 gives a 1920-pixel-wide image), not {}",
                    super::scene::MAX_SCALE,
                    cfg.scale
                ),
            )
        })?;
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
        let (width, rows) = (scene.width, scene.rows);
        let kept = std::sync::OnceLock::new();
        let (map, map_note, half): (Box<dyn CellMap>, _, _) = if cfg.full_map() {
            let table = pool.install(|| build_table(&scene));
            let (lo, hi) = scene.key_bounds(cfg.rattles as f64 + 2.0);
            let (map, note) = map::for_bounds(lo, hi);
            let half = error::HalfSplit::new(&table);
            let _ = kept.set(table);
            (map, note, half)
        } else {
            // The pixels read the visible map's slots, so the table is not kept (it is rebuilt
            // if asked for); a scaled scene's map is built without it.
            let vm = pool.install(|| {
                let direct = (!scene.is_dweet()).then(|| VisibleMap::from_boxes(&scene));
                direct
                    .flatten()
                    .unwrap_or_else(|| VisibleMap::from_table(build_table(&scene)))
            });
            let half = error::HalfSplit::for_visible(&vm);
            (Box::new(vm), None, half)
        };
        Ok(PhotonDweet {
            cfg,
            scene,
            table: kept,
            width,
            rows,
            map,
            notes: map_note.iter().cloned().collect(),
            map_note,
            replay: ReplayModel::new(),
            chains: Chains::new(),
            emitted: 0,
            steps: 0,
            capped: 0,
            budget: None,
            rate: 0.0,
            trace_rate: 0.0,
            rest_time: Duration::ZERO,
            traced: Duration::ZERO,
            pool,
            heights: Vec::new(),
            half,
            scratch: std::sync::Mutex::new(Vec::new()),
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

    /// The pixel → cell table. Beside a visible map it is not kept, and the first call builds
    /// it again (tens of milliseconds at scale 15).
    pub fn table(&self) -> &CameraTable {
        self.table
            .get_or_init(|| self.pool.install(|| build_table(&self.scene)))
    }

    /// True while the camera table is held in memory (always beside a full map; beside a
    /// visible map, only after [`PhotonDweet::table`] was asked for).
    pub fn holds_table(&self) -> bool {
        self.table.get().is_some()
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

    /// The step the next photon of the `replay` model starts with (`a`, `b`, `z`).
    pub fn dweet_step(&self) -> Vec3 {
        self.replay.carry
    }

    /// Sets the step the next photon of the `replay` model starts with (to test stiff steps).
    pub fn set_dweet_step(&mut self, step: Vec3) {
        self.replay.carry = step;
    }

    /// The window title's error estimate, computed now: the relative RMSE of the image as
    /// measured by [`error::HalfSplit`] from the run itself (`None` before it has a snapshot).
    pub fn error_estimate(&self) -> Option<f64> {
        self.half.estimate(self.map.as_ref(), self.emitted)
    }

    /// Traces `n` more photons with the configured model.
    pub fn trace(&mut self, n: u64) {
        let (limits, seed, scene) = (self.limits(), self.cfg.seed, self.scene);
        let first = self.emitted;
        let (steps, capped) = match self.cfg.model {
            ModelKind::Replay => return self.trace_replay(n),
            ModelKind::Chains => batches::trace_chains(
                &self.pool,
                self.map.as_mut(),
                &mut self.chains,
                (&scene, limits, self.replay.t, self.cfg.scalar),
                first,
                n,
            ),
            ModelKind::Cube => self.trace_scalar(n, CubeModel::new),
            ModelKind::Ideal => self.trace_scalar(n, IdealModel::new),
            ModelKind::Fast => {
                let scalar = self.cfg.scalar;
                #[cfg(target_arch = "x86_64")]
                if let Some(g) = self.map.grid_index() {
                    use models::fast_x4;
                    if fast_x4::available() && !scalar {
                        // The lanes write the grid's indices themselves (no prepare pass).
                        let r = batches::trace_batches(
                            &self.pool,
                            self.map.as_mut(),
                            first,
                            n,
                            |from, to, _| {
                                let mut b = map::Batch {
                                    indices: Vec::with_capacity(3 * (to - from) as usize),
                                    ..map::Batch::default()
                                };
                                let t = fast_x4::trace_range_indexed(
                                    &scene, seed, from, to, limits, g, &mut b,
                                )
                                .expect("AVX2 was checked");
                                (b, t.steps, t.capped)
                            },
                        );
                        self.tally(n, r);
                        return;
                    }
                }
                self.trace_hits(n, |from, to, hits| {
                    let t = models::fast::trace(&scene, seed, from, to, limits, scalar, hits);
                    (t.steps, t.capped)
                })
            }
            ModelKind::Lanes => self.trace_hits(n, |from, to, hits| {
                let t = models::lanes::trace_range(&scene, seed, from, to, limits, hits);
                (t.steps, t.capped)
            }),
        };
        self.tally(n, (steps, capped));
    }

    fn tally(&mut self, n: u64, (steps, capped): (u64, u64)) {
        self.steps += steps;
        self.capped += capped;
        self.emitted += n;
    }

    fn limits(&self) -> Limits {
        Limits {
            rattles: self.cfg.rattles,
            ..Limits::default()
        }
    }

    /// The replay model: in order, each photon starting with the step the last one ended with.
    fn trace_replay(&mut self, n: u64) {
        if self.scene.is_dweet() {
            self.trace_replay_with(n, solid_js_fast)
        } else {
            let s = self.scene;
            self.trace_replay_with(n, move |p| s.solid(p))
        }
    }

    fn trace_replay_with(&mut self, n: u64, solid: impl Fn(Vec3) -> bool + Copy) {
        let limits = self.limits();
        let light = self.scene.light;
        for _ in 0..n {
            let (off, step) = self.replay.emit();
            let start = [light[0] + off[0], light[1] + off[1], light[2] + off[2]];
            let map = &mut self.map;
            let f = fly(solid, &mut self.replay, start, step, limits, |e| {
                if let Event::Hit(p) = e {
                    map.add(cell_of(p));
                }
                true
            });
            // A capped photon's step is near zero (or it is lost): carried on, it would cap
            // every photon after it, as the JavaScript hangs. The chain restarts from the
            // first step instead (a named departure; capped photons are counted).
            self.replay.carry = if f.end == march::End::StepCap {
                models::replay::FIRST_STEP
            } else {
                f.step
            };
            self.steps += f.steps;
            self.capped += (f.end == march::End::StepCap) as u64;
            self.emitted += 1;
        }
    }

    /// The cube and ideal models: the scalar f64 kernel over each batch.
    fn trace_scalar<M: Model>(
        &mut self,
        n: u64,
        make: impl Fn(u64, u64) -> M + Sync,
    ) -> (u64, u64) {
        let (limits, seed, scene) = (self.limits(), self.cfg.seed, self.scene);
        self.trace_hits(n, |from, to, hits| {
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
        })
    }

    /// [`batches::trace_batches`] with `run(from, to, hits)` pushing the cell of every landing
    /// and returning (steps, capped); the map prepares each batch on its thread.
    fn trace_hits(
        &mut self,
        n: u64,
        run: impl Fn(u64, u64, &mut Vec<march::Cell>) -> (u64, u64) + Sync,
    ) -> (u64, u64) {
        batches::trace_batches(
            &self.pool,
            self.map.as_mut(),
            self.emitted,
            n,
            |from, to, grid| {
                let mut hits = Vec::with_capacity(4 * (to - from) as usize);
                let (steps, capped) = run(from, to, &mut hits);
                (grid.prepare(hits), steps, capped)
            },
        )
    }

    /// One `u(t)` call the JavaScript's way: photon `i`, then pixel `i`'s height, for i from
    /// 8319 down; then pixel `i`'s `x.fillRect(i&127, i>>7, 1, v)`, in the same order, through
    /// the canvas's own `fillRect` (the rects do not feed back into the photons, so drawing
    /// them after the loop gives the JavaScript's canvas).
    fn frame_js(&mut self, t: f64, x: &mut Context) {
        // Held aside while the photons are traced (they borrow the dweet mutably), then put back.
        self.table();
        let table = self.table.take().expect("the table was just made");
        let w = table.width;
        self.heights.resize(table.cells.len(), f64::NAN);
        for i in (0..table.cells.len() as u32).rev() {
            self.trace_replay_with(1, solid_js_fast);
            let count = table.cells[i as usize].map_or(0, |c| self.map.get(c));
            self.heights[i as usize] = tone::js_height(count, t);
        }
        let _ = self.table.set(table);
        for i in (0..self.heights.len() as u32).rev() {
            let v = self.heights[i as usize];
            x.fill_rect((i % w) as f64, (i / w) as f64, 1.0, v);
        }
    }

    /// The dweet's own pixel pass without photons: sizes and styles the canvas as `u(t)` does,
    /// then writes every pixel from the map with the tone curve (what a frame draws after
    /// tracing, outside the JavaScript-exact path).
    pub fn draw_pixels(&self, x: &mut Context) {
        x.set_canvas_width_to_overwrite(self.scene.width as f64);
        x.set_style("filter:invert(1");
        self.draw(x);
    }

    /// Threads in the pool.
    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Writes every pixel from the map with the tone curve, rows in parallel: the alpha of
    /// `tone.value(count)` through an [`AlphaTable`], black ink on the cleared canvas. With a
    /// visible map, each slot's alpha is worked out first, in slot order, into a byte a slot
    /// (`scratch`), so the pixels gather bytes, not counts: a quarter of the memory, which at
    /// scale 15 fits the core's cache where the counts do not.
    fn draw(&self, x: &mut Context) {
        let w = self.width as usize;
        let rows = self.rows as usize;
        let alpha = AlphaTable::new(&self.cfg.tone, self.emitted, self.scene.scale);
        let px = x.pixels_mut();
        let n = (w * rows).min(px.len()) / w.max(1) * w;
        // Below the table's rows (the dweet's 128x72 image on a taller canvas), transparent:
        // with the pixels written here, every pixel of the canvas is, cleared or not before.
        let clear = tiny_skia::PremultipliedColorU8::TRANSPARENT;
        px[n..].fill(clear);
        let px = &mut px[..n];
        let vm = self.map.as_visible();
        let chunk = w * 8;
        // Black ink: the premultiplied pixel (0, 0, 0, a), one look-up for most counts.
        let lut = alpha.lut(tone::LUT_LEN);
        let alpha_of = |count: u32| match lut.get(count as usize) {
            Some(&a) => a,
            None => alpha.alpha(count),
        };
        let shades: [tiny_skia::PremultipliedColorU8; 256] = std::array::from_fn(|a| {
            tiny_skia::PremultipliedColorU8::from_rgba(0, 0, 0, a as u8).unwrap_or(clear)
        });
        // On the global pool, where the display pass that follows runs too: on the dweet's own
        // pool, its workers were still spinning when the display's started, and scale 15's
        // pixels and display took 1.01-1.10x scale 1's (criterion, four runs) instead of
        // 0.85-0.96x. Every pixel depends on its own slot alone, so the pool cannot change one.
        match vm {
            Some(vm) => {
                let (slots, counts) = (vm.pixel_slots(), vm.slot_counts());
                let mut scratch = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
                scratch.resize(counts.len(), 0);
                scratch
                    .par_chunks_mut(1 << 16)
                    .zip(counts.par_chunks(1 << 16))
                    .for_each(|(a, c)| {
                        for (a, &c) in a.iter_mut().zip(c) {
                            *a = alpha_of(c);
                        }
                    });
                let slot_alpha = &scratch[..];
                let empty = shades[alpha_of(0) as usize];
                px.par_chunks_mut(chunk).enumerate().for_each(|(k, part)| {
                    for (p, &s) in part.iter_mut().zip(&slots[k * chunk..]) {
                        *p = match slot_alpha.get(s as usize) {
                            Some(&a) => shades[a as usize],
                            None => empty, // NO_SLOT: a pixel that sees no surface
                        };
                    }
                });
            }
            None => {
                let (map, cells) = (self.map.as_ref(), &self.table().cells);
                px.par_chunks_mut(chunk).enumerate().for_each(|(k, part)| {
                    for (p, cell) in part.iter_mut().zip(&cells[k * chunk..]) {
                        *p = shades[alpha_of(cell.map_or(0, |c| map.get(c))) as usize];
                    }
                });
            }
        }
    }

    /// Messages for the host to show once (why the map is a hash map, say), taken.
    pub fn take_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notes)
    }

    /// The live frame: photons until the budget, less what the rest of the frame took lately
    /// (see [`Dweet::frame`]), is spent, then the pixels.
    fn frame_live(&mut self, budget: Duration, start: Instant, x: &mut Context) {
        let stop = start + budget.saturating_sub(self.rest_time);
        let mut first = true;
        loop {
            let now = Instant::now();
            let left = stop.saturating_duration_since(now);
            if left.is_zero() && !first {
                break;
            }
            // Half the time left at the measured rate, so the last chunk ends near `stop`.
            let n = if self.trace_rate > 0.0 {
                ((self.trace_rate * left.as_secs_f64() * 0.5) as u64).clamp(BATCH / 4, 256 * BATCH)
            } else {
                BATCH
            };
            self.trace(n);
            self.traced += now.elapsed();
            let secs = now.elapsed().as_secs_f64();
            if secs > 0.0 {
                let r = n as f64 / secs;
                self.trace_rate = if self.trace_rate == 0.0 {
                    r
                } else {
                    0.7 * self.trace_rate + 0.3 * r
                };
            }
            first = false;
            if left < Duration::from_micros(300) {
                break;
            }
        }
        self.draw(x);
    }
}

impl Dweet for PhotonDweet {
    fn frame(&mut self, t: f64, x: &mut Context) {
        let start = Instant::now();
        self.traced = Duration::ZERO;
        // c.width&=i=8320 (1920 & 8320 = 128), or the scaled width; either clears the canvas.
        // Outside the JavaScript's own frame, the pixel pass writes every pixel, so the clear
        // is left to it.
        let w = if self.scene.scale == 1 {
            (march::to_int32(x.canvas_width() as f64) & 8320) as f64
        } else {
            self.scene.width as f64
        };
        if self.budget.is_none() && self.cfg.is_js_exact() && self.scene.is_dweet() {
            x.set_canvas_width(w);
        } else {
            x.set_canvas_width_to_overwrite(w);
        }
        x.set_style("filter:invert(1"); // c.style='filter:invert(1'
        if t == 0.0 {
            self.replay.carry = models::replay::FIRST_STEP; // t||(a=b=z=.5)
            self.chains.reset();
        }
        self.replay.t = t;
        if x.canvas_width() != self.width {
            // Someone else resized the canvas: nothing to draw into, but cleared, as `c.width`
            // clears it.
            x.set_canvas_width(w);
            return;
        }
        let before = self.emitted;
        match self.budget {
            None if self.cfg.is_js_exact() && self.scene.is_dweet() => self.frame_js(t, x),
            None => {
                self.trace(self.cfg.photons);
                self.draw(x);
            }
            Some(budget) => self.frame_live(budget, start, x),
        }
        let (half, map, emitted) = (&mut self.half, self.map.as_ref(), self.emitted);
        self.pool.install(|| half.observe(map, emitted));
        if self.budget.is_some() {
            // The rest of the frame, kept back from the next frames' tracing: a slower frame
            // is followed at once, a faster one slowly.
            let rest = start.elapsed().saturating_sub(self.traced);
            self.rest_time = if rest > self.rest_time {
                rest
            } else {
                (self.rest_time * 7 + rest) / 8
            };
        }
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

    fn take_notes(&mut self) -> Vec<String> {
        PhotonDweet::take_notes(self)
    }

    /// With `scale=auto`, a new width that calls for another scale starts the run again at
    /// that scale (the scene, camera and map are the scale's).
    fn set_view_width(&mut self, width: u32) {
        if !self.cfg.auto_scale {
            return;
        }
        let k = super::scale_for_width(width);
        if k == self.scene.scale {
            return;
        }
        let cfg = Config {
            scale: k,
            ..self.cfg.clone()
        };
        match PhotonDweet::new(cfg) {
            Ok(mut d) => {
                d.budget = self.budget;
                d.notes
                    .push(format!("the window shows {width} pixels wide: scale {k}"));
                *self = d;
            }
            Err(e) => self
                .notes
                .push(format!("cannot follow the window to scale {k}: {e:#}")),
        }
    }
}
