//! `beginPath`, `moveTo`, `lineTo` (as `moveTo` on an empty path), `closePath`, `rect`, `fill`
//! with both rules.

use crate::util::{area, assert_rel, blank, bytes, cov, exact_cov, px, AA_TOL};
use dweet::Context;
use dweet::FillRule;

#[test]
fn triangle_fill_covers_its_area() {
    let mut x = Context::with_size(128, 128);
    x.begin_path();
    x.move_to(0.0, 0.0);
    x.line_to(100.0, 0.0);
    x.line_to(0.0, 100.0);
    x.close_path();
    x.fill();
    assert_eq!(px(&x, 2, 2), [0, 0, 0, 255]);
    assert_eq!(px(&x, 97, 1), [0, 0, 0, 255]);
    assert_eq!(px(&x, 60, 60), [0; 4]);
    assert_eq!(px(&x, 100, 0), [0; 4]);
    // tiny-skia over-covers 45° edges by up to 1/8 px per pixel (see AA_TOL): 141 edge
    // pixels x ~0.125 is ~0.35% of 5000.
    assert_rel(area(&x), 5000.0, 0.005, "triangle");
    // Pixels cut by the hypotenuse are covered in proportion.
    let mut worst: f64 = 0.0;
    for j in 0..100u32 {
        for i in (99 - j).saturating_sub(1)..(101 - j) {
            let want = exact_cov(i, j, |u, v| u + v <= 100.0);
            worst = worst.max((cov(&x, i, j) - want).abs());
        }
    }
    assert!(worst <= AA_TOL, "worst edge pixel error {worst}");
}

#[test]
fn line_to_on_an_empty_path_is_a_move_to() {
    let draw = |first_is_move: bool| {
        let mut x = Context::with_size(16, 16);
        x.begin_path();
        if first_is_move {
            x.move_to(1.0, 1.0);
        } else {
            x.line_to(1.0, 1.0);
        }
        x.line_to(14.0, 1.0);
        x.line_to(14.0, 14.0);
        x.fill();
        bytes(&x)
    };
    let a = draw(true);
    assert_eq!(a, draw(false));
    assert!(a.iter().any(|&b| b != 0));
}

#[test]
fn begin_path_forgets_the_old_path() {
    let mut x = Context::with_size(16, 16);
    x.rect(0.0, 0.0, 4.0, 4.0);
    x.begin_path();
    x.rect(8.0, 8.0, 4.0, 4.0);
    x.fill();
    assert_eq!(px(&x, 1, 1), [0; 4]);
    assert_eq!(px(&x, 9, 9), [0, 0, 0, 255]);
    // Without beginPath, a second fill repaints both subpaths.
    let mut y = Context::with_size(16, 16);
    y.rect(0.0, 0.0, 4.0, 4.0);
    y.rect(8.0, 8.0, 4.0, 4.0);
    y.fill();
    assert_eq!(px(&y, 1, 1), [0, 0, 0, 255]);
    assert_eq!(px(&y, 9, 9), [0, 0, 0, 255]);
}

#[test]
fn close_path_returns_to_the_subpath_start() {
    let mut x = Context::with_size(32, 32);
    x.set_line_width(2.0);
    x.move_to(2.0, 2.0);
    x.line_to(20.0, 2.0);
    x.line_to(20.0, 20.0);
    x.close_path();
    // The next segment starts at (2,2), not at (20,20).
    x.line_to(2.0, 28.0);
    x.stroke();
    assert_eq!(px(&x, 1, 25), [0, 0, 0, 255]);
    assert_eq!(px(&x, 2, 25), [0, 0, 0, 255]);
    assert_eq!(px(&x, 8, 25), [0; 4], "no segment from (20,20)");
    // The closing segment itself is drawn: the diagonal (2,2)-(20,20).
    assert_eq!(px(&x, 11, 11)[3], 255);
}

#[test]
fn rect_is_exact_and_leaves_its_corner_as_current_point() {
    let mut x = Context::with_size(20, 20);
    x.rect(2.0, 3.0, 10.0, 5.0);
    x.fill();
    assert_rel(area(&x), 50.0, 1e-9, "rect area");
    assert_eq!(px(&x, 2, 3), [0, 0, 0, 255]);
    assert_eq!(px(&x, 11, 7), [0, 0, 0, 255]);
    assert_eq!(px(&x, 12, 7), [0; 4]);
    assert_eq!(px(&x, 2, 8), [0; 4]);
    // A lineTo after rect() starts from (x, y).
    let mut y = Context::with_size(20, 20);
    y.rect(2.0, 3.0, 0.0, 0.0);
    y.line_to(2.0, 18.0);
    y.set_line_width(2.0);
    y.stroke();
    assert_eq!(px(&y, 1, 10), [0, 0, 0, 255]);
    assert_eq!(px(&y, 2, 10), [0, 0, 0, 255]);
}

#[test]
fn fill_rules() {
    let draw = |rule| {
        let mut x = Context::with_size(20, 20);
        x.rect(0.0, 0.0, 20.0, 20.0);
        x.rect(5.0, 5.0, 10.0, 10.0); // same winding direction
        x.fill_with(rule);
        x
    };
    let nz = draw(FillRule::NonZero);
    let eo = draw(FillRule::EvenOdd);
    assert_eq!(px(&nz, 10, 10), [0, 0, 0, 255]);
    assert_eq!(px(&eo, 10, 10), [0; 4]);
    assert_eq!(px(&eo, 2, 2), [0, 0, 0, 255]);
    assert_rel(area(&eo), 300.0, 1e-9, "even-odd ring");
}

#[test]
fn empty_and_point_paths_draw_nothing() {
    let mut x = Context::with_size(8, 8);
    x.fill();
    x.stroke();
    x.move_to(3.0, 3.0);
    x.fill();
    x.stroke();
    x.close_path();
    x.fill();
    assert!(blank(&x));
}
