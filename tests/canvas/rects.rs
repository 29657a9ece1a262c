//! `fillRect`, `clearRect`, `strokeRect`; fillRect against the general path; colours from
//! `R()` and every kind of CSS string; the `default` dweet's bars where they must be.

use crate::util::{area, assert_rel, blank, bytes, cov, px};
use dweet::{registry, Context, Runner, Settings, R, S};
use proptest::prelude::*;

#[test]
fn fill_styles_of_every_kind_give_exact_pixels() {
    // (style, premultiplied pixel): alpha is kept in 8 bits, premultiplied with rounding.
    let cases: [(&str, [u8; 4]); 9] = [
        ("rgb(10,20,30)", [10, 20, 30, 255]),
        ("rgba(255,0,0,.5)", [128, 0, 0, 128]),
        ("hsl(120,100%,50%)", [0, 255, 0, 255]),
        ("hsla(240,100%,50%,.5)", [0, 0, 128, 128]),
        ("#f80", [255, 136, 0, 255]),
        ("#ff8800", [255, 136, 0, 255]),
        ("#ff880080", [128, 68, 0, 128]),
        ("tomato", [255, 99, 71, 255]),
        ("TOMATO", [255, 99, 71, 255]),
    ];
    for (style, want) in cases {
        let mut x = Context::with_size(4, 4);
        x.set_fill_style(style);
        x.fill_rect(1.0, 1.0, 2.0, 2.0);
        assert_eq!(px(&x, 1, 1), want, "{style}");
        assert_eq!(px(&x, 2, 2), want, "{style}");
        assert_eq!(px(&x, 0, 0), [0; 4], "{style}");
        assert_eq!(px(&x, 3, 3), [0; 4], "{style}");
    }
    // R() truncates and the CSS parser clamps; R(r,g,b) is opaque.
    let mut x = Context::with_size(2, 1);
    x.set_fill_style(R(300.0, -5.0, 127.9, None));
    x.fill_rect(0.0, 0.0, 1.0, 1.0);
    x.set_fill_style(R(0.0, 0.0, 255.0, 0.5));
    x.fill_rect(1.0, 0.0, 1.0, 1.0);
    assert_eq!(px(&x, 0, 0), [255, 0, 127, 255]);
    assert_eq!(px(&x, 1, 0), [0, 0, 128, 128]);
}

#[test]
fn fractional_rects_cover_their_area() {
    let mut x = Context::with_size(16, 16);
    x.fill_rect(1.25, 2.5, 10.5, 7.75);
    assert_eq!(px(&x, 5, 5), [0, 0, 0, 255], "interior is exact");
    assert_eq!(px(&x, 0, 5), [0; 4]);
    assert_eq!(px(&x, 12, 5), [0; 4]);
    assert!(
        (cov(&x, 1, 5) - 0.75).abs() < 0.02,
        "left edge {}",
        cov(&x, 1, 5)
    );
    assert!(
        (cov(&x, 11, 5) - 0.75).abs() < 0.02,
        "right edge {}",
        cov(&x, 11, 5)
    );
    assert!(
        (cov(&x, 5, 2) - 0.5).abs() < 0.02,
        "top edge {}",
        cov(&x, 5, 2)
    );
    assert!(
        (cov(&x, 5, 10) - 0.25).abs() < 0.02,
        "bottom edge {}",
        cov(&x, 5, 10)
    );
    assert_rel(area(&x), 10.5 * 7.75, 0.005, "area");
}

#[test]
fn clear_rect_ignores_alpha_and_composite() {
    let mut x = Context::with_size(8, 8);
    x.set_fill_style("#fff");
    x.fill_rect(0.0, 0.0, 8.0, 8.0);
    x.set_global_alpha(0.25);
    x.set_global_composite_operation("lighter");
    x.clear_rect(2.0, 2.0, 3.0, 3.0);
    assert_eq!(px(&x, 2, 2), [0; 4]);
    assert_eq!(px(&x, 4, 4), [0; 4]);
    assert_eq!(px(&x, 5, 5), [255; 4]);
    assert_eq!(px(&x, 1, 3), [255; 4]);
    // Not antialiased, as in Chromium (its clear paint never sets anti-aliasing): each edge
    // rounds half up to a pixel boundary, and the pixels between are cleared whole. Checked
    // against Chromium 148 (`clearRect(6,0,.5,1)`, `(10.5,0,1,1)`, `(14.25,0,.5,1)`,
    // `(18.5,0,.5,1)`, `(2,2.5,1,1)`, 2026-12-18).
    x.clear_rect(6.0, 0.0, 0.5, 1.0);
    assert_eq!(
        px(&x, 6, 0),
        [0; 4],
        "6 to 6.5 rounds to 6 to 7: cleared whole"
    );
    x.clear_rect(6.5, 3.0, 0.5, 1.0);
    assert_eq!(px(&x, 6, 3), [255; 4], "6.5 to 7 rounds to 7 to 7: kept");
    x.clear_rect(0.25, 6.0, 0.5, 1.0);
    assert_eq!(px(&x, 0, 6), [0; 4], "centre 0.5 inside: cleared whole");
    x.clear_rect(6.5, 6.0, 1.0, 1.0);
    assert_eq!((px(&x, 6, 6), px(&x, 7, 6)), ([255; 4], [0; 4]));
}

#[test]
fn stroke_rect_straddles_the_edges() {
    let mut x = Context::with_size(40, 30);
    x.set_line_width(2.0);
    x.stroke_rect(10.0, 10.0, 20.0, 10.0);
    for (i, j) in [
        (9, 15),
        (10, 15),
        (29, 15),
        (30, 15),
        (15, 9),
        (15, 10),
        (9, 9),
        (30, 20),
    ] {
        assert_eq!(px(&x, i, j), [0, 0, 0, 255], "({i},{j}) on the line");
    }
    for (i, j) in [(8, 15), (11, 15), (15, 11), (15, 15), (8, 8), (31, 21)] {
        assert_eq!(px(&x, i, j), [0; 4], "({i},{j}) off the line");
    }
    assert_rel(area(&x), 22.0 * 12.0 - 18.0 * 8.0, 0.005, "ring area");
}

#[test]
fn stroke_rect_with_one_zero_side_is_a_capped_line() {
    let mut x = Context::with_size(40, 20);
    x.set_line_width(4.0);
    x.set_line_cap("square");
    x.stroke_rect(10.0, 10.0, 20.0, 0.0);
    assert_eq!(px(&x, 8, 10), [0, 0, 0, 255], "square cap before the start");
    assert_eq!(px(&x, 31, 9), [0, 0, 0, 255], "square cap past the end");
    assert_eq!(px(&x, 32, 10), [0; 4]);
    assert_rel(area(&x), 24.0 * 4.0, 0.005, "line area");
    let mut y = Context::with_size(40, 20);
    y.stroke_rect(10.0, 10.0, 0.0, 0.0);
    assert!(blank(&y), "both sides zero draws nothing");
}

#[test]
fn copy_fast_path_clears_outside() {
    let mut x = Context::with_size(8, 8);
    x.set_fill_style("red");
    x.fill_rect(0.0, 0.0, 8.0, 8.0);
    x.set_global_composite_operation("copy");
    x.set_fill_style("#00f");
    x.fill_rect(2.0, 2.0, 2.0, 2.0);
    assert_eq!(px(&x, 2, 2), [0, 0, 255, 255]);
    assert_eq!(px(&x, 0, 0), [0; 4]);
    assert_eq!(px(&x, 7, 7), [0; 4]);
}

/// `fill_rect` and the general path (tiny-skia's rasteriser and blend) from the same state;
/// returns (fill_rect's, general) canvases.
fn both(setup: impl Fn(&mut Context), rect: (f64, f64, f64, f64)) -> (Vec<u8>, Vec<u8>) {
    let (mut a, mut b) = (Context::with_size(48, 40), Context::with_size(48, 40));
    for c in [&mut a, &mut b] {
        // A background, so that source-over and copy differ from a plain write.
        c.set_fill_style("rgba(30,60,90,.5)");
        c.fill_rect_general(0.0, 0.0, 30.0, 40.0);
        setup(c);
    }
    a.fill_rect(rect.0, rect.1, rect.2, rect.3);
    b.fill_rect_general(rect.0, rect.1, rect.2, rect.3);
    (bytes(&a), bytes(&b))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    #[test]
    fn fill_rect_is_the_general_path_on_whole_opaque_rects_and_close_elsewhere(
        x0 in -20i32..60, y0 in -20i32..50, w in -40i32..40, h in -40i32..40,
        tx in -8i32..8, ty in -8i32..8, copy in any::<bool>(),
        style in prop::sample::select(vec!["#3a7", "white", "rgb(1,2,3)", "hsl(30,50%,50%)",
            "rgba(9,9,9,.5)", "#0000"]),
        alpha in prop::sample::select(vec![1.0, 0.5]),
        frac in prop::sample::select(vec![0.0, 0.5, 0.25]),
    ) {
        let setup = |c: &mut Context| {
            c.set_fill_style(style);
            c.translate(tx as f64, ty as f64);
            c.set_global_alpha(alpha);
            if copy {
                c.set_global_composite_operation("copy");
            }
        };
        let (fast, general) = both(setup, (x0 as f64 + frac, y0 as f64, w as f64, h as f64));
        // An opaque colour on whole pixels (the fast path, or the legacy blend's plain write)
        // and `copy` (tiny-skia's pipeline either way) are bit-identical. Translucent
        // source-over takes Skia's legacy blend, which truncates where tiny-skia rounds, and
        // fractional edges take Skia's 8-bit rect coverage: a few levels apart.
        let opaque = !style.contains('.') && style != "#0000" && alpha == 1.0;
        if copy || (opaque && frac == 0.0) {
            prop_assert!(fast == general);
        } else {
            let worst = fast.iter().zip(&general).map(|(p, q)| p.abs_diff(*q)).max().unwrap();
            prop_assert!(worst <= 3, "worst {}", worst);
        }
    }
}

#[test]
fn default_dweet_bars_are_where_they_must_be() {
    let mut r = Runner::new(registry::build("default", &Settings::new()).unwrap());
    for frame in [0u64, 90] {
        r.run_to(frame + 1, |_| {});
        let t = r.last_t();
        assert_eq!(t, dweet::clock::t_of(frame));
        let x = r.context();
        let mut painted = 0.0;
        for i in 0..9 {
            let x0 = 400.0 + i as f64 * 100.0 + S(t) * 300.0;
            let x1 = x0 + 50.0;
            painted += 50.0 * 200.0;
            // Fully covered columns: exact black, rows 400..600 exactly.
            for c in x0.ceil() as u32..x1.floor() as u32 {
                for row in [400, 500, 599] {
                    assert_eq!(
                        px(x, c, row),
                        [0, 0, 0, 255],
                        "frame {frame} bar {i} ({c},{row})"
                    );
                }
                assert_eq!(px(x, c, 399), [0; 4], "frame {frame} bar {i} above");
                assert_eq!(px(x, c, 600), [0; 4], "frame {frame} bar {i} below");
            }
            // Columns just outside are empty.
            assert_eq!(px(x, x0.floor() as u32 - 1, 500), [0; 4]);
            assert_eq!(px(x, x1.ceil() as u32, 500), [0; 4]);
            // Edge columns are partly covered, in proportion.
            if x0.fract() != 0.0 {
                let (l, r) = (x0.floor() as u32, x1.floor() as u32);
                let want_l = x0.ceil() - x0;
                let want_r = x1 - x1.floor();
                assert!(
                    (cov(x, l, 500) - want_l).abs() < 0.02,
                    "left edge {} vs {want_l}",
                    cov(x, l, 500)
                );
                assert!(
                    (cov(x, r, 500) - want_r).abs() < 0.02,
                    "right edge {} vs {want_r}",
                    cov(x, r, 500)
                );
            }
        }
        assert_rel(area(x), painted, 0.001, "total bar area");
        if frame == 0 {
            assert_eq!(px(x, 400, 400), [0, 0, 0, 255]);
            assert_eq!(
                px(x, 450, 400),
                [0; 4],
                "frame 0 is pixel-aligned: bar 0 is 400..450"
            );
        }
    }
}
