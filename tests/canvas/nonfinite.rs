//! NaN and infinite arguments: every drawing call that takes `unrestricted double`s ignores
//! the call, as the spec says; setters keep the old value. (`getImageData`/`putImageData`
//! take `long`s, where NaN is 0: see `images.rs`.)

use crate::util::{blank, bytes};
use dweet::Context;

const BAD: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

type Call = (&'static str, usize, fn(&mut Context, &[f64]));

/// Each call, how many numbers it takes, and how to make it.
const CALLS: &[Call] = &[
    ("fillRect", 4, |x, a| x.fill_rect(a[0], a[1], a[2], a[3])),
    ("strokeRect", 4, |x, a| {
        x.stroke_rect(a[0], a[1], a[2], a[3])
    }),
    ("clearRect", 4, |x, a| x.clear_rect(a[0], a[1], a[2], a[3])),
    ("drawImage3", 2, |x, a| x.draw_image(a[0], a[1])),
    ("drawImage5", 4, |x, a| {
        x.draw_image_scaled(a[0], a[1], a[2], a[3])
    }),
    ("drawImage9", 8, |x, a| {
        x.draw_image_sub(a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7])
    }),
];

/// Path calls: ignored calls must leave the path as it was.
const PATH_CALLS: &[Call] = &[
    ("moveTo", 2, |x, a| x.move_to(a[0], a[1])),
    ("lineTo", 2, |x, a| x.line_to(a[0], a[1])),
    ("rect", 4, |x, a| x.rect(a[0], a[1], a[2], a[3])),
    ("arc", 5, |x, a| x.arc(a[0], a[1], a[2], a[3], a[4], false)),
    ("ellipse", 7, |x, a| {
        x.ellipse(a[0], a[1], a[2], a[3], a[4], a[5], a[6], false)
    }),
];

const STATE_CALLS: &[Call] = &[
    ("translate", 2, |x, a| x.translate(a[0], a[1])),
    ("scale", 2, |x, a| x.scale(a[0], a[1])),
    ("rotate", 1, |x, a| x.rotate(a[0])),
    ("transform", 6, |x, a| {
        x.transform(a[0], a[1], a[2], a[3], a[4], a[5])
    }),
    ("setTransform", 6, |x, a| {
        x.set_transform(a[0], a[1], a[2], a[3], a[4], a[5])
    }),
    ("lineWidth", 1, |x, a| x.set_line_width(a[0])),
    ("miterLimit", 1, |x, a| x.set_miter_limit(a[0])),
    ("globalAlpha", 1, |x, a| x.set_global_alpha(a[0])),
];

/// Valid arguments: a call with these changes something.
fn good(n: usize) -> Vec<f64> {
    [4.0, 3.0, 9.0, 6.0, 1.0, 2.0, 12.0, 10.0][..n].to_vec()
}

fn scene() -> Context {
    let mut x = Context::with_size(24, 24);
    x.set_fill_style("#48c");
    x.fill_rect(2.0, 2.0, 12.0, 9.0);
    x.set_fill_style("red");
    x.fill_rect(16.0, 14.0, 6.0, 8.0);
    x.set_line_width(2.0);
    x
}

#[test]
fn drawing_calls_ignore_non_finite_arguments() {
    for (name, n, call) in CALLS {
        let mut x = scene();
        call(&mut x, &good(*n));
        assert!(
            bytes(&x) != bytes(&scene()),
            "{name} with good arguments draws"
        );
        for i in 0..*n {
            for bad in BAD {
                let mut args = good(*n);
                args[i] = bad;
                let mut x = scene();
                call(&mut x, &args);
                assert!(
                    bytes(&x) == bytes(&scene()),
                    "{name} with argument {i} = {bad}"
                );
            }
        }
    }
}

#[test]
fn path_calls_ignore_non_finite_arguments() {
    let base = |x: &mut Context| {
        x.move_to(1.0, 1.0);
        x.line_to(20.0, 2.0);
    };
    let finish = |x: &mut Context| {
        x.line_to(3.0, 20.0);
        x.fill();
    };
    let mut reference = Context::with_size(24, 24);
    base(&mut reference);
    finish(&mut reference);
    for (name, n, call) in PATH_CALLS {
        let mut x = Context::with_size(24, 24);
        base(&mut x);
        call(&mut x, &good(*n));
        finish(&mut x);
        assert!(
            bytes(&x) != bytes(&reference),
            "{name} with good arguments adds to the path"
        );
        for i in 0..*n {
            for bad in BAD {
                let mut args = good(*n);
                args[i] = bad;
                let mut x = Context::with_size(24, 24);
                base(&mut x);
                call(&mut x, &args);
                finish(&mut x);
                assert!(
                    bytes(&x) == bytes(&reference),
                    "{name} with argument {i} = {bad}"
                );
            }
        }
    }
}

#[test]
fn state_setters_keep_the_old_value() {
    for (name, n, call) in STATE_CALLS {
        let mut x = Context::new();
        x.set_global_alpha(0.5);
        let before = x.state().clone();
        call(
            &mut x,
            &good(*n).iter().map(|v| v / 10.0).collect::<Vec<_>>(),
        );
        assert_ne!(
            x.state(),
            &before,
            "{name} with good arguments changes the state"
        );
        for i in 0..*n {
            for bad in BAD {
                let mut x = Context::new();
                x.set_global_alpha(0.5);
                let mut args: Vec<f64> = good(*n).iter().map(|v| v / 10.0).collect();
                args[i] = bad;
                call(&mut x, &args);
                assert_eq!(x.state(), &before, "{name} with argument {i} = {bad}");
            }
        }
    }
}

#[test]
fn nothing_panics_on_extreme_finite_values() {
    let mut x = Context::with_size(16, 16);
    for v in [f64::MAX, -f64::MAX, 1e300, -1e300, 1e-300, 3e38, -3e38] {
        x.fill_rect(v, 0.0, 4.0, 4.0);
        x.fill_rect(0.0, 0.0, v, v);
        x.stroke_rect(0.0, v, 4.0, 4.0);
        x.clear_rect(v, v, v, v);
        x.arc(8.0, 8.0, v.abs(), 0.0, v, false);
        x.ellipse(v, 8.0, 2.0, 2.0, v, 0.0, 1.0, true);
        x.move_to(v, 0.0);
        x.line_to(0.0, v);
        x.stroke();
        x.fill();
        x.draw_image_sub(v, 0.0, 4.0, v, 0.0, v, 4.0, 4.0);
        let _ = x.get_image_data(v, v, 2.0, 2.0);
        x.begin_path();
    }
    x.set_canvas_width(16.0);
    assert!(blank(&x));
}
