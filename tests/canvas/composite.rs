//! `globalCompositeOperation`: all 26 operations against the Compositing and Blending spec's
//! formulas, and the five that clear the canvas outside the shape, for fills, strokes and
//! images; `globalAlpha`.

use crate::util::{blank, bytes, px};
use dweet::CompositeOp;
use dweet::Context;

type Rgb = [f64; 3];

/// The separable blend functions B(cb, cs) of the spec.
fn separable(name: &str, cb: f64, cs: f64) -> Option<f64> {
    let hard = |cb: f64, cs: f64| {
        if cs <= 0.5 {
            cb * 2.0 * cs
        } else {
            let s = 2.0 * cs - 1.0;
            cb + s - cb * s
        }
    };
    Some(match name {
        "multiply" => cb * cs,
        "screen" => cb + cs - cb * cs,
        "overlay" => hard(cs, cb),
        "darken" => cb.min(cs),
        "lighten" => cb.max(cs),
        "color-dodge" => {
            if cb == 0.0 {
                0.0
            } else if cs >= 1.0 {
                1.0
            } else {
                (cb / (1.0 - cs)).min(1.0)
            }
        }
        "color-burn" => {
            if cb >= 1.0 {
                1.0
            } else if cs == 0.0 {
                0.0
            } else {
                1.0 - ((1.0 - cb) / cs).min(1.0)
            }
        }
        "hard-light" => hard(cb, cs),
        "soft-light" => {
            if cs <= 0.5 {
                cb - (1.0 - 2.0 * cs) * cb * (1.0 - cb)
            } else {
                let d = if cb <= 0.25 {
                    ((16.0 * cb - 12.0) * cb + 4.0) * cb
                } else {
                    cb.sqrt()
                };
                cb + (2.0 * cs - 1.0) * (d - cb)
            }
        }
        "difference" => (cb - cs).abs(),
        "exclusion" => cb + cs - 2.0 * cb * cs,
        _ => return None,
    })
}

fn lum(c: Rgb) -> f64 {
    0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]
}
fn clip_color(c: Rgb) -> Rgb {
    let l = lum(c);
    let n = c[0].min(c[1]).min(c[2]);
    let x = c[0].max(c[1]).max(c[2]);
    c.map(|v| {
        let mut v = v;
        if n < 0.0 {
            v = l + (v - l) * l / (l - n);
        }
        if x > 1.0 {
            v = l + (v - l) * (1.0 - l) / (x - l);
        }
        v
    })
}
fn set_lum(c: Rgb, l: f64) -> Rgb {
    let d = l - lum(c);
    clip_color(c.map(|v| v + d))
}
fn sat(c: Rgb) -> f64 {
    c[0].max(c[1]).max(c[2]) - c[0].min(c[1]).min(c[2])
}
fn set_sat(c: Rgb, s: f64) -> Rgb {
    let (mx, mn) = (c[0].max(c[1]).max(c[2]), c[0].min(c[1]).min(c[2]));
    if mx == mn {
        return [0.0; 3];
    }
    c.map(|v| (v - mn) * s / (mx - mn))
}

/// B(Cb, Cs) for any blend mode, on straight colours.
fn blend(name: &str, cb: Rgb, cs: Rgb) -> Option<Rgb> {
    Some(match name {
        "hue" => set_lum(set_sat(cs, sat(cb)), lum(cb)),
        "saturation" => set_lum(set_sat(cb, sat(cs)), lum(cb)),
        "color" => set_lum(cs, lum(cb)),
        "luminosity" => set_lum(cb, lum(cs)),
        _ => {
            let b = [0, 1, 2].map(|i| separable(name, cb[i], cs[i]));
            [b[0]?, b[1]?, b[2]?]
        }
    })
}

/// The expected premultiplied result (0..1) of source `s` over destination `d`, both
/// premultiplied RGBA in 0..1.
fn reference(name: &str, s: [f64; 4], d: [f64; 4]) -> [f64; 4] {
    let (sa, da) = (s[3], d[3]);
    let pd = |fs: f64, fd: f64| [0, 1, 2, 3].map(|i| s[i] * fs + d[i] * fd);
    match name {
        "source-over" => pd(1.0, 1.0 - sa),
        "source-in" => pd(da, 0.0),
        "source-out" => pd(1.0 - da, 0.0),
        "source-atop" => pd(da, 1.0 - sa),
        "destination-over" => pd(1.0 - da, 1.0),
        "destination-in" => pd(0.0, sa),
        "destination-out" => pd(0.0, 1.0 - sa),
        "destination-atop" => pd(1.0 - da, sa),
        "lighter" => pd(1.0, 1.0).map(|v| v.min(1.0)),
        "copy" => pd(1.0, 0.0),
        "xor" => pd(1.0 - da, 1.0 - sa),
        _ => {
            let cs = [0, 1, 2].map(|i| s[i] / sa);
            let cb = [0, 1, 2].map(|i| d[i] / da);
            let b = blend(name, cb, cs).expect("a blend mode");
            let mut out = [0.0; 4];
            for i in 0..3 {
                out[i] = s[i] * (1.0 - da) + d[i] * (1.0 - sa) + sa * da * b[i];
            }
            out[3] = sa + da - sa * da;
            out
        }
    }
}

fn unit(p: [u8; 4]) -> [f64; 4] {
    p.map(|v| v as f64 / 255.0)
}

#[test]
fn all_26_operations_match_the_spec_inside_and_outside() {
    // Destination and source pairs: translucent over translucent exercises every term;
    // opaque over opaque the plain blend functions.
    let pairs = [
        ("rgba(200,100,50,.8)", "rgba(60,180,220,.6)"),
        ("rgb(30,200,120)", "rgb(250,40,90)"),
        ("rgba(250,250,10,.4)", "rgba(10,20,250,.9)"),
    ];
    for (dst, src) in pairs {
        for (op, name) in CompositeOp::ALL {
            let mut x = Context::with_size(12, 12);
            x.set_fill_style(dst);
            x.fill_rect(0.0, 0.0, 12.0, 12.0);
            let d = px(&x, 5, 5);
            let mut probe = Context::with_size(1, 1);
            probe.set_fill_style(src);
            probe.fill_rect(0.0, 0.0, 1.0, 1.0);
            let s = px(&probe, 0, 0);
            x.set_global_composite_operation(name);
            assert_eq!(x.state().composite, op);
            x.set_fill_style(src);
            x.fill_rect(4.0, 4.0, 4.0, 4.0);
            let want = reference(name, unit(s), unit(d));
            let got = unit(px(&x, 5, 5));
            for i in 0..4 {
                // tiny-skia works in 8 or 16 bits per channel: a few levels of rounding.
                assert!(
                    (got[i] - want[i]).abs() <= 3.0 / 255.0,
                    "{name} {src} on {dst}: channel {i} got {} want {}",
                    got[i] * 255.0,
                    want[i] * 255.0
                );
            }
            let outside = px(&x, 1, 1);
            if op.clears_outside() {
                assert_eq!(outside, [0; 4], "{name} clears outside the shape");
            } else {
                assert_eq!(outside, d, "{name} leaves the outside alone");
            }
        }
    }
    let clearing: Vec<_> = CompositeOp::ALL
        .iter()
        .filter(|(op, _)| op.clears_outside())
        .map(|(_, n)| *n)
        .collect();
    assert_eq!(
        clearing,
        [
            "source-in",
            "source-out",
            "destination-in",
            "destination-atop",
            "copy"
        ]
    );
}

/// A red canvas, then `draw` under `op`: the canvas after.
fn over_red(op: &str, draw: impl Fn(&mut Context)) -> Context {
    let mut x = Context::with_size(64, 64);
    x.set_fill_style("red");
    x.fill_rect(0.0, 0.0, 64.0, 64.0);
    x.set_global_composite_operation(op);
    draw(&mut x);
    x
}

#[test]
fn clear_outside_modes_clear_around_paths_strokes_and_images() {
    for op in [
        "source-in",
        "source-out",
        "destination-in",
        "destination-atop",
        "copy",
    ] {
        let disc = over_red(op, |x| {
            x.set_fill_style("#00f");
            x.arc(32.0, 32.0, 10.0, 0.0, 7.0, false);
            x.fill();
        });
        let stroke = over_red(op, |x| {
            x.set_stroke_style("#00f");
            x.set_line_width(8.0);
            x.move_to(10.0, 32.0);
            x.line_to(54.0, 32.0);
            x.stroke();
        });
        let image = over_red(op, |x| x.draw_image_scaled(20.0, 20.0, 8.0, 8.0));
        for (what, x, inside) in [
            ("fill", &disc, (32, 32)),
            ("stroke", &stroke, (32, 32)),
            ("image", &image, (24, 24)),
        ] {
            for (i, j) in [(0, 0), (63, 63), (2, 40), (60, 5), (32, 2), (32, 61)] {
                assert_eq!(px(x, i, j), [0; 4], "{op} {what}: ({i},{j}) is cleared");
            }
            let p = px(x, inside.0, inside.1);
            let want = match op {
                "source-in" => [0, 0, 255, 255],
                "copy" => {
                    if what == "image" {
                        [255, 0, 0, 255]
                    } else {
                        [0, 0, 255, 255]
                    }
                }
                "destination-in" | "destination-atop" => [255, 0, 0, 255],
                _ => [0; 4], // source-out on an opaque canvas
            };
            let want = if what == "image" && op == "source-in" {
                [255, 0, 0, 255]
            } else {
                want
            };
            assert_eq!(p, want, "{op} {what} inside");
        }
    }
}

#[test]
fn clear_outside_off_the_canvas_clears_everything() {
    let x = over_red("destination-in", |x| x.fill_rect(100.0, 100.0, 5.0, 5.0));
    assert!(blank(&x));
    let y = over_red("source-over", |x| x.fill_rect(100.0, 100.0, 5.0, 5.0));
    assert_eq!(px(&y, 0, 0), [255, 0, 0, 255]);
}

#[test]
fn bounded_layer_equals_a_canvas_sized_layer() {
    // The composite layer is cut to the shape's bounds; rotated and anti-aliased edges must
    // still come out as the canvas-wide composite gives them: compare with the same shape
    // drawn on a canvas-sized layer by hand.
    for op in ["source-in", "destination-atop", "copy"] {
        let x = over_red(op, |x| {
            x.set_fill_style("rgba(0,0,255,.7)");
            x.translate(32.0, 32.0);
            x.rotate(0.3);
            x.fill_rect(-15.3, -9.7, 30.1, 19.9);
        });
        // By hand: draw the shape alone on a transparent canvas, then composite it over red
        // as a full-canvas image with the same operation.
        let mut layer = Context::with_size(64, 64);
        layer.set_fill_style("rgba(0,0,255,.7)");
        layer.translate(32.0, 32.0);
        layer.rotate(0.3);
        // tiny-skia's own fill, as the layer of those operations is drawn (a source-over
        // fill_rect would take Skia's legacy blend).
        layer.fill_rect_general(-15.3, -9.7, 30.1, 19.9);
        let mut want = tiny_skia::Pixmap::new(64, 64).unwrap();
        want.fill(tiny_skia::Color::from_rgba8(255, 0, 0, 255));
        let pp = tiny_skia::PixmapPaint {
            blend_mode: CompositeOp::from_name(op).unwrap().blend_mode(),
            ..Default::default()
        };
        want.draw_pixmap(
            0,
            0,
            layer.pixmap().unwrap().as_ref(),
            &pp,
            tiny_skia::Transform::identity(),
            None,
        );
        assert_eq!(bytes(&x), want.data().to_vec(), "{op}");
    }
}

#[test]
fn lighter_adds_and_saturates() {
    let mut x = Context::with_size(4, 4);
    x.set_fill_style("rgb(200,100,0)");
    x.fill_rect(0.0, 0.0, 4.0, 4.0);
    x.set_global_composite_operation("lighter");
    x.set_fill_style("rgb(100,100,100)");
    x.fill_rect(0.0, 0.0, 2.0, 4.0);
    assert_eq!(px(&x, 0, 0), [255, 200, 100, 255]);
    assert_eq!(px(&x, 3, 0), [200, 100, 0, 255]);
}

#[test]
fn global_alpha_scales_the_source() {
    let mut x = Context::with_size(4, 4);
    x.set_global_alpha(0.5);
    x.set_fill_style("#fff");
    x.fill_rect(0.0, 0.0, 2.0, 2.0);
    assert_eq!(px(&x, 0, 0), [128, 128, 128, 128]);
    x.set_fill_style("rgba(255,255,255,.5)");
    x.fill_rect(2.0, 2.0, 2.0, 2.0);
    assert_eq!(px(&x, 3, 3), [64, 64, 64, 64]);
    // Out-of-range values are ignored.
    x.set_global_alpha(1.5);
    x.set_global_alpha(-0.1);
    assert_eq!(x.state().global_alpha, 0.5);
}
