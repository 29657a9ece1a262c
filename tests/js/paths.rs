//! The bindings of `Path2D`, `clip`, line dashes and the path curves: the same calls from
//! JavaScript and on a [`Context`] give the same pixels and state, and bad arguments throw
//! Chrome's errors.
#![cfg(feature = "js")]

use dweet::js::{JsDweet, JsOptions};
use dweet::{Context, Dweet};
use dweet::{FillRule, Path2D};

/// `frames` frames of `code` on a fresh 1920x1080 canvas.
fn run(code: &str, frames: u64) -> (JsDweet, Context) {
    let mut d = JsDweet::new(code, JsOptions::default()).expect("engine starts");
    let mut x = Context::new();
    for f in 1..=frames {
        x.set_frame(f);
        d.frame((f - 1) as f64 / 60.0, &mut x);
    }
    (d, x)
}

/// The text of what `code` throws on its first frame.
fn thrown(code: &str) -> String {
    let (d, _) = run(code, 1);
    d.last_error()
        .map(|e| e.message.clone())
        .unwrap_or_else(|| panic!("{code} threw nothing"))
}

/// Asserts one frame of `code` leaves the canvas exactly as `port` does, and throws nothing.
fn same(code: &str, port: impl FnOnce(&mut Context)) {
    let (d, got) = run(code, 1);
    assert_eq!(d.last_error(), None, "{code}");
    assert!(
        d.missing_apis().is_empty(),
        "{code}: {:?}",
        d.missing_apis()
    );
    let mut want = Context::new();
    port(&mut want);
    assert_eq!(got.state(), want.state(), "state after {code}");
    let (a, b) = (got.pixmap().unwrap(), want.pixmap().unwrap());
    let differ = a
        .pixels()
        .iter()
        .zip(b.pixels())
        .filter(|(p, q)| p != q)
        .count();
    assert_eq!(differ, 0, "{differ} pixels differ for {code}");
    assert!(
        b.pixels().iter().any(|p| p.alpha() > 0),
        "the port drew something for {code}"
    );
}

#[test]
fn path2d_from_svg_and_methods_fills_as_the_port() {
    same(
        "x.translate(300,300);x.scale(3,3);x.fill(new Path2D('M67 28 9-72-9-72 37 11-19 11-28 25'),'evenodd')",
        |x| {
            x.translate(300.0, 300.0);
            x.scale(3.0, 3.0);
            x.fill_path2d(
                &Path2D::from_svg("M67 28 9-72-9-72 37 11-19 11-28 25"),
                FillRule::EvenOdd,
            );
        },
    );
    same(
        "p=new Path2D;p.moveTo(10,10);p.lineTo(90,20);p.arc(50,50,30,0,3);p.quadraticCurveTo(0,90,20,20);\
         p.bezierCurveTo(1,2,300,4,5,600);p.closePath();q=new Path2D(p);q.rect(100,100,50,50);x.lineWidth=4;x.stroke(q)",
        |x| {
            let mut p = Path2D::new();
            p.move_to(10.0, 10.0);
            p.line_to(90.0, 20.0);
            p.arc(50.0, 50.0, 30.0, 0.0, 3.0, false);
            p.quadratic_curve_to(0.0, 90.0, 20.0, 20.0);
            p.bezier_curve_to(1.0, 2.0, 300.0, 4.0, 5.0, 600.0);
            p.close_path();
            p.rect(100.0, 100.0, 50.0, 50.0);
            x.set_line_width(4.0);
            x.stroke_path2d(&p);
        },
    );
    // new Path2D(p) copies: later changes to p do not reach the copy.
    let (d, _) = run(
        "p=new Path2D;p.rect(0,0,9,9);q=new Path2D(p);p.rect(50,50,9,9);throw [x.isPointInPath(q,55,55),x.isPointInPath(p,55,55),x.isPointInPath(q,5,5)].join()",
        1,
    );
    assert_eq!(d.last_error().unwrap().message, "false,true,true");
}

#[test]
fn a_path2d_is_reused_across_frames_under_each_frames_transform() {
    let code =
        "if(!self.p){p=new Path2D('M0 0h20v20h-20z')}x.setTransform(1,0,0,1,frame*30,0);x.fill(p)";
    let (d, got) = run(code, 3);
    assert_eq!(d.last_error(), None);
    let mut want = Context::new();
    let p = Path2D::from_svg("M0 0h20v20h-20z");
    for f in 1..=3 {
        want.set_transform(1.0, 0.0, 0.0, 1.0, f as f64 * 30.0, 0.0);
        want.fill_path2d(&p, FillRule::NonZero);
    }
    assert_eq!(got.pixmap().unwrap().data(), want.pixmap().unwrap().data());
    let a = |x: &Context, i| x.pixmap().unwrap().pixel(i, 10).unwrap().alpha();
    assert_eq!(
        (a(&got, 35), a(&got, 65), a(&got, 95), a(&got, 55)),
        (255, 255, 255, 0)
    );
}

#[test]
fn add_path_and_its_matrix() {
    same(
        "a=new Path2D;a.rect(0,0,10,10);b=new Path2D;b.addPath(a,{e:40,f:5});b.addPath(a);x.fill(b)",
        |x| {
            let mut a = Path2D::new();
            a.rect(0.0, 0.0, 10.0, 10.0);
            let mut b = Path2D::new();
            let m = dweet::Matrix {
                e: 40.0,
                f: 5.0,
                ..Default::default()
            };
            b.add_path(&a, Some(m));
            b.add_path(&a, None);
            x.fill_path2d(&b, FillRule::NonZero);
        },
    );
    assert_eq!(
        thrown("new Path2D().addPath({})"),
        "TypeError: Failed to execute 'addPath' on 'Path2D': parameter 1 is not of type 'Path2D'."
    );
}

#[test]
fn clip_in_its_three_forms() {
    same(
        "x.arc(100,100,50,0,7);x.clip();x.fillRect(0,0,300,300)",
        |x| {
            x.arc(100.0, 100.0, 50.0, 0.0, 7.0, false);
            x.clip();
            x.fill_rect(0.0, 0.0, 300.0, 300.0);
        },
    );
    same(
        "x.rect(0,0,99,99);x.rect(20,20,40,40);x.clip('evenodd');x.fillRect(0,0,300,300)",
        |x| {
            x.rect(0.0, 0.0, 99.0, 99.0);
            x.rect(20.0, 20.0, 40.0, 40.0);
            x.clip_with(FillRule::EvenOdd);
            x.fill_rect(0.0, 0.0, 300.0, 300.0);
        },
    );
    same(
        "x.save();x.translate(50,0);x.clip(new Path2D('M0 0H80V80Z'),'nonzero');x.fillRect(0,0,300,300);x.restore();x.fillRect(0,200,9,9)",
        |x| {
            x.save();
            x.translate(50.0, 0.0);
            x.clip_path2d(&Path2D::from_svg("M0 0H80V80Z"), FillRule::NonZero);
            x.fill_rect(0.0, 0.0, 300.0, 300.0);
            x.restore();
            x.fill_rect(0.0, 200.0, 9.0, 9.0);
        },
    );
    assert_eq!(
        thrown("x.clip('bogus')"),
        "TypeError: Failed to execute 'clip' on 'CanvasRenderingContext2D': The provided value 'bogus' is not a valid enum value of type CanvasFillRule."
    );
}

#[test]
fn line_dashes_and_their_copy_semantics() {
    same(
        "x.setLineDash([20,10,5]);x.lineDashOffset=3;x.lineWidth=5;x.strokeRect(20,20,300,200)",
        |x| {
            x.set_line_dash(&[20.0, 10.0, 5.0]);
            x.set_line_dash_offset(3.0);
            x.set_line_width(5.0);
            x.stroke_rect(20.0, 20.0, 300.0, 200.0);
        },
    );
    let (d, _) = run(
        "a=[4,2];x.setLineDash(a);a.push(9);g=x.getLineDash();g.push(1);\
         x.setLineDash([1,-1]);x.setLineDash([NaN]);x.lineDashOffset=Infinity;\
         throw [x.getLineDash().join(' '), x.getLineDash()===x.getLineDash(), x.lineDashOffset, (x.setLineDash([1,2,3]),x.getLineDash().length)].join('|')",
        1,
    );
    assert_eq!(d.last_error().unwrap().message, "4 2|false|0|6");
    assert_eq!(
        thrown("x.setLineDash(5)"),
        "TypeError: Failed to execute 'setLineDash' on 'CanvasRenderingContext2D': The provided value cannot be converted to a sequence."
    );
}

#[test]
fn curves_on_the_context() {
    same(
        "x.lineWidth=3;x.moveTo(10,10);x.quadraticCurveTo(100,0,50,80);x.bezierCurveTo(0,0,200,200,300,10);\
         x.arcTo(400,10,400,100,40);x.roundRect(500,50,100,60,[10,{x:20,y:5}]);x.stroke()",
        |x| {
            x.set_line_width(3.0);
            x.move_to(10.0, 10.0);
            x.quadratic_curve_to(100.0, 0.0, 50.0, 80.0);
            x.bezier_curve_to(0.0, 0.0, 200.0, 200.0, 300.0, 10.0);
            x.arc_to(400.0, 10.0, 400.0, 100.0, 40.0);
            x.round_rect(500.0, 50.0, 100.0, 60.0, &[(10.0, 10.0), (20.0, 5.0)]);
            x.stroke();
        },
    );
    same("x.roundRect(10,10,50,50,8);x.fill()", |x| {
        x.round_rect(10.0, 10.0, 50.0, 50.0, &[(8.0, 8.0)]);
        x.fill();
    });
}

#[test]
fn bad_radii_throw_chromes_errors() {
    let ctx = "CanvasRenderingContext2D";
    assert_eq!(
        thrown("x.arcTo(1,2,3,4,-5)"),
        format!("IndexSizeError: Failed to execute 'arcTo' on '{ctx}': The radius provided (-5) is negative.")
    );
    assert_eq!(
        thrown("new Path2D().arcTo(1,2,3,4,-1)"),
        "IndexSizeError: Failed to execute 'arcTo' on 'Path2D': The radius provided (-1) is negative."
    );
    assert_eq!(
        thrown("x.roundRect(0,0,9,9,-2)"),
        format!(
            "RangeError: Failed to execute 'roundRect' on '{ctx}': Radius value -2 is negative."
        )
    );
    assert_eq!(
        thrown("x.roundRect(0,0,9,9,[1,{x:1,y:-3}])"),
        format!(
            "RangeError: Failed to execute 'roundRect' on '{ctx}': Y-radius value -3 is negative."
        )
    );
    assert_eq!(
        thrown("x.roundRect(0,0,9,9,[1,2,3,4,5])"),
        format!("RangeError: Failed to execute 'roundRect' on '{ctx}': 5 radii provided. Between one and four radii are necessary.")
    );
    assert_eq!(
        thrown("x.quadraticCurveTo(1,2,3)"),
        format!("TypeError: Failed to execute 'quadraticCurveTo' on '{ctx}': 4 arguments required, but only 3 present.")
    );
    assert_eq!(
        thrown("Path2D()"),
        "TypeError: Failed to construct 'Path2D': Please use the 'new' operator, this DOM object constructor cannot be called as a function."
    );
    // Non-finite arguments are ignored without a throw, negative radius or not.
    let (d, _) = run(
        "x.arcTo(1,2,3,NaN,-5);x.roundRect(0,0,NaN,9,-1);x.roundRect(0,0,9,9,[NaN])",
        1,
    );
    assert_eq!(d.last_error(), None);
}

#[test]
fn is_point_in_path_both_forms() {
    let (d, _) = run(
        "x.translate(100,0);x.rect(0,0,10,10);p=new Path2D;p.rect(0,0,10,10);\
         throw [x.isPointInPath(105,5),x.isPointInPath(5,5),x.isPointInPath(p,105,5),x.isPointInPath(p,5,5,'evenodd')].join()",
        1,
    );
    assert_eq!(d.last_error().unwrap().message, "true,false,true,false");
}
