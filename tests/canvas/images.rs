//! `getImageData`/`putImageData` (straight RGBA, premultiplied round trips, `long` arguments),
//! the direct pixel buffer, and `drawImage` of the canvas onto itself in its three forms.

use crate::util::{area, assert_rel, blank, bytes, px};
use dweet::Context;
use dweet::ImageData;

#[test]
fn get_image_data_is_straight_rgba() {
    let mut x = Context::with_size(4, 4);
    x.set_fill_style("rgba(255,0,0,.5)");
    x.fill_rect(0.0, 0.0, 2.0, 2.0);
    assert_eq!(px(&x, 0, 0), [128, 0, 0, 128], "stored premultiplied");
    let d = x.get_image_data(0.0, 0.0, 4.0, 4.0).unwrap();
    assert_eq!((d.width, d.height, d.data.len()), (4, 4, 64));
    assert_eq!(&d.data[0..4], &[255, 0, 0, 128], "read straight");
    assert_eq!(&d.data[8..12], &[0, 0, 0, 0]);
    // Outside the canvas is transparent black; a negative size extends left and up.
    let d = x.get_image_data(2.0, 2.0, -3.0, -3.0).unwrap();
    assert_eq!((d.width, d.height), (3, 3));
    assert_eq!(&d.data[0..4], &[0; 4], "(-1,-1) is outside");
    assert_eq!(&d.data[16..20], &[255, 0, 0, 128], "(0,0)");
    // A size that converts to 0 is where the browser throws.
    assert!(x.get_image_data(0.0, 0.0, 0.0, 4.0).is_none());
    assert!(
        x.get_image_data(0.0, 0.0, 0.9, 4.0).is_none(),
        "0.9 truncates to 0"
    );
    assert!(x.get_image_data(0.0, 0.0, f64::NAN, 4.0).is_none());
}

#[test]
fn put_image_data_replaces_without_blending() {
    let mut x = Context::with_size(4, 4);
    x.fill_rect(0.0, 0.0, 4.0, 4.0);
    x.translate(1.0, 1.0);
    x.set_global_alpha(0.1);
    x.set_global_composite_operation("lighter");
    let img = ImageData {
        width: 2,
        height: 1,
        data: vec![0, 0, 0, 0, 255, 255, 0, 128],
    };
    x.put_image_data(&img, 1.0, 2.0);
    assert_eq!(
        px(&x, 1, 2),
        [0; 4],
        "a transparent pixel is written, not blended"
    );
    assert_eq!(
        px(&x, 2, 2),
        [128, 128, 0, 128],
        "premultiplied on the way in"
    );
    assert_eq!(px(&x, 0, 2), [0, 0, 0, 255], "no transform");
    // Pixels off the canvas are dropped; a malformed buffer is ignored.
    x.put_image_data(&img, 3.0, 3.0);
    assert_eq!(px(&x, 3, 3), [0; 4]);
    let bad = ImageData {
        width: 5,
        height: 5,
        data: vec![0; 3],
    };
    let before = bytes(&x);
    x.put_image_data(&bad, 0.0, 0.0);
    assert_eq!(bytes(&x), before);
}

#[test]
fn put_image_data_arguments_are_longs() {
    let img = ImageData {
        width: 1,
        height: 1,
        data: vec![255, 255, 255, 255],
    };
    for (dx, at) in [
        (f64::NAN, 0),
        (f64::INFINITY, 0),
        (2.9, 2),
        (-0.5, 0),
        (4294967298.0, 2),
    ] {
        let mut x = Context::with_size(4, 1);
        x.put_image_data(&img, dx, 0.0);
        assert_eq!(px(&x, at, 0), [255; 4], "dx = {dx} writes at {at}");
        assert_rel(area(&x), 1.0, 1e-9, "one pixel");
    }
}

#[test]
fn premultiplied_round_trips() {
    // Every valid premultiplied pixel, written through the direct pixel buffer.
    let mut x = Context::with_size(256, 256);
    {
        let p = x.pixels_mut();
        for a in 0..256usize {
            for c in 0..256usize {
                let v = c.min(a) as u8;
                p[a * 256 + c] =
                    tiny_skia::PremultipliedColorU8::from_rgba(v, v / 2, 0, a as u8).unwrap();
            }
        }
    }
    let before = bytes(&x);
    // get then put gives back the same premultiplied pixels.
    let d = x.get_image_data(0.0, 0.0, 256.0, 256.0).unwrap();
    x.clear_rect(0.0, 0.0, 256.0, 256.0);
    assert!(blank(&x));
    x.put_image_data(&d, 0.0, 0.0);
    assert_eq!(bytes(&x), before);
    // put then get loses precision at low alpha, as the browser does.
    let mut y = Context::with_size(1, 1);
    y.put_image_data(
        &ImageData {
            width: 1,
            height: 1,
            data: vec![100, 50, 25, 3],
        },
        0.0,
        0.0,
    );
    let back = y.get_image_data(0.0, 0.0, 1.0, 1.0).unwrap().data;
    // premultiplied round(100*3/255) = 1 -> straight round(1*255/3) = 85.
    assert_eq!(back, vec![85, 85, 0, 3]);
}

/// A 40x20 canvas with distinct columns: red ramp in x, green ramp in y, opaque.
fn ramp() -> Context {
    let mut x = Context::with_size(40, 20);
    for i in 0..40 {
        for j in 0..20 {
            x.set_fill_style(format!("rgb({},{},0)", i * 6, j * 12).as_str());
            x.fill_rect(i as f64, j as f64, 1.0, 1.0);
        }
    }
    x
}

#[test]
fn draw_image_reads_a_snapshot() {
    let mut x = ramp();
    let before = x.clone();
    x.draw_image(5.0, 0.0); // overlaps itself
    for j in 0..20 {
        for i in 5..40 {
            assert_eq!(px(&x, i, j), px(&before, i - 5, j), "({i},{j})");
        }
        for i in 0..5 {
            assert_eq!(px(&x, i, j), px(&before, i, j));
        }
    }
}

#[test]
fn draw_image_scaled_nearest_and_bilinear() {
    let mut x = ramp();
    let before = x.clone();
    x.set_image_smoothing_enabled(false);
    x.draw_image_scaled(0.0, 0.0, 80.0, 40.0); // 2x: each pixel becomes a 2x2 block
    for (i, j) in [(0, 0), (1, 1), (7, 3), (39, 19)] {
        assert_eq!(px(&x, i, j), px(&before, i / 2, j / 2));
    }
    let mut y = ramp();
    y.draw_image_scaled(0.0, 0.0, 80.0, 40.0);
    // Bilinear: device pixel 2i+1's centre samples source x = i + 0.75, between i and i+1.
    let (a, b) = (px(&before, 5, 3)[0] as f64, px(&before, 6, 3)[0] as f64);
    let got = px(&y, 11, 6)[0] as f64;
    // Sample (5.75, 3.25): x weight 0.25 toward column 6; y: rows 2/3 share red.
    let want = a + 0.25 * (b - a);
    assert!((got - want).abs() <= 1.0, "{got} vs {want}");
    assert_ne!(px(&x, 11, 6), px(&y, 11, 6), "smoothing changes the pixels");
}

#[test]
fn draw_image_sub_rects_and_clipping() {
    let before = ramp();
    let mut x = ramp();
    x.draw_image_sub(10.0, 5.0, 4.0, 4.0, 30.0, 10.0, 4.0, 4.0);
    assert_eq!(px(&x, 30, 10), px(&before, 10, 5));
    assert_eq!(px(&x, 33, 13), px(&before, 13, 8));
    assert_eq!(px(&x, 34, 13), px(&before, 34, 13));
    // Half the source is left of the canvas: the left half of the destination is dropped.
    let mut y = Context::with_size(40, 20);
    y.set_fill_style("#00f");
    y.fill_rect(0.0, 0.0, 10.0, 10.0);
    y.draw_image_sub(-10.0, 0.0, 20.0, 10.0, 20.0, 10.0, 20.0, 10.0);
    assert_eq!(px(&y, 25, 15), [0; 4], "from the clipped-away part");
    assert_eq!(px(&y, 30, 10), [0, 0, 255, 255]);
    assert_eq!(px(&y, 39, 19), [0, 0, 255, 255]);
    assert_rel(area(&y), 200.0, 1e-9, "original + copy");
    // Negative sizes normalise (no mirroring).
    let mut z = ramp();
    z.draw_image_sub(14.0, 9.0, -4.0, -4.0, 34.0, 14.0, -4.0, -4.0);
    assert_eq!(bytes(&z), bytes(&x));
    // A zero-size source, or a source off the canvas, draws nothing.
    let mut w = ramp();
    w.draw_image_sub(0.0, 0.0, 0.0, 4.0, 0.0, 0.0, 10.0, 10.0);
    w.draw_image_sub(50.0, 0.0, 4.0, 4.0, 0.0, 0.0, 10.0, 10.0);
    w.draw_image_sub(0.0, 0.0, 4.0, 4.0, 0.0, 0.0, 0.0, 10.0);
    assert_eq!(bytes(&w), bytes(&before));
}

#[test]
fn sampling_stays_inside_the_source_rect() {
    let mut x = Context::with_size(64, 64);
    x.set_fill_style("red");
    x.fill_rect(0.0, 0.0, 4.0, 4.0);
    x.set_fill_style("#00f");
    x.fill_rect(4.0, 0.0, 4.0, 4.0);
    x.draw_image_sub(0.0, 0.0, 4.0, 4.0, 10.0, 10.0, 40.0, 40.0); // 10x, bilinear
    for (i, j) in [(10, 10), (49, 49), (49, 10), (30, 30)] {
        assert_eq!(
            px(&x, i, j),
            [255, 0, 0, 255],
            "({i},{j}): no blue bleeds in"
        );
    }
}

#[test]
fn draw_image_alpha_composite_and_transform() {
    let mut x = Context::with_size(40, 40);
    x.set_fill_style("#fff");
    x.fill_rect(0.0, 0.0, 10.0, 10.0);
    x.set_global_alpha(0.5);
    x.draw_image(20.0, 0.0);
    assert_eq!(px(&x, 25, 5), [128, 128, 128, 128]);
    // destination-in with an image keeps the canvas only where the image is opaque.
    let mut y = Context::with_size(40, 40);
    y.fill_rect(0.0, 0.0, 40.0, 40.0);
    y.clear_rect(20.0, 0.0, 20.0, 40.0);
    y.set_global_composite_operation("destination-in");
    y.draw_image(10.0, 0.0); // the opaque half lands on 10..30
    assert_eq!(px(&y, 5, 5), [0; 4], "outside the image: cleared");
    assert_eq!(
        px(&y, 15, 5),
        [0, 0, 0, 255],
        "opaque canvas under opaque image"
    );
    assert_eq!(px(&y, 25, 5), [0; 4], "no canvas there");
    // Under a rotation the edges are anti-aliased and the area kept.
    let mut z = Context::with_size(60, 60);
    z.fill_rect(0.0, 0.0, 10.0, 10.0);
    z.translate(40.0, 40.0);
    z.rotate(0.5);
    z.draw_image_sub(0.0, 0.0, 10.0, 10.0, -5.0, -5.0, 10.0, 10.0);
    assert_rel(area(&z), 200.0, 0.01, "two squares");
    assert_eq!(px(&z, 40, 40), [0, 0, 0, 255]);
    // Axis-aligned at fractional offsets: no anti-aliasing, pixel centres decide.
    let mut w = Context::with_size(40, 40);
    w.fill_rect(0.0, 0.0, 10.0, 10.0);
    w.set_image_smoothing_enabled(false);
    w.draw_image_sub(0.0, 0.0, 10.0, 10.0, 20.4, 20.6, 10.0, 10.0);
    assert_eq!(
        px(&w, 20, 21),
        [0, 0, 0, 255],
        "centre 20.5 is inside 20.4..30.4"
    );
    assert_eq!(px(&w, 30, 21), [0; 4], "centre 30.5 is outside");
    assert_eq!(px(&w, 20, 20), [0; 4], "centre 20.5 is above 20.6");
}

#[test]
fn smoothing_is_state() {
    let mut x = Context::new();
    assert!(x.image_smoothing_enabled());
    x.set_image_smoothing_enabled(false);
    x.set_canvas_width(100.0);
    assert!(x.image_smoothing_enabled(), "c.width resets it");
}
