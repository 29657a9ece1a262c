//! The photon dweet as a dweet: deterministic headless frames, the same pixels for any thread
//! count, black before any photon, a recognisable room, the scale option and the live budget,
//! and a room-level measurement of how the models light the room's corners.

use dweet::photon::{Config, PhotonDweet};
use dweet::{Context, Dweet, Settings};
use std::time::Duration;

fn run(cfg: Config, frames: u64) -> (PhotonDweet, Context) {
    let mut d = PhotonDweet::new(cfg).unwrap();
    let mut x = Context::new();
    for n in 0..frames {
        x.set_frame(n + 1);
        d.frame(dweet::clock::t_of(n), &mut x);
    }
    (d, x)
}

fn cfg(s: &[(&str, &str)]) -> Config {
    let mut st = Settings::new();
    for (k, v) in s {
        st.set(k, v);
    }
    Config::from_settings(&st).unwrap()
}

fn grey(x: &Context, px: u32, py: u32) -> u8 {
    x.pixmap().unwrap().pixel(px, py).unwrap().alpha() // black ink: the inverted grey
}

#[test]
fn headless_frames_repeat_exactly() {
    let (_, a) = run(Config::default(), 3);
    let (_, b) = run(Config::default(), 3);
    assert_eq!(a.pixmap().unwrap().data(), b.pixmap().unwrap().data());
    assert_eq!(a.canvas_width(), 128);
    assert_eq!(a.style().filters.len(), 1);
    let png = |x: &Context| dweet::frame_png(x, false).unwrap();
    assert_eq!(png(&a), png(&b));
}

#[test]
fn same_pixels_for_any_thread_count() {
    for model in ["cube", "ideal"] {
        let one = run(
            cfg(&[("model", model), ("photons", "30000"), ("threads", "1")]),
            2,
        );
        let two = run(
            cfg(&[("model", model), ("photons", "30000"), ("threads", "2")]),
            2,
        );
        assert_eq!(one.0.map().cells(), two.0.map().cells(), "{model}");
        assert_eq!(
            one.1.pixmap().unwrap().data(),
            two.1.pixmap().unwrap().data()
        );
        assert_eq!(one.0.emitted(), 60_000);
    }
}

#[test]
fn no_photons_is_black_never_nan() {
    let (d, x) = run(cfg(&[("model", "cube"), ("photons", "0")]), 2);
    assert_eq!(d.emitted(), 0);
    assert!(x.pixmap().unwrap().pixels().iter().all(|p| p.alpha() == 0));
    // The dweet's own frame 0 (t = 0): every height is Infinity or NaN, so nothing is drawn.
    let (d, x) = run(Config::default(), 1);
    assert!(d.js_heights().iter().all(|h| !h.is_finite()));
    assert!(x.pixmap().unwrap().pixels().iter().all(|p| p.alpha() == 0));
}

#[test]
fn a_recognisable_lit_room() {
    let (d, x) = run(Config::default(), 40);
    assert!(d.js_heights().iter().filter(|h| h.is_finite()).count() > 8000);
    // The block's top (lit from above) against its front face (facing away from the light).
    let top = grey(&x, 40, 27) as u32 + grey(&x, 50, 27) as u32;
    let front = grey(&x, 40, 50) as u32 + grey(&x, 50, 50) as u32;
    assert!(top > front + 60, "top {top} front {front}");
    // The ceiling over the light against the ceiling's far left.
    let spot = grey(&x, 80, 2) as u32;
    let far = grey(&x, 20, 8) as u32;
    assert!(spot > far + 60, "spot {spot} far {far}");
    // Rows 65.. of the page's 72 stay empty: the dweet draws 128x65.
    assert!((65..72).all(|y| (0..128).all(|px| grey(&x, px, y) == 0)));
}

#[test]
fn scale_grows_scene_and_image() {
    let (d, x) = run(
        cfg(&[("model", "ideal"), ("scale", "2"), ("photons", "20000")]),
        2,
    );
    assert_eq!((x.canvas_width(), d.table().rows), (256, 130));
    assert!(x.pixmap().unwrap().pixels()[..256 * 130]
        .iter()
        .any(|p| p.alpha() > 0));
    assert!(d.map_note.is_none());
    // The full map, asked for, falls back to a hash map at scale 8 (and says why); the
    // default map keeps only the cells the camera sees, with nothing to say.
    let big = PhotonDweet::new(cfg(&[("scale", "8"), ("model", "cube"), ("map", "full")])).unwrap();
    assert!(big.map_note.as_deref().unwrap().contains("hash map"));
    let mut big = PhotonDweet::new(cfg(&[("scale", "8"), ("model", "cube")])).unwrap();
    assert!(big.map_note.is_none() && big.take_notes().is_empty());
    assert_eq!(big.map().kind(), "visible cells");
}

#[test]
fn live_budget_spends_time_on_photons() {
    let mut d = PhotonDweet::new(cfg(&[("model", "cube"), ("photons", "1")])).unwrap();
    let mut x = Context::new();
    d.set_live_budget(Some(Duration::from_millis(20)));
    d.frame(0.5, &mut x);
    assert!(d.emitted() >= dweet::photon::BATCH, "{}", d.emitted());
    let s = d.status().unwrap();
    assert!(
        s.contains("photons") && s.contains("/s") && s.contains("cube"),
        "{s}"
    );
}

/// Mean count of floor cells in a strip of X (units from the left or right wall), Z in 8..48.
fn floor_strip(d: &PhotonDweet, from: i32, to: i32) -> f64 {
    let (mut sum, mut n) = (0u64, 0u64);
    for z in 8..48 {
        for dx in from..to {
            for x in [dx, 128 - dx] {
                sum += d.map().get([!x, !65, !z]) as u64;
                n += 1;
            }
        }
    }
    sum as f64 / n as f64
}

const RATIO_DWEET: f64 = 1.025;
const RATIO_CUBE: f64 = 0.954;
const RATIO_IDEAL: f64 = 0.951; // 0.972 with the sine-and-cosine unit vectors: the same model, other photons

#[test]
fn light_reaching_the_floors_edges() {
    // Floor cells against the side walls (X within 2 of a wall) over floor cells 4-8 away:
    // how much light gets into the corner between floor and wall. Pinned figures.
    let mut ratios = Vec::new();
    for (model, frames) in [("dweet", 45), ("cube", 1), ("ideal", 1)] {
        let photons = if model == "dweet" { "8320" } else { "374400" };
        let (d, _) = run(
            cfg(&[("model", model), ("photons", photons), ("map", "full")]),
            frames,
        );
        let r = floor_strip(&d, 0, 2) / floor_strip(&d, 4, 8);
        eprintln!("{model}: edge/inner floor ratio {r:.3}");
        ratios.push(r);
    }
    // The write-up expects XY cycling to make corners harder to reach. Measured here the
    // dweet's floor edges get relatively more light than cube's or ideal's, not less (its
    // cycled steps run along the wall after a landing on it; the emission is also biased).
    let pinned = [RATIO_DWEET, RATIO_CUBE, RATIO_IDEAL];
    for (r, p) in ratios.iter().zip(pinned) {
        assert!((r - p).abs() < 0.01, "{ratios:?} against {pinned:?}");
    }
    assert!(ratios[0] > ratios[1] + 0.03, "{ratios:?}");
}

/// The pixel pass writes every pixel of the canvas itself (the canvas is not cleared for it
/// first): drawn over a canvas full of paint, a frame is the frame drawn on a fresh one, at
/// the dweet's 128-wide canvas (72 rows drawn, the rest transparent) and at a scale.
#[test]
fn the_pixel_pass_leaves_nothing_of_the_last_frame() {
    for c in [
        cfg(&[("model", "fast")]),
        cfg(&[("model", "chains"), ("scale", "3")]),
    ] {
        let (_, fresh) = run(c.clone(), 2);
        let mut x = Context::new();
        let (mut e, _) = run(c, 1);
        // The same size as the dweet's canvas, painted all over.
        x.set_canvas_width(fresh.canvas_width() as f64);
        x.set_fill_style("red");
        x.fill_rect(0.0, 0.0, 4000.0, 4000.0);
        x.set_frame(2);
        e.frame(dweet::clock::t_of(1), &mut x);
        assert_eq!(x.pixmap().unwrap().data(), fresh.pixmap().unwrap().data());
    }
}
