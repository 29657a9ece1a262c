//! `save`/`restore`, `translate`, `rotate`, `scale`, `transform`, `setTransform`,
//! `resetTransform`, applied to rects, paths (mapped when points are added) and `clearRect`.

use crate::util::{area, assert_rel, blank, px};
use dweet::Context;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

const BLACK: [u8; 4] = [0, 0, 0, 255];

#[test]
fn translate_and_scale_rects_exactly() {
    let mut x = Context::with_size(40, 40);
    x.translate(10.0, 5.0);
    x.fill_rect(0.0, 0.0, 4.0, 4.0);
    assert_eq!(px(&x, 10, 5), BLACK);
    assert_eq!(px(&x, 13, 8), BLACK);
    assert_eq!(px(&x, 14, 8), [0; 4]);
    assert_eq!(px(&x, 9, 5), [0; 4]);
    x.scale(2.0, 3.0);
    x.fill_rect(5.0, 5.0, 2.0, 2.0); // device (20..24, 20..26)
    assert_eq!(px(&x, 20, 20), BLACK);
    assert_eq!(px(&x, 23, 25), BLACK);
    assert_eq!(px(&x, 24, 25), [0; 4]);
    assert_eq!(px(&x, 23, 26), [0; 4]);
    assert_rel(area(&x), 16.0 + 24.0, 1e-9, "two rects");
}

#[test]
fn rotate_turns_clockwise_on_screen() {
    let mut x = Context::with_size(40, 40);
    x.translate(20.0, 10.0);
    x.rotate(FRAC_PI_2);
    x.fill_rect(0.0, 0.0, 10.0, 2.0); // device x 18..20, y 10..20
    assert_eq!(px(&x, 18, 12), BLACK);
    assert_eq!(px(&x, 19, 19), BLACK);
    assert_eq!(px(&x, 20, 12), [0; 4]);
    assert_eq!(px(&x, 17, 12), [0; 4]);
    assert_eq!(px(&x, 18, 20), [0; 4]);
    assert_rel(area(&x), 20.0, 1e-3, "rotated rect");
    // A 45° square covers its area, with anti-aliased edges.
    let mut y = Context::with_size(40, 40);
    y.translate(20.0, 20.0);
    y.rotate(FRAC_PI_4);
    y.fill_rect(-10.0, -10.0, 20.0, 20.0);
    assert_rel(area(&y), 400.0, 0.005, "diamond");
    assert_eq!(px(&y, 20, 20), BLACK);
    assert_eq!(px(&y, 20, 7), BLACK, "the top corner is at y = 20 - 14.14");
    assert_eq!(px(&y, 20, 4), [0; 4]);
    assert_eq!(px(&y, 8, 8), [0; 4], "the old corner is outside");
}

#[test]
fn set_transform_replaces_and_transform_multiplies() {
    let mut x = Context::with_size(40, 40);
    x.translate(100.0, 100.0);
    x.set_transform(1.0, 0.0, 0.0, 1.0, 2.0, 3.0);
    x.fill_rect(0.0, 0.0, 1.0, 1.0);
    assert_eq!(px(&x, 2, 3), BLACK);
    x.transform(2.0, 0.0, 0.0, 2.0, 5.0, 5.0); // device = (2p + 5) + (2, 3)
    x.fill_rect(0.0, 0.0, 1.0, 1.0);
    assert_eq!(px(&x, 7, 8), BLACK);
    assert_eq!(px(&x, 8, 9), BLACK);
    assert_eq!(px(&x, 9, 8), [0; 4]);
    assert_eq!(px(&x, 7, 10), [0; 4]);
    x.reset_transform();
    x.fill_rect(30.0, 30.0, 1.0, 1.0);
    assert_eq!(px(&x, 30, 30), BLACK);
    // A skew: setTransform(1, 0, 1, 1, 0, 0) maps (x, y) to (x + y, y).
    let mut y = Context::with_size(40, 40);
    y.set_transform(1.0, 0.0, 1.0, 1.0, 0.0, 0.0);
    y.fill_rect(0.0, 10.0, 5.0, 10.0);
    assert_rel(area(&y), 50.0, 0.005, "a sheared rect keeps its area");
    assert_eq!(px(&y, 17, 15), BLACK, "row 15 spans x 15.5..20.5");
    assert_eq!(px(&y, 12, 15), [0; 4]);
}

#[test]
fn save_and_restore_the_whole_state() {
    let mut x = Context::with_size(20, 20);
    x.set_fill_style("red");
    x.translate(5.0, 5.0);
    x.set_global_alpha(0.5);
    x.set_line_width(3.0);
    x.save();
    x.set_fill_style("#00f");
    x.rotate(1.0);
    x.set_global_alpha(1.0);
    x.set_line_width(7.0);
    x.set_global_composite_operation("xor");
    x.set_image_smoothing_enabled(false);
    x.restore();
    assert_eq!(x.state().line_width, 3.0);
    assert!(x.image_smoothing_enabled());
    x.fill_rect(0.0, 0.0, 1.0, 1.0);
    assert_eq!(px(&x, 5, 5), [128, 0, 0, 128]);
    // Unbalanced restores do nothing.
    x.restore();
    x.restore();
    assert_eq!(x.state().global_alpha, 0.5);
    // The path is not part of the state.
    let mut y = Context::with_size(20, 20);
    y.save();
    y.rect(0.0, 0.0, 4.0, 4.0);
    y.restore();
    y.fill();
    assert_eq!(px(&y, 1, 1), BLACK);
}

#[test]
fn path_points_keep_the_transform_they_were_added_under() {
    let mut x = Context::with_size(40, 40);
    x.translate(10.0, 10.0);
    x.move_to(0.0, 0.0);
    x.line_to(10.0, 0.0);
    x.reset_transform();
    x.line_to(20.0, 20.0);
    x.line_to(10.0, 20.0);
    x.translate(100.0, 100.0); // changes nothing already added, nor the fill
    x.fill();
    // The quadrilateral (10,10) (20,10) (20,20) (10,20): a 10x10 square.
    assert_rel(area(&x), 100.0, 1e-9, "square");
    assert_eq!(px(&x, 10, 10), BLACK);
    assert_eq!(px(&x, 19, 19), BLACK);
    assert_eq!(px(&x, 20, 19), [0; 4]);
}

#[test]
fn clear_rect_under_a_rotation() {
    let mut x = Context::with_size(40, 40);
    x.fill_rect(0.0, 0.0, 40.0, 40.0);
    // Pixel (20, 20)'s centre is the origin; clear a square of half side 5 turned 45°.
    x.translate(20.5, 20.5);
    x.rotate(FRAC_PI_4);
    x.clear_rect(-5.0, -5.0, 10.0, 10.0);
    assert_eq!(px(&x, 20, 20), [0; 4]);
    assert_eq!(
        px(&x, 26, 20),
        [0; 4],
        "offset (6, 0) is inside the diamond"
    );
    assert_eq!(px(&x, 20, 14), [0; 4], "offset (0, -6) is inside too");
    assert_eq!(
        px(&x, 25, 25),
        BLACK,
        "offset (5, 5) is 7.07 along the diagonal: outside"
    );
    assert_eq!(px(&x, 15, 15), BLACK);
    // clearRect is not antialiased (as in Chromium): the pixels whose centres lie inside the
    // diamond |dx| + |dy| < 5√2 ≈ 7.07 are cleared whole, the lattice points with
    // |i| + |j| ≤ 7: 2·7² + 2·7 + 1 = 113 (Chromium 148 clears 113 here, 2026-12-18).
    assert_eq!(1600.0 - area(&x), 113.0, "cleared area");
    assert!(x
        .pixmap()
        .unwrap()
        .pixels()
        .iter()
        .all(|p| p.alpha() == 0 || p.alpha() == 255));
}

#[test]
fn singular_transforms_draw_nothing() {
    let mut x = Context::with_size(20, 20);
    x.scale(0.0, 1.0);
    x.fill_rect(0.0, 0.0, 10.0, 10.0);
    x.stroke_rect(0.0, 0.0, 10.0, 10.0);
    x.draw_image(1.0, 1.0);
    assert!(blank(&x));
    x.set_transform(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);
    x.fill_rect(0.0, 0.0, 1.0, 1.0);
    assert!(!blank(&x));
}
