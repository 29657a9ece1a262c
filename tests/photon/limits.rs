//! The photon renderer at its edges: stiff steps (near zero, starting inside a wall, grazing),
//! leaks through thin walls and gaps, count saturation and brightness at 10^12 and 0 photons,
//! extreme settings (photons 0, 1, 10^8; rattles 0 and 1000; rooms of 1 and 4096 cells), and
//! the `dweet` model's PRNG past the point where f64 breaks it. docs/limits.md.

use dweet::photon::march::{cell_of, fly, End, Event, Limits, Stepper, MAX_STEPS};
use dweet::photon::models::{cube::CubeModel, dweet::DweetModel, ideal::IdealModel, Model};
use dweet::photon::scene::{solid_js_fast, Scene, Vec3};
use dweet::photon::{map, Config, PhotonDweet, MAX_PHOTONS};
use dweet::{Context, Dweet, Settings};

struct Fixed(Vec3);
impl Stepper for Fixed {
    fn redirect(&mut self, _: Vec3, _: Vec3) -> Vec3 {
        self.0
    }
}

fn cfg(s: &[(&str, &str)]) -> anyhow::Result<Config> {
    let mut st = Settings::new();
    for (k, v) in s {
        st.set(k, v);
    }
    Config::from_settings(&st)
}

fn frames(d: &mut PhotonDweet, n: u64) -> Context {
    let mut x = Context::new();
    for i in 0..n {
        x.set_frame(i + 1);
        d.frame(dweet::clock::t_of(i + 1), &mut x);
    }
    x
}

#[test]
fn a_step_near_zero_is_capped_counted_and_does_not_stick() {
    let light = Scene::dweet().light;
    // The dweet model from the light with a step of 1e-9: 2^24 steps go 0.017 units.
    let mut m = DweetModel {
        t: 1.0,
        ..DweetModel::new()
    };
    let f = fly(
        solid_js_fast,
        &mut m,
        light,
        [1e-9; 3],
        Limits::default(),
        |_| true,
    );
    assert_eq!((f.end, f.steps, f.hits), (End::StepCap, MAX_STEPS, 0));
    // A fixed stepper whose step is lost in rounding (1e-300 added to 88 is 88).
    let f = fly(
        solid_js_fast,
        &mut Fixed([1e-300; 3]),
        light,
        [1e-300; 3],
        Limits {
            rattles: 1,
            max_steps: 1000,
        },
        |_| true,
    );
    assert_eq!((f.end, f.pos), (End::StepCap, light));
    // In the dweet: the capped photon is counted and reported; the next photon starts again
    // from the first step (0.5, 0.5, 0.5) instead of inheriting the stuck one.
    let mut d = PhotonDweet::new(Config::default()).unwrap();
    d.set_dweet_step([1e-9; 3]);
    d.trace(3);
    assert_eq!((d.capped(), d.emitted()), (1, 3));
    assert!(d.steps() > MAX_STEPS);
    assert!(d.status().unwrap().contains("1 capped"), "{:?}", d.status());
    // With no capped photon the status says nothing about it.
    let fresh = PhotonDweet::new(Config::default()).unwrap();
    assert!(!fresh.status().unwrap().contains("capped"));
}

#[test]
fn a_photon_starting_inside_a_surface_is_absorbed_there() {
    // Inside the wall (everything outside the room is solid) and inside the block.
    for start in [[-5.0, 30.0, 30.0], [50.0, 50.0, 70.0]] {
        for rattles in [0, 1, 1000] {
            let lim = Limits {
                rattles,
                max_steps: MAX_STEPS,
            };
            let mut cells = Vec::new();
            let f = fly(
                solid_js_fast,
                &mut CubeModel::new(0, 1),
                start,
                [0.3, -0.2, 0.1],
                lim,
                |e| {
                    if let Event::Hit(p) = e {
                        cells.push(cell_of(p));
                    }
                    true
                },
            );
            // Every step lands inside (5 units deep, cube steps under 1 per axis, for the
            // first four; the block is 33 wide), so it is absorbed after rattles + 1.
            if rattles < 4 {
                assert_eq!(
                    (f.end, f.hits, f.steps),
                    (End::Absorbed, rattles as u64 + 1, rattles as u64 + 1)
                );
            } else {
                assert!(matches!(f.end, End::Absorbed | End::StepCap), "{f:?}");
                // A thousand rattles is a random walk: it may come back out into the room,
                // and then land again, so only the first four landings are certain.
                assert!(f.hits >= 4, "{f:?}");
            }
            assert_eq!(cells.len() as u64, f.hits);
        }
    }
}

#[test]
fn grazing_steps_land_at_a_tiny_depth_or_run_along_the_wall() {
    // 0.001 above the floor (Y = 65), falling 1e-7 per step while moving 1e-4 along X.
    let start = [64.0, 64.999, 20.0]; // in front of the block
    let mut hit = None;
    let f = fly(
        solid_js_fast,
        &mut Fixed([0.0, -0.5, 0.0]),
        start,
        [1e-4, 1e-7, 0.0],
        Limits::default(),
        |e| {
            if let Event::Hit(p) = e {
                hit = Some(p);
            }
            false
        },
    );
    let p = hit.unwrap();
    assert_eq!(f.end, End::Stopped);
    assert!((9_990..=10_010).contains(&f.steps), "{}", f.steps);
    assert!(p[1] > 65.0 && p[1] - 65.0 <= 1e-7, "{p:?}");
    assert_eq!(cell_of(p), [!65, !65, !20]);
    // Exactly parallel: it never enters the floor and runs 650 000 steps to the right wall.
    let mut first = None;
    let f = fly(
        solid_js_fast,
        &mut Fixed([0.0, -0.5, 0.0]),
        start,
        [1e-4, 0.0, 0.0],
        Limits::default(),
        |e| {
            if let Event::Hit(p) = e {
                first.get_or_insert(p);
            }
            false
        },
    );
    assert!((649_990..=650_010).contains(&f.steps), "{}", f.steps);
    assert_eq!(cell_of(first.unwrap()), [!129, !64, !20]);
}

/// A box of air (0, n)³ in walls `w` thick, with nothing outside them.
struct Shell {
    n: f64,
    w: f64,
    /// A square hole of this side through the ceiling (Y < 0), centred; 0 for none.
    gap: f64,
}

impl Shell {
    fn inside(&self, p: Vec3, lo: f64, hi: f64) -> bool {
        p.iter().all(|&v| v > lo && v < hi)
    }
    fn beyond(&self, p: Vec3) -> bool {
        !self.inside(p, -self.w, self.n + self.w)
    }
    fn wall(&self, p: Vec3) -> bool {
        let h = (self.n - self.gap) / 2.0;
        let in_gap = p[1] <= 0.0 && [p[0], p[2]].iter().all(|&v| v > h && v < self.n - h);
        !self.beyond(p) && !self.inside(p, 0.0, self.n) && !in_gap
    }
}

/// What photons did in a [`Shell`].
#[derive(Debug, Default)]
struct Leaks {
    photons: u64,
    leaked: u64,
    /// Wall landings within 1 of a second face (by an edge or corner), and leaks from them.
    edge_landings: u64,
    edge_leaks: u64,
    /// The other wall landings, and leaks from them.
    face_landings: u64,
    face_leaks: u64,
}

impl Leaks {
    fn rate(&self) -> f64 {
        self.leaked as f64 / self.photons as f64
    }
    fn edge_rate(&self) -> f64 {
        self.edge_leaks as f64 / self.edge_landings as f64
    }
    fn face_rate(&self) -> f64 {
        self.face_leaks as f64 / self.face_landings as f64
    }
}

/// Photons of `model` from the centre of `s`, rattles 1. A landing beyond the walls is a leak
/// and ends the photon; it is put down to the wall landing before it.
fn leaks<M: Model>(s: &Shell, photons: u64, make: impl Fn(u64) -> M) -> Leaks {
    let mut l = Leaks {
        photons,
        ..Leaks::default()
    };
    let c = s.n / 2.0;
    let edge = |q: Vec3| q.iter().filter(|&&v| v < 1.0 || v > s.n - 1.0).count() >= 2;
    for i in 0..photons {
        let mut m = make(i);
        let (off, step) = m.emit();
        let start = [c + off[0], c + off[1], c + off[2]];
        let mut last_wall = None;
        fly(
            |p| s.wall(p) || s.beyond(p),
            &mut m,
            start,
            step,
            Limits::default(),
            |e| {
                let Event::Hit(p) = e else { return true };
                if s.beyond(p) {
                    l.leaked += 1;
                    match last_wall.map(edge) {
                        Some(true) => l.edge_leaks += 1,
                        _ => l.face_leaks += 1,
                    }
                    return false;
                }
                match edge(p) {
                    true => l.edge_landings += 1,
                    false => l.face_landings += 1,
                }
                last_wall = Some(p);
                true
            },
        );
    }
    l
}

#[test]
fn thin_walls_leak_and_the_rooms_walls_do_not() {
    let n = 200_000;
    let thin = Shell {
        n: 16.0,
        w: 1.0,
        gap: 0.0,
    };
    let cube = leaks(&thin, n, |i| CubeModel::new(0, i));
    let unit = leaks(&thin, n, |i| IdealModel::new(0, i));
    for (name, l) in [("cube", &cube), ("unit", &unit)] {
        eprintln!(
            "1-cell walls, 16-cell room, {n} photons, {name} steps: {:.4} leak; per wall landing {:.4} by an edge, {:.4} elsewhere",
            l.rate(),
            l.edge_rate(),
            l.face_rate()
        );
    }
    // A wall one cell thick lets a quarter of the photons through: the first landing is up to
    // a cell deep, and the step after it can carry the photon out the other side.
    for l in [&cube, &unit] {
        assert!((0.2..0.35).contains(&l.rate()), "{l:?}");
    }
    // The write-up's weak corners: with cube steps a landing by an edge or corner leaks 1.2
    // times as often as one elsewhere (0.149 against 0.124, ±0.001). With unit steps it does
    // not (0.129 against 0.133): the cube's long diagonal steps are what cut the corner.
    assert!(cube.edge_rate() > 1.12 * cube.face_rate(), "{cube:?}");
    assert!(unit.edge_rate() < 1.05 * unit.face_rate(), "{unit:?}");
    // Two cells thick: a first landing is under 1 deep and a step under 1 per axis, so with one
    // rattle nothing leaks.
    let two = Shell {
        n: 16.0,
        w: 2.0,
        gap: 0.0,
    };
    assert_eq!(leaks(&two, 50_000, |i| CubeModel::new(0, i)).leaked, 0);
    // The dweet's room: everything outside it is solid for 2^32 units, so no photon reaches a
    // far side (one with 1000 rattles gets at most 1001 units deep).
    for d in [1.0, 1e3, 1e9, 4.29e9] {
        for p in [
            [-d, 30.0, 30.0],
            [129.0 + d, 30.0, 30.0],
            [60.0, -d, 60.0],
            [60.0, 65.0 + d, 60.0],
            [60.0, 30.0, 129.0 + d],
        ] {
            assert!(solid_js_fast(p), "{p:?}");
        }
    }
    // Past that, ToInt32 wraps as it does in the JavaScript: the room's air comes back every
    // 2^32 units, and at ±1e300 (a multiple of 2^32) too.
    let two32 = 4294967296.0;
    for p in [
        [two32 + 64.0, 30.0, 30.0],
        [-1e300, 30.0, 30.0],
        [20.0, 1e300, 20.0],
    ] {
        assert!(
            !solid_js_fast(p) && !dweet::photon::scene::solid_js(p),
            "{p:?}"
        );
    }
}

#[test]
fn a_photon_out_through_a_gap_flies_to_the_cap_and_is_counted() {
    let s = Shell {
        n: 16.0,
        w: 1.0,
        gap: 4.0,
    };
    let lim = Limits {
        rattles: 1,
        max_steps: 20_000,
    };
    let (mut capped, mut out) = (0, 0);
    for i in 0..20_000 {
        let mut m = IdealModel::new(0, i);
        let (off, step) = m.emit();
        let f = fly(
            |p| s.wall(p),
            &mut m,
            [8.0 + off[0], 8.0 + off[1], 8.0 + off[2]],
            step,
            lim,
            |_| true,
        );
        capped += (f.end == End::StepCap) as u32;
        out += s.beyond(f.pos) as u32;
    }
    // Nothing stops a photon in the void: every one that left is stopped by the cap.
    assert!(out > 100, "{out}");
    assert_eq!(capped, out);
}

#[test]
fn brightness_at_a_trillion_photons_and_at_none() {
    let mut d =
        PhotonDweet::new(cfg(&[("model", "dweet"), ("photons", "50000")]).unwrap()).unwrap();
    frames(&mut d, 4);
    let tone = d.config().tone;
    let emitted = d.emitted();
    let brightest = d.map().cells().iter().map(|c| c.1).max().unwrap();
    let share = brightest as f64 / emitted as f64;
    eprintln!(
        "brightest cell: {brightest} landings in {emitted} photons ({share:.3e} per photon): u32 saturates after {:.2e} photons",
        u32::MAX as f64 / share
    );
    // At 10^12 photons every count is scaled up 10^12/emitted; none reaches u32::MAX yet, and
    // the image is the same image.
    let big = 1_000_000_000_000u64;
    let k = big as f64 / emitted as f64;
    assert!(brightest as f64 * k < u32::MAX as f64);
    let mut lit = 0;
    for c in d.table().cells.iter().flatten() {
        let n = d.map().get(*c);
        let (now, later) = (
            tone.value(n, emitted, 1),
            tone.value((n as f64 * k) as u32, big, 1),
        );
        assert!(later.is_finite() && (0.0..=1.0).contains(&later));
        assert!((now - later).abs() < 1e-6, "{n}: {now} {later}");
        lit += (later > 0.0) as u32;
    }
    assert!(lit > 7000, "{lit}");
    // Saturated counts and absurd photon totals stay finite; no photons is black, not NaN.
    for (n, p) in [
        (u32::MAX, big),
        (u32::MAX, u64::MAX),
        (1, u64::MAX),
        (u32::MAX, 1),
    ] {
        let v = tone.value(n, p, 15);
        assert!(v.is_finite() && (0.0..=1.0).contains(&v), "{n} {p}: {v}");
    }
    assert_eq!(tone.value(12345, 0, 1), 0.0);
    // The JavaScript's height after 10^12 photons (t = 10^12 / 499 200 s) is finite too.
    let t = big as f64 / dweet::photon::tone::DWEET_PHOTONS_PER_SECOND;
    assert!(dweet::photon::tone::js_height(u32::MAX, t).is_finite());
    let mut none = PhotonDweet::new(cfg(&[("photons", "0")]).unwrap()).unwrap();
    let x = frames(&mut none, 2);
    assert_eq!(none.emitted(), 0);
    assert!(x.pixmap().unwrap().pixels().iter().all(|p| p.alpha() == 0));
}

#[test]
fn photon_and_rattle_limits() {
    for ok in ["0", "1", "100000000"] {
        assert_eq!(
            cfg(&[("photons", ok)]).unwrap().photons,
            ok.parse::<u64>().unwrap()
        );
    }
    let e = cfg(&[("photons", &(MAX_PHOTONS + 1).to_string())])
        .unwrap_err()
        .to_string();
    assert!(e.contains("--photons") && e.contains("100000000"), "{e}");
    for ok in ["0", "1000"] {
        cfg(&[("rattles", ok)]).unwrap();
    }
    let e = cfg(&[("rattles", "1001")]).unwrap_err().to_string();
    assert!(e.contains("--rattles") && e.contains("1000"), "{e}");
    // 0 and 1 photons per frame run, in both the ordered and the batched paths.
    for model in ["dweet", "cube"] {
        for p in [0u64, 1] {
            let mut d =
                PhotonDweet::new(cfg(&[("model", model), ("photons", &p.to_string())]).unwrap())
                    .unwrap();
            frames(&mut d, 3);
            assert_eq!((d.emitted(), d.capped()), (3 * p, 0), "{model} {p}");
        }
    }
    // Rattles 0: absorbed at the first landing, so one count per photon.
    let mut d = PhotonDweet::new(
        cfg(&[("model", "cube"), ("photons", "20000"), ("rattles", "0")]).unwrap(),
    )
    .unwrap();
    frames(&mut d, 1);
    assert_eq!(d.map().total(), d.emitted() - d.capped());
    // Rattles 1000: photons wander 1000 landings deep into the infinite walls; the map's bounds
    // grow with the depth, past the dense grid's limit, so it is a hash map (with the reason).
    let mut d = PhotonDweet::new(
        cfg(&[("model", "ideal"), ("photons", "2000"), ("rattles", "1000")]).unwrap(),
    )
    .unwrap();
    assert_eq!(d.map().kind(), "hash map");
    assert!(d.map_note.as_deref().unwrap().contains("MiB"));
    frames(&mut d, 1);
    let per_photon = d.map().total() as f64 / d.emitted() as f64;
    eprintln!("rattles 1000: {per_photon:.1} landings per photon");
    assert!(per_photon > 10.0, "{per_photon}");
    assert_eq!(d.capped(), 0);
}

#[test]
fn rooms_of_one_and_of_4096_cells() {
    // One cell: the light and eye at its centre; every step lands in a wall.
    for model in ["dweet", "cube", "ideal"] {
        let mut d = PhotonDweet::with_scene(
            cfg(&[("model", model), ("photons", "5000")]).unwrap(),
            Scene::boxed(1).unwrap(),
        )
        .unwrap();
        assert_eq!(d.map().kind(), "dense grid");
        let x = frames(&mut d, 2);
        assert_eq!((d.emitted(), d.capped()), (10_000, 0), "{model}");
        assert!(d.map().total() >= 10_000);
        assert!(d.table().cells.iter().all(Option::is_some));
        let lit = x
            .pixmap()
            .unwrap()
            .pixels()
            .iter()
            .filter(|p| p.alpha() > 0)
            .count();
        assert!(lit > 1000, "{model}: {lit}");
    }
    // 4096 cells a side: a dense grid would be 4105³ × 4 bytes, 258 GiB; it is never allocated.
    let mut d = PhotonDweet::with_scene(
        cfg(&[("model", "cube"), ("photons", "500")]).unwrap(),
        Scene::boxed(4096).unwrap(),
    )
    .unwrap();
    assert_eq!(d.map().kind(), "hash map");
    let note = d.map_note.clone().unwrap();
    eprintln!("4096 room: {note}");
    assert!(
        note.contains("MiB") && note.contains("hash map") && note.contains("limit 512"),
        "{note}"
    );
    frames(&mut d, 2);
    assert_eq!((d.emitted(), d.capped()), (1000, 0));
    assert!(d.map().total() >= 1000);
    assert!(d.status().unwrap().contains("hash map"));
    // The same bounds straight from the map module.
    let (lo, hi) = Scene::boxed(4096).unwrap().key_bounds(3.0);
    assert_eq!(map::for_bounds(lo, hi).0.kind(), "hash map");
}

#[test]
fn past_1e17_seconds_the_prng_wrecks_the_image_and_fools_the_estimate() {
    use dweet::photon::feedback::image_error;
    use dweet::photon::models::ModelKind;
    use dweet::photon::reference::{build, RefKey};
    let r = build(
        RefKey::new(ModelKind::Dweet, 1, 8320, 8 * 8320).unwrap(),
        0,
        |_, _| {},
    )
    .unwrap();
    let good = image_error(0.0, 8, &r);
    let bad = image_error(1e17, 8, &r);
    eprintln!("{good:?}\n{bad:?}");
    assert!(bad.rel_rmse > 2.0 * good.rel_rmse, "{good:?} {bad:?}");
    assert!(bad.cells_lit * 2 < good.cells_lit);
    // The run's own estimate sees noise only: it calls the wrecked image better than the good one.
    assert!(bad.estimate < good.estimate / 2.0, "{good:?} {bad:?}");
}
