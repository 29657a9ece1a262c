//! Canvas text: metrics against Liberation Sans's own tables, state save/restore/reset, where
//! the ink lands, and the calls the browser ignores.

use super::util::{blank, bytes, px};
use dweet::Context;

/// A big-endian u16 at `o`.
fn u16_at(d: &[u8], o: usize) -> u16 {
    u16::from_be_bytes([d[o], d[o + 1]])
}

/// The offset of a table in a TrueType file.
fn table(d: &[u8], tag: &[u8; 4]) -> usize {
    let n = u16_at(d, 4) as usize;
    (0..n)
        .map(|i| 12 + 16 * i)
        .find(|&r| &d[r..r + 4] == tag)
        .map(|r| u32::from_be_bytes([d[r + 8], d[r + 9], d[r + 10], d[r + 11]]) as usize)
        .expect("table")
}

/// The advance of `c` in font units, read straight from `cmap` (format 4) and `hmtx`:
/// independent of the crate's font code.
fn advance(d: &[u8], c: char) -> u16 {
    let cmap = table(d, b"cmap");
    let sub = (0..u16_at(d, cmap + 2) as usize)
        .map(|i| cmap + 4 + 8 * i)
        .find(|&r| u16_at(d, r) == 3 && u16_at(d, r + 2) == 1)
        .map(|r| cmap + u32::from_be_bytes([d[r + 4], d[r + 5], d[r + 6], d[r + 7]]) as usize)
        .expect("a Windows BMP cmap");
    assert_eq!(u16_at(d, sub), 4);
    let segs = u16_at(d, sub + 6) as usize / 2;
    let (ends, starts) = (sub + 14, sub + 16 + 2 * segs);
    let (deltas, ranges) = (starts + 2 * segs, starts + 4 * segs);
    let c = c as u16;
    let i = (0..segs).find(|&i| u16_at(d, ends + 2 * i) >= c).unwrap();
    assert!(u16_at(d, starts + 2 * i) <= c, "{c} not mapped");
    let ro = u16_at(d, ranges + 2 * i) as usize;
    let glyph = if ro == 0 {
        c.wrapping_add(u16_at(d, deltas + 2 * i))
    } else {
        let at = ranges + 2 * i + ro + 2 * (c - u16_at(d, starts + 2 * i)) as usize;
        u16_at(d, at).wrapping_add(u16_at(d, deltas + 2 * i))
    };
    let hhea = table(d, b"hhea");
    let long = u16_at(d, hhea + 34);
    let hmtx = table(d, b"hmtx");
    u16_at(d, hmtx + 4 * glyph.min(long - 1) as usize)
}

#[test]
fn hello_in_40px_arial_is_liberation_sans_wide() {
    let font = include_bytes!("../../src/fonts/LiberationSans-Regular.ttf");
    let head = table(font, b"head");
    let upem = u16_at(font, head + 18) as f64;
    let units: u32 = "Hello".chars().map(|c| advance(font, c) as u32).sum();
    let want = units as f64 * 40.0 / upem;
    let mut x = Context::new();
    x.set_font("40px Arial");
    let m = x.measure_text("Hello");
    assert!((m.width - want).abs() < 1e-9, "{} against {want}", m.width);
    // And what Skia measures with Liberation Sans (@napi-rs/canvas, tests/harness/skia/text.mjs).
    assert_eq!(m.width, 91.15234375);
    // Helvetica and sans-serif are the same face; bold is wider; Courier is monospaced.
    x.set_font("40px Helvetica");
    assert_eq!(x.measure_text("Hello").width, m.width);
    x.set_font("bold 40px Arial");
    assert!(x.measure_text("Hello").width > m.width + 5.0);
    x.set_font("40px Courier");
    assert_eq!(x.measure_text("iiii").width, x.measure_text("MMMM").width);
}

#[test]
fn font_state_is_saved_restored_and_reset() {
    let mut x = Context::new();
    assert_eq!(x.font(), "10px sans-serif");
    x.set_font("bold 40px Arial");
    x.set_text_align("center");
    x.set_text_baseline("top");
    x.save();
    x.set_font("12px serif");
    x.set_text_align("right");
    x.set_text_baseline("bottom");
    x.set_font("not a font"); // ignored
    assert_eq!(x.font(), "12px serif");
    x.restore();
    assert_eq!(
        (x.font(), x.text_align(), x.text_baseline()),
        ("bold 40px Arial".to_string(), "center", "top")
    );
    x.set_canvas_width(1920.0);
    assert_eq!(
        (x.font(), x.text_align(), x.text_baseline()),
        ("10px sans-serif".to_string(), "start", "alphabetic")
    );
}

/// The box of pixels with any ink, as (left, top, right, bottom) inclusive.
fn ink_box(x: &Context) -> Option<(u32, u32, u32, u32)> {
    let p = x.pixmap()?;
    let mut b: Option<(u32, u32, u32, u32)> = None;
    for j in 0..p.height() {
        for i in 0..p.width() {
            if p.pixel(i, j).unwrap().alpha() > 0 {
                b = Some(match b {
                    None => (i, j, i, j),
                    Some((l, t, r, bt)) => (l.min(i), t.min(j), r.max(i), bt.max(j)),
                });
            }
        }
    }
    b
}

#[test]
fn ink_lands_inside_the_measured_box() {
    for (font, align, baseline) in [
        ("40px Arial", "start", "alphabetic"),
        ("bold 60px Arial", "center", "middle"),
        ("36px Times", "right", "top"),
        ("italic 30px Courier", "end", "bottom"),
        ("150px Arial", "left", "hanging"),
    ] {
        let mut x = Context::with_size(800, 500);
        x.set_font(font);
        x.set_text_align(align);
        x.set_text_baseline(baseline);
        let (ax, ay) = (400.0, 250.0);
        let m = x.measure_text("Hgjy");
        x.fill_text("Hgjy", ax, ay, None);
        let (l, t, r, b) = ink_box(&x).expect("ink");
        let what = format!("{font} {align} {baseline}");
        // The measured box rounds ink out to whole pixels (ascent and descent to nearest).
        assert!(
            l as f64 >= ax - m.actual_bounding_box_left - 1.0,
            "{what}: left {l}"
        );
        assert!(
            r as f64 <= ax + m.actual_bounding_box_right + 1.0,
            "{what}: right {r}"
        );
        assert!(
            t as f64 >= ay - m.actual_bounding_box_ascent - 1.0,
            "{what}: top {t}"
        );
        assert!(
            b as f64 <= ay + m.actual_bounding_box_descent + 1.0,
            "{what}: bottom {b}"
        );
        // And fills it: the ink reaches within 2 px of each side.
        assert!(
            l as f64 <= ax - m.actual_bounding_box_left + 2.0,
            "{what}: left {l}"
        );
        assert!(
            r as f64 >= ax + m.actual_bounding_box_right - 2.0,
            "{what}: right {r}"
        );
        assert!(
            t as f64 <= ay - m.actual_bounding_box_ascent + 2.0,
            "{what}: top {t}"
        );
        assert!(
            b as f64 >= ay + m.actual_bounding_box_descent - 2.0,
            "{what}: bottom {b}"
        );
    }
}

#[test]
fn align_and_baseline_move_the_ink() {
    let draw = |align: &str, baseline: &str| {
        let mut x = Context::with_size(400, 200);
        x.set_font("40px Arial");
        x.set_text_align(align);
        x.set_text_baseline(baseline);
        x.fill_text("Hello", 200.0, 100.0, None);
        ink_box(&x).unwrap()
    };
    let w = 91.15234375;
    let start = draw("start", "alphabetic");
    let center = draw("center", "alphabetic");
    let right = draw("right", "alphabetic");
    assert_eq!(draw("left", "alphabetic"), start);
    assert_eq!(draw("end", "alphabetic"), right);
    // Glyph origins snap to quarter pixels, so a shift of w/2 moves the ink by 45.5 or 45.75.
    let shift = start.0 as f64 - center.0 as f64;
    assert!((shift - w / 2.0).abs() <= 1.0, "center shifts {shift}");
    let shift = start.0 as f64 - right.0 as f64;
    assert!((shift - w).abs() <= 1.0, "right shifts {shift}");
    // 'H' top at 27.5 px above the baseline; `top` puts the em top (31.03 px up) at y.
    assert!(
        (start.1 as i64 - 72).abs() <= 1,
        "alphabetic top {}",
        start.1
    );
    let top = draw("start", "top");
    assert_eq!(
        top.1 as i64 - start.1 as i64,
        31,
        "top moves down by the em ascent"
    );
    let bottom = draw("start", "bottom");
    assert_eq!(
        start.1 as i64 - bottom.1 as i64,
        9,
        "bottom moves up by the em descent"
    );
}

#[test]
fn transform_style_and_alpha_apply() {
    let mut a = Context::with_size(300, 150);
    a.set_font("30px Arial");
    a.translate(100.0, 20.0);
    a.fill_text("Tx", 10.0, 50.0, None);
    let mut b = Context::with_size(300, 150);
    b.set_font("30px Arial");
    b.fill_text("Tx", 110.0, 70.0, None);
    assert_eq!(
        bytes(&a),
        bytes(&b),
        "a whole-pixel translation is the same drawing"
    );
    let mut s = Context::with_size(300, 150);
    s.set_font("30px Arial");
    s.scale(2.0, 2.0);
    s.fill_text("Tx", 10.0, 50.0, None);
    let (l1, t1, r1, b1) = ink_box(&b).unwrap();
    let (l2, t2, r2, b2) = ink_box(&s).unwrap();
    let (w1, w2) = ((r1 - l1) as f64, (r2 - l2) as f64);
    let (h1, h2) = ((b1 - t1) as f64, (b2 - t2) as f64);
    assert!((w2 / w1 - 2.0).abs() < 0.1 && (h2 / h1 - 2.0).abs() < 0.1);
    let mut c = Context::with_size(200, 100);
    c.set_font("bold 80px Arial");
    c.set_fill_style("#ff0000");
    c.set_global_alpha(0.5);
    c.fill_text("I", 20.0, 80.0, None);
    // The middle of the I's stem: full coverage, red at half alpha.
    let p = px(&c, 31, 50);
    assert!(
        p[3] >= 126 && p[3] <= 129 && p[0] == p[3] && p[1] == 0 && p[2] == 0,
        "{p:?}"
    );
}

#[test]
fn stroke_text_outlines_the_glyphs() {
    let mut f = Context::with_size(200, 200);
    f.set_font("160px Arial");
    f.fill_text("I", 20.0, 160.0, None);
    let mut s = Context::with_size(200, 200);
    s.set_font("160px Arial");
    s.set_line_width(4.0);
    s.set_stroke_style("#0000ff");
    s.stroke_text("I", 20.0, 160.0, None);
    // The stem's middle is inside the fill and left empty by the stroke; its left edge is the
    // other way round only in being blue.
    let (l, _, r, _) = ink_box(&f).unwrap();
    let mid = (l + r) / 2;
    assert_eq!(px(&f, mid, 100)[3], 255);
    assert_eq!(px(&s, mid, 100)[3], 0);
    let edge = px(&s, l + 1, 100);
    assert!(
        edge[3] > 200 && edge[2] == edge[3] && edge[0] == 0,
        "{edge:?}"
    );
}

#[test]
fn non_finite_and_non_positive_max_width_draw_nothing() {
    let mut x = Context::with_size(200, 100);
    x.set_font("40px Arial");
    x.fill_text("Hi", f64::NAN, 50.0, None);
    x.fill_text("Hi", 10.0, f64::INFINITY, None);
    x.stroke_text("Hi", f64::NEG_INFINITY, 50.0, None);
    x.fill_text("Hi", 10.0, 50.0, Some(f64::NAN));
    x.fill_text("Hi", 10.0, 50.0, Some(f64::INFINITY));
    x.fill_text("Hi", 10.0, 50.0, Some(0.0));
    x.stroke_text("Hi", 10.0, 50.0, Some(-5.0));
    x.fill_text("", 10.0, 50.0, None);
    x.set_font("0px Arial");
    x.fill_text("Hi", 10.0, 50.0, None);
    assert!(blank(&x));
}

#[test]
fn max_width_condenses_horizontally() {
    let mut x = Context::with_size(400, 100);
    x.set_font("40px Arial");
    let w = x.measure_text("Condensed").width;
    x.fill_text("Condensed", 10.0, 60.0, Some(w / 2.0));
    let (l, t, r, _) = ink_box(&x).unwrap();
    let mut y = Context::with_size(400, 100);
    y.set_font("40px Arial");
    y.fill_text("Condensed", 10.0, 60.0, Some(w + 1.0)); // wide enough: as without
    let (l2, t2, r2, _) = ink_box(&y).unwrap();
    let (half, full) = ((r - l) as f64, (r2 - l2) as f64);
    assert!((half / full - 0.5).abs() < 0.03, "{half} against {full}");
    assert_eq!(t, t2, "heights are kept");
}

#[test]
fn fallback_font_draws_what_liberation_lacks() {
    // U+2603 SNOWMAN is not in Liberation Sans; DejaVu Sans draws it (35.86 px wide at 40 px,
    // as Skia measures it here). U+4E2D is in neither: the missing-glyph box, 30 px.
    let mut x = Context::with_size(200, 100);
    x.set_font("40px Arial");
    assert_eq!(x.measure_text("\u{2603}").width, 1836.0 * 40.0 / 2048.0);
    assert_eq!(x.measure_text("\u{4e2d}").width, 30.0);
    x.fill_text("\u{2603}", 10.0, 70.0, None);
    let snowman = bytes(&x);
    let mut y = Context::with_size(200, 100);
    y.set_font("40px Arial");
    y.fill_text("\u{4e2d}", 10.0, 70.0, None);
    assert!(!blank(&x) && !blank(&y));
    assert_ne!(
        snowman,
        bytes(&y),
        "the snowman is not the missing-glyph box"
    );
}

#[test]
fn copy_composite_clears_outside_the_text() {
    let mut x = Context::with_size(200, 100);
    x.fill_rect(0.0, 0.0, 200.0, 100.0);
    x.set_global_composite_operation("copy");
    x.set_font("40px Arial");
    x.set_fill_style("#00ff00");
    x.fill_text("I", 50.0, 70.0, None);
    assert_eq!(px(&x, 5, 5), [0, 0, 0, 0], "outside the glyph: cleared");
    let (l, _, r, _) = ink_box(&x).unwrap();
    assert_eq!(px(&x, (l + r) / 2, 50), [0, 255, 0, 255]);
}

#[test]
fn extreme_sizes_and_positions_do_not_panic() {
    let mut x = Context::with_size(64, 48);
    for font in ["1e30px Arial", "1e300px Arial", "1e-30px Arial", "3e38px a"] {
        x.set_font(font);
        for (px_, py) in [(0.0, 40.0), (1e300, 0.0), (-1e30, 1e30), (3e38, -3e38)] {
            x.fill_text("Wq\u{2603}", px_, py, None);
            x.stroke_text("Wq", px_, py, Some(1e-300));
            let m = x.measure_text("Wq");
            assert!(m.width >= 0.0);
        }
    }
    x.set_font("10px Arial");
    x.rotate(1.0);
    x.scale(1e20, 1e-20);
    x.fill_text(&"long ".repeat(2000), 0.0, 0.0, None);
    let p = x.pixmap().unwrap();
    assert!(p.pixels().iter().all(|c| c.red() <= c.alpha()));
}

/// Text that runs past the right edge draws exactly what the part of it that shows draws:
/// the glyphs left out past the edge (and the loop's early end) never cut a glyph that
/// reaches back onto the canvas, in slanted, emboldened, overhanging and condensed text.
#[test]
fn long_text_draws_as_its_visible_part() {
    let unit = "Wj_f\u{2713} A";
    let long = unit.repeat(400);
    for font in [
        "30px serif",
        "italic bold 40px monospace",
        "italic 50px Arial",
        "bold 24px Arial",
    ] {
        for k in 0..12 {
            let dx = -7.3 + 5.9 * k as f64;
            let draw = |text: &str, max_width: Option<f64>| {
                let mut x = Context::with_size(120, 60);
                x.set_font(font);
                x.set_line_width(9.0);
                x.fill_text(text, dx, 45.0, max_width);
                x.stroke_text(text, dx, 45.0, max_width);
                bytes(&x)
            };
            // 30 characters reach well past 120 px at every size here.
            let shown: String = long.chars().take(30).collect();
            assert_eq!(draw(&long, None), draw(&shown, None), "{font} at {dx}");
            // Condensed by maxWidth, the whole text shows: it must still draw every glyph.
            let whole = draw(&long, Some(110.0));
            assert_ne!(whole, draw("", None), "{font} condensed drew nothing");
        }
    }
}
