//! `stroke` with `lineWidth`, `lineCap`, `lineJoin`, `miterLimit` (default 10), stroke colours
//! and `globalAlpha`, under transforms.

use crate::util::{area, assert_rel, cov, exact_cov, px, AA_TOL};
use dweet::Context;
use std::f64::consts::PI;

fn line(cap: &str) -> Context {
    let mut x = Context::with_size(32, 20);
    x.set_line_width(4.0);
    x.set_line_cap(cap);
    x.move_to(2.0, 10.0);
    x.line_to(30.0, 10.0);
    x.stroke();
    x
}

#[test]
fn line_width_and_caps() {
    let butt = line("butt");
    for i in [2, 15, 29] {
        for j in 8..12 {
            assert_eq!(px(&butt, i, j), [0, 0, 0, 255], "({i},{j})");
        }
        assert_eq!(px(&butt, i, 7), [0; 4]);
        assert_eq!(px(&butt, i, 12), [0; 4]);
    }
    assert_eq!(px(&butt, 1, 10), [0; 4], "butt: nothing before the start");
    assert_eq!(px(&butt, 30, 10), [0; 4], "butt: nothing past the end");
    assert_rel(area(&butt), 28.0 * 4.0, 1e-9, "butt area");

    let square = line("square");
    assert_eq!(px(&square, 0, 10), [0, 0, 0, 255], "square cap reaches x=0");
    assert_eq!(
        px(&square, 31, 8),
        [0, 0, 0, 255],
        "square cap reaches x=32"
    );
    assert_rel(area(&square), 32.0 * 4.0, 1e-9, "square area");

    let round = line("round");
    assert_eq!(px(&round, 1, 10), [0, 0, 0, 255]);
    assert_rel(area(&round), 28.0 * 4.0 + PI * 4.0, 0.005, "round area");
    // The cap's pixels are covered as the half disc of radius 2 around (2, 10) covers them.
    for (i, j) in [(0, 8), (0, 9), (1, 8), (0, 10), (0, 11)] {
        let want = exact_cov(i, j, |u, v| (u - 2.0).powi(2) + (v - 10.0).powi(2) <= 4.0);
        assert!(
            (cov(&round, i, j) - want).abs() <= AA_TOL,
            "({i},{j}) vs {want}"
        );
    }
}

fn corner(join: &str) -> Context {
    let mut x = Context::with_size(32, 32);
    x.set_line_width(4.0);
    x.set_line_join(join);
    x.move_to(4.0, 20.0);
    x.line_to(20.0, 20.0);
    x.line_to(20.0, 4.0);
    x.stroke();
    x
}

#[test]
fn line_joins() {
    let miter = corner("miter");
    assert_eq!(
        px(&miter, 21, 21),
        [0, 0, 0, 255],
        "miter fills the outer corner"
    );
    assert_rel(area(&miter), 128.0, 1e-9, "miter area");
    let bevel = corner("bevel");
    assert_eq!(
        px(&bevel, 21, 21),
        [0; 4],
        "bevel cuts the corner at x+y=42"
    );
    assert_eq!(px(&bevel, 20, 20), [0, 0, 0, 255]);
    assert_rel(area(&bevel), 126.0, 0.005, "bevel area");
    let round = corner("round");
    let want = exact_cov(21, 21, |u, v| {
        (u - 20.0).powi(2) + (v - 20.0).powi(2) <= 4.0
    });
    assert!(
        (cov(&round, 21, 21) - want).abs() <= AA_TOL,
        "{}",
        cov(&round, 21, 21)
    );
    assert_rel(area(&round), 124.0 + PI, 0.005, "round area");
    // Unknown names are ignored.
    let mut x = Context::new();
    x.set_line_join("pointy");
    x.set_line_cap("flat");
    assert_eq!(x.state().line_join, dweet::LineJoin::Miter);
    assert_eq!(x.state().line_cap, dweet::LineCap::Butt);
}

/// A sharp join: the segments meet at 22.6°, so the miter is 5.1 times the half width long.
fn sharp(limit: Option<f64>) -> Context {
    let mut x = Context::with_size(100, 100);
    x.set_line_width(6.0);
    if let Some(m) = limit {
        x.set_miter_limit(m);
    }
    x.move_to(10.0, 40.0);
    x.line_to(60.0, 50.0);
    x.line_to(10.0, 60.0);
    x.stroke();
    x
}

#[test]
fn miter_limit_defaults_to_ten() {
    // Miter length / line width = 1/sin(11.3°) = 5.1: drawn under the default limit of 10
    // (the tip is at x = 60 + 3 * 5.1 = 75.3), cut to a bevel under a limit of 4.
    let default = sharp(None);
    assert_eq!(default.state().miter_limit, 10.0);
    assert!(px(&default, 68, 49)[3] >= 250, "{:?}", px(&default, 68, 49));
    assert!(px(&default, 74, 49)[3] > 0);
    assert_eq!(px(&default, 77, 49), [0; 4], "past the tip");
    let limited = sharp(Some(4.0));
    assert_eq!(px(&limited, 68, 49), [0; 4]);
    assert_eq!(px(&limited, 64, 49), [0; 4]);
    assert_eq!(px(&sharp(Some(6.0)), 68, 49), px(&default, 68, 49));
}

#[test]
fn strokes_scale_with_the_transform() {
    let mut x = Context::with_size(64, 20);
    x.scale(3.0, 1.0);
    x.set_line_width(2.0);
    x.move_to(10.0, 2.0);
    x.line_to(10.0, 18.0);
    x.stroke();
    for i in 27..33 {
        assert_eq!(px(&x, i, 10), [0, 0, 0, 255], "x={i}");
    }
    assert_eq!(px(&x, 26, 10), [0; 4]);
    assert_eq!(px(&x, 33, 10), [0; 4]);
    assert_rel(area(&x), 6.0 * 16.0, 1e-9, "scaled stroke");
}

#[test]
fn stroke_style_and_global_alpha() {
    let mut x = Context::with_size(32, 20);
    x.set_line_width(4.0);
    x.set_stroke_style("rgba(0,0,255,.5)");
    x.set_fill_style("red"); // not used by stroke
    x.move_to(2.0, 10.0);
    x.line_to(30.0, 10.0);
    x.stroke();
    assert_eq!(px(&x, 10, 10), [0, 0, 128, 128]);
    let mut y = Context::with_size(32, 20);
    y.set_line_width(4.0);
    y.set_stroke_style("#0f0");
    y.set_global_alpha(0.5);
    y.move_to(2.0, 10.0);
    y.line_to(30.0, 10.0);
    y.stroke();
    assert_eq!(px(&y, 10, 10), [0, 128, 0, 128]);
}
