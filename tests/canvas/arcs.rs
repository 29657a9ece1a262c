//! `arc` and `ellipse`: areas against πr², sweeps, directions, the joining line, transforms.

use crate::util::{area, assert_rel, blank, bytes, exact_cov, px, AA_TOL};
use dweet::Context;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

fn disc(r: f64, a0: f64, a1: f64, ccw: bool) -> Context {
    let mut x = Context::with_size(100, 100);
    x.begin_path();
    x.arc(50.0, 50.0, r, a0, a1, ccw);
    x.fill();
    x
}

/// How far under the exact area an arc's fill may come: Skia turns each conic into quadratics
/// within a quarter pixel, and its scan converter flattens those into chords inside the curve;
/// so do we. For the r = 30 disc below,
/// Chromium 148 fills 2814.4 px, 0.46% under π·30², and we 2810.1, 0.61% under (measured
/// 2026-12-18 with `x.arc(50,50,30,0,Math.PI*2);x.fill()` on a 100x100 canvas).
const ARC_AREA_TOL: f64 = 0.009;

/// Chromium 148's area for the r = 30 disc (see [`ARC_AREA_TOL`]).
const CHROMIUM_DISC_30: f64 = 2814.38;

#[test]
fn full_circle_area_and_edges() {
    let x = disc(30.0, 0.0, TAU, false);
    assert_rel(area(&x), PI * 900.0, ARC_AREA_TOL, "disc area");
    assert_rel(
        area(&x),
        CHROMIUM_DISC_30,
        0.003,
        "disc area against Chromium's",
    );
    assert_eq!(px(&x, 50, 50), [0, 0, 0, 255]);
    assert_eq!(px(&x, 50, 21), [0, 0, 0, 255], "just inside the top");
    assert_eq!(px(&x, 5, 5), [0; 4]);
    assert_eq!(px(&x, 50, 18), [0; 4], "just outside the top");
    // Every edge pixel is within a few percent of its exact coverage.
    let mut worst: f64 = 0.0;
    for j in 15..86 {
        for i in 15..86 {
            let want = exact_cov(i, j, |u, v| {
                (u - 50.0).powi(2) + (v - 50.0).powi(2) <= 900.0
            });
            let got = x.pixmap().unwrap().pixel(i, j).unwrap().alpha() as f64 / 255.0;
            worst = worst.max((got - want).abs());
        }
    }
    // The edge is Skia's quadratics (four a quarter turn at r = 30: 0.0429 · √2 · 30 = 1.82
    // px, quartered twice to 0.114), flattened into chords: off the circle by about a tenth of
    // a pixel, which moves a pixel's coverage by at most that much.
    assert!(
        worst <= AA_TOL + 0.114,
        "worst pixel coverage error {worst}"
    );
}

#[test]
fn sweeps_past_two_pi_are_the_whole_circle() {
    let full = bytes(&disc(30.0, 0.0, TAU, false));
    assert_eq!(bytes(&disc(30.0, 0.0, 7.0, false)), full);
    assert_eq!(bytes(&disc(30.0, 0.0, 100.0, false)), full);
    // Chrome: arc(0, 2π, anticlockwise) is the whole circle too.
    assert_rel(
        area(&disc(30.0, 0.0, TAU, true)),
        PI * 900.0,
        ARC_AREA_TOL,
        "ccw full",
    );
    assert_rel(
        area(&disc(30.0, 0.0, -7.0, true)),
        PI * 900.0,
        ARC_AREA_TOL,
        "ccw past 2π",
    );
}

#[test]
fn half_circles_go_the_right_way() {
    // Angles run clockwise on screen (y down): 0..π is the lower half.
    let lower = disc(30.0, 0.0, PI, false);
    assert_rel(area(&lower), PI * 450.0, ARC_AREA_TOL, "half disc");
    assert_eq!(px(&lower, 50, 70), [0, 0, 0, 255]);
    assert_eq!(px(&lower, 50, 30), [0; 4]);
    let upper = disc(30.0, 0.0, PI, true);
    assert_eq!(px(&upper, 50, 30), [0, 0, 0, 255]);
    assert_eq!(px(&upper, 50, 70), [0; 4]);
    // A clockwise sweep from π to 0 goes the long way: π to 2π, the upper half.
    assert_eq!(bytes(&disc(30.0, PI, 0.0, false)), bytes(&upper));
    // Anticlockwise from 0 to π/2 is three quarters of the circle; fill closes it with the
    // chord, which adds the triangle (centre, start, end) of area r²/2.
    let three_quarters = PI * 900.0 * 0.75 + 450.0;
    assert_rel(
        area(&disc(30.0, 0.0, FRAC_PI_2, true)),
        three_quarters,
        ARC_AREA_TOL,
        "3/4",
    );
}

#[test]
fn ellipses_and_rotation() {
    let mut x = Context::with_size(100, 100);
    x.ellipse(50.0, 50.0, 40.0, 20.0, 0.0, 0.0, TAU, false);
    x.fill();
    assert_rel(area(&x), PI * 800.0, ARC_AREA_TOL, "ellipse");
    assert_eq!(px(&x, 85, 50), [0, 0, 0, 255]);
    assert_eq!(px(&x, 50, 75), [0; 4]);
    let mut y = Context::with_size(100, 100);
    y.ellipse(50.0, 50.0, 40.0, 20.0, FRAC_PI_2, 0.0, TAU, false);
    y.fill();
    assert_rel(area(&y), PI * 800.0, ARC_AREA_TOL, "rotated ellipse");
    assert_eq!(px(&y, 50, 85), [0, 0, 0, 255]);
    assert_eq!(px(&y, 75, 50), [0; 4]);
    // The start angle is measured from the rotated major axis.
    let mut z = Context::with_size(100, 100);
    z.ellipse(50.0, 50.0, 40.0, 20.0, FRAC_PI_2, 0.0, PI, false);
    z.fill();
    assert_rel(area(&z), PI * 400.0, ARC_AREA_TOL, "half rotated ellipse");
    assert_eq!(
        px(&z, 40, 50),
        [0, 0, 0, 255],
        "the left half, after a quarter turn"
    );
    assert_eq!(px(&z, 60, 50), [0; 4]);
}

#[test]
fn a_line_joins_the_current_point_to_the_arc() {
    let mut x = Context::with_size(100, 100);
    x.set_line_width(4.0);
    x.move_to(10.0, 10.0);
    x.arc(50.0, 50.0, 20.0, 0.0, FRAC_PI_2, false); // starts at (70, 50)
    x.stroke();
    assert_eq!(
        px(&x, 40, 30)[3],
        255,
        "on the joining line (10,10)-(70,50)"
    );
    // On an empty path the arc starts a new subpath: no line from anywhere.
    let mut y = Context::with_size(100, 100);
    y.set_line_width(4.0);
    y.arc(50.0, 50.0, 20.0, 0.0, FRAC_PI_2, false);
    y.stroke();
    assert_eq!(px(&y, 40, 30), [0; 4]);
    assert_eq!(px(&y, 70, 50)[3], 255, "the arc's start");
    assert_eq!(px(&y, 50, 70)[3], 255, "the arc's end");
}

#[test]
fn degenerate_arcs() {
    // A negative radius (the browser throws) leaves the path as it was.
    let mut x = Context::with_size(100, 100);
    x.arc(50.0, 50.0, -5.0, 0.0, TAU, false);
    x.ellipse(50.0, 50.0, 5.0, -5.0, 0.0, 0.0, TAU, false);
    x.fill();
    assert!(blank(&x));
    // A zero radius adds only the line to the centre.
    let mut y = Context::with_size(100, 100);
    y.set_line_width(2.0);
    y.move_to(10.0, 50.0);
    y.arc(90.0, 50.0, 0.0, 0.0, TAU, false);
    y.stroke();
    assert_eq!(px(&y, 50, 50)[3], 255);
    assert_eq!(px(&y, 50, 50), px(&y, 80, 49));
    // A flat ellipse is lines through its extreme points: stroked, a line 2*rx long.
    let mut z = Context::with_size(100, 100);
    z.set_line_width(2.0);
    z.ellipse(50.0, 50.0, 30.0, 0.0, 0.0, 0.0, TAU, false);
    z.stroke();
    assert_eq!(px(&z, 25, 50)[3], 255);
    assert_eq!(px(&z, 75, 49)[3], 255);
    assert_eq!(px(&z, 50, 45), [0; 4]);
}

#[test]
fn arcs_are_mapped_by_the_transform() {
    let mut x = Context::with_size(100, 100);
    x.scale(2.0, 1.0);
    x.arc(25.0, 50.0, 20.0, 0.0, TAU, false);
    x.set_transform(1.0, 0.0, 0.0, 1.0, 0.0, 0.0); // the path keeps its mapping
    x.fill();
    assert_rel(area(&x), PI * 40.0 * 20.0, ARC_AREA_TOL, "scaled circle");
    assert_eq!(px(&x, 88, 50), [0, 0, 0, 255]);
    assert_eq!(px(&x, 50, 72), [0; 4]);
    // A transform that cannot be inverted: the arc is ignored.
    let mut y = Context::with_size(100, 100);
    y.scale(0.0, 1.0);
    y.arc(25.0, 50.0, 20.0, 0.0, TAU, false);
    y.reset_transform();
    y.fill();
    assert!(blank(&y));
}
