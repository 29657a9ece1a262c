//! The registry's dweets: each fits dwitter's limit, runs 120 frames headless without an error,
//! draws something, repeats exactly, and together they use every 2D-context feature of issue 2
//! (checked in both the JS and its Rust port).

use crate::util::blank;
use dweet::{registry, Runner, Settings};

/// (feature, dweet that uses it, text in its JS, text in its port).
const FEATURES: &[(&str, &str, &str, &str)] = &[
    ("R() colour", "vortex", "=R(", "R(t * 40.0"),
    ("CSS rgb()", "blinds", "'rgb(", "\"rgb("),
    ("CSS rgba()", "rain", "'rgba(", "\"rgba("),
    ("CSS hsl()", "blinds", "`hsl(", "\"hsl("),
    ("CSS hsla()", "bubbles", "`hsla(", "\"hsla("),
    ("CSS #hex", "glow", "'#f415'", "\"#f415\""),
    ("CSS named colour", "seismo", "'tan'", "\"tan\""),
    ("fillRect", "vortex", "fillRect(", ".fill_rect("),
    ("clearRect", "tiles", "clearRect(", ".clear_rect("),
    ("strokeRect", "squares", "strokeRect(", ".stroke_rect("),
    ("globalAlpha", "tiles", "globalAlpha=", ".set_global_alpha("),
    (
        "a composite mode that clears outside",
        "porthole",
        "='destination-in'",
        "(\"destination-in\")",
    ),
    ("lighter", "glow", "='lighter'", "(\"lighter\")"),
    ("beginPath", "bubbles", "beginPath(", ".begin_path()"),
    ("moveTo", "comb", "moveTo(", ".move_to("),
    (
        "lineTo (as moveTo on an empty path)",
        "star",
        "lineTo(",
        ".line_to(",
    ),
    ("closePath", "star", "closePath()", ".close_path()"),
    ("rect", "blinds", ")rect(", ".rect("),
    ("arc", "porthole", "arc(", ".arc("),
    ("ellipse", "bubbles", "ellipse(", ".ellipse("),
    ("fill", "blinds", "fill()", ".fill()"),
    ("stroke", "star", "stroke()", ".stroke()"),
    ("lineWidth", "star", "lineWidth=", ".set_line_width("),
    (
        "lineCap",
        "comb",
        "lineCap='round'",
        ".set_line_cap(\"round\")",
    ),
    (
        "lineJoin",
        "squares",
        "lineJoin='round'",
        ".set_line_join(\"round\")",
    ),
    ("miterLimit", "star", "miterLimit=", ".set_miter_limit("),
    ("save", "tiles", "save()", ".save()"),
    ("restore", "tiles", "restore()", ".restore()"),
    ("translate", "squares", "translate(", ".translate("),
    ("rotate", "squares", "rotate(", ".rotate("),
    ("scale", "squares", "scale(", ".scale("),
    ("setTransform", "vortex", "setTransform(", ".set_transform("),
    (
        "resetTransform",
        "rain",
        "resetTransform()",
        ".reset_transform()",
    ),
    (
        "drawImage(c,...) feedback",
        "vortex",
        "drawImage(c,",
        ".draw_image(",
    ),
    (
        "getImageData",
        "seismo",
        "getImageData(",
        ".get_image_data(",
    ),
    (
        "putImageData",
        "seismo",
        "putImageData(",
        ".put_image_data(",
    ),
    (
        "a small canvas scaled up",
        "seismo",
        "c.width=w=99",
        ".set_canvas_width(w)",
    ),
    (
        "c.style filter",
        "seismo",
        "c.style.filter=",
        "set(\"filter\"",
    ),
    (
        "c.style.background",
        "seismo",
        "c.style.background=",
        "set(\"background\"",
    ),
];

/// A registered dweet's Rust source, `dweets/NAME.rs`, to check that the port makes the calls
/// the JavaScript makes. The names come from the registry, not a list kept here.
fn port(name: &str) -> String {
    let path = format!("{}/dweets/{name}.rs", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

#[test]
fn every_js_fits_in_140_characters() {
    for e in registry::all() {
        // The site counts code points after turning CRLF into LF.
        let n = e.js.replace("\r\n", "\n").chars().count();
        if e.name == "photon" {
            // Issue 3 allows the photon dweet a readable long form; its file says how long.
            assert!(dweet::dweets::photon::JS.len() == n && n > 140);
            continue;
        }
        // The site's limit is 140 characters: a dweet of exactly 140 is allowed.
        assert!(n <= 140, "{}: {n} characters", e.name);
        if e.name != "default" && e.name != "tangles" {
            assert!(
                port(e.name).contains(&format!("{n} characters")),
                "{}: the doc states its length",
                e.name
            );
        }
    }
    assert!(
        registry::all().len() >= 1 + 4,
        "at least four of the project's own"
    );
}

#[test]
fn every_dweet_runs_120_frames_and_draws() {
    for e in registry::all() {
        let mut r = Runner::new(registry::build(e.name, &Settings::new()).unwrap());
        for _ in 0..120 {
            let rep = r.step();
            assert!(
                rep.error.is_none(),
                "{} frame {}: {:?}",
                e.name,
                rep.n,
                rep.error
            );
        }
        assert!(!blank(r.context()), "{} draws something", e.name);
        let shown = dweet::display::render_site_frame(r.context());
        let first = shown.pixels()[0];
        assert!(
            shown.pixels().iter().any(|p| *p != first),
            "{}: the view is not one flat colour",
            e.name
        );
    }
}

#[test]
fn dweets_repeat_exactly() {
    for e in registry::all() {
        let run = || {
            let mut r = Runner::new(registry::build(e.name, &Settings::new()).unwrap());
            r.run_to(61, |_| {});
            r.context().pixmap().unwrap().data().to_vec()
        };
        assert!(run() == run(), "{} is deterministic", e.name);
    }
}

#[test]
fn together_they_use_every_feature() {
    for (feature, name, js_needle, port_needle) in FEATURES {
        let js = registry::find(name).unwrap().js;
        assert!(
            js.contains(js_needle),
            "{feature}: {name}'s JS has {js_needle:?}"
        );
        assert!(
            port(name).contains(port_needle),
            "{feature}: {name}'s port has {port_needle:?}"
        );
    }
    // Beyond the text: the small canvas, the filter and the background take effect.
    let mut r = Runner::new(registry::build("seismo", &Settings::new()).unwrap());
    r.step();
    let x = r.context();
    assert_eq!(x.canvas_width(), 99);
    assert!(!x.style().filters.is_empty());
    assert!(x.style().background.is_some());
    let mut r = Runner::new(registry::build("porthole", &Settings::new()).unwrap());
    r.step();
    assert_eq!(r.context().canvas_width(), 96);
    // destination-in cleared the corners of the striped canvas.
    assert_eq!(
        r.context().pixmap().unwrap().pixel(0, 0).unwrap().alpha(),
        0
    );
    assert_eq!(
        r.context().pixmap().unwrap().pixel(48, 27).unwrap().alpha(),
        255
    );
}

#[test]
fn feedback_reads_the_previous_frame() {
    // vortex's drawImage(c,0,0) carries the last frames outward: after 60 frames far more is
    // painted than the 40x40 square of one frame.
    let mut r = Runner::new(registry::build("vortex", &Settings::new()).unwrap());
    r.run_to(60, |_| {});
    let painted = r
        .context()
        .pixmap()
        .unwrap()
        .pixels()
        .iter()
        .filter(|p| p.alpha() > 0)
        .count();
    assert!(painted > 20 * 1600, "{painted} pixels painted");
}
