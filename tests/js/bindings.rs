//! Each binding of `x` and `c` draws exactly what the Rust port's call draws: the same calls
//! made from JavaScript and on a [`Context`] give the same pixels and state.
#![cfg(feature = "js")]

use dweet::js::{JsDweet, JsOptions};
use dweet::{Context, Dweet};

/// One frame of `code` on a fresh 1920x1080 canvas.
fn js(code: &str) -> (JsDweet, Context) {
    let mut d = JsDweet::new(code, JsOptions::default()).expect("engine starts");
    let mut x = Context::new();
    x.set_frame(1);
    d.frame(0.0, &mut x);
    (d, x)
}

/// Asserts `code` leaves the canvas exactly as `port` does, and throws nothing.
fn same(code: &str, port: impl FnOnce(&mut Context)) {
    let (d, got) = js(code);
    assert_eq!(d.last_error(), None, "{code}");
    let mut want = Context::new();
    port(&mut want);
    assert_eq!(
        (got.canvas_width(), got.canvas_height()),
        (want.canvas_width(), want.canvas_height()),
        "{code}"
    );
    assert_eq!(got.state(), want.state(), "state after {code}");
    match (got.pixmap(), want.pixmap()) {
        (Some(a), Some(b)) => {
            let differ = a
                .pixels()
                .iter()
                .zip(b.pixels())
                .filter(|(p, q)| p != q)
                .count();
            assert_eq!(differ, 0, "{differ} pixels differ for {code}");
            assert!(
                b.pixels().iter().any(|p| p.alpha() > 0) || code.contains("clear"),
                "the port drew something for {code}"
            );
        }
        (None, None) => {}
        _ => panic!("one side has no bitmap: {code}"),
    }
}

#[test]
fn rects() {
    same("x.fillRect(1,2,3,4)", |x| x.fill_rect(1.0, 2.0, 3.0, 4.0));
    same("x.fillRect(0,0,50,50);x.clearRect(10,10,5,5.5)", |x| {
        x.fill_rect(0.0, 0.0, 50.0, 50.0);
        x.clear_rect(10.0, 10.0, 5.0, 5.5);
    });
    same("x.lineWidth=3;x.strokeRect(10.5,10,40,20)", |x| {
        x.set_line_width(3.0);
        x.stroke_rect(10.5, 10.0, 40.0, 20.0);
    });
    // Strings convert to numbers as in JavaScript; NaN ignores the call.
    same("x.fillRect('5',1,2,'3');x.fillRect(NaN,0,9,9)", |x| {
        x.fill_rect(5.0, 1.0, 2.0, 3.0)
    });
}

#[test]
fn paths_and_fill_rules() {
    let star = |x: &mut Context| {
        x.begin_path();
        x.move_to(100.0, 10.0);
        x.line_to(160.0, 190.0);
        x.line_to(10.0, 70.0);
        x.line_to(190.0, 70.0);
        x.line_to(40.0, 190.0);
        x.close_path();
    };
    let js_star = "x.beginPath();x.moveTo(100,10);x.lineTo(160,190);x.lineTo(10,70);x.lineTo(190,70);x.lineTo(40,190);x.closePath();";
    same(&format!("{js_star}x.fill()"), |x| {
        star(x);
        x.fill();
    });
    same(&format!("{js_star}x.fill('evenodd')"), |x| {
        star(x);
        x.fill_with(dweet::FillRule::EvenOdd);
    });
    same(&format!("{js_star}x.lineWidth=7;x.lineJoin='round';x.lineCap='square';x.miterLimit=2;x.stroke()"), |x| {
        star(x);
        x.set_line_width(7.0);
        x.set_line_join("round");
        x.set_line_cap("square");
        x.set_miter_limit(2.0);
        x.stroke();
    });
    same("x.rect(5,5,20,30);x.fill()", |x| {
        x.rect(5.0, 5.0, 20.0, 30.0);
        x.fill();
    });
}

#[test]
fn arcs_and_ellipses() {
    same("x.beginPath();x.arc(200,200,50,0,7);x.fill();x.beginPath();x.arc(400,200,50,1,2,true);x.stroke()", |x| {
        x.begin_path();
        x.arc(200.0, 200.0, 50.0, 0.0, 7.0, false);
        x.fill();
        x.begin_path();
        x.arc(400.0, 200.0, 50.0, 1.0, 2.0, true);
        x.stroke();
    });
    same("x.ellipse(300,300,80,30,.5,0,6.3);x.fill()", |x| {
        x.ellipse(300.0, 300.0, 80.0, 30.0, 0.5, 0.0, 6.3, false);
        x.fill();
    });
}

#[test]
fn transforms_and_state() {
    same(
        "x.save();x.translate(100,50);x.rotate(.3);x.scale(2,1.5);x.fillRect(0,0,30,30);x.restore();\
         x.transform(1,.2,.1,1,5,6);x.fillRect(300,0,20,20);x.setTransform(1,0,0,1,600,0);x.fillRect(0,0,9,9);\
         x.resetTransform();x.fillRect(700,0,9,9)",
        |x| {
            x.save();
            x.translate(100.0, 50.0);
            x.rotate(0.3);
            x.scale(2.0, 1.5);
            x.fill_rect(0.0, 0.0, 30.0, 30.0);
            x.restore();
            x.transform(1.0, 0.2, 0.1, 1.0, 5.0, 6.0);
            x.fill_rect(300.0, 0.0, 20.0, 20.0);
            x.set_transform(1.0, 0.0, 0.0, 1.0, 600.0, 0.0);
            x.fill_rect(0.0, 0.0, 9.0, 9.0);
            x.reset_transform();
            x.fill_rect(700.0, 0.0, 9.0, 9.0);
        },
    );
}

#[test]
fn alpha_and_composite() {
    same(
        "x.fillStyle='red';x.fillRect(0,0,100,100);x.globalAlpha=.5;x.globalCompositeOperation='lighter';\
         x.fillStyle='#0f0';x.fillRect(50,50,100,100);x.globalCompositeOperation='bogus';x.globalAlpha=7",
        |x| {
            x.set_fill_style("red");
            x.fill_rect(0.0, 0.0, 100.0, 100.0);
            x.set_global_alpha(0.5);
            x.set_global_composite_operation("lighter");
            x.set_fill_style("#0f0");
            x.fill_rect(50.0, 50.0, 100.0, 100.0);
        },
    );
}

#[test]
fn css_strings_through_the_setters() {
    same("x.fillStyle='hsl(120,100%,50%)';x.fillRect(0,0,9,9);x.fillStyle='tomato';x.fillRect(9,0,9,9);\
          x.fillStyle='not a colour';x.fillRect(18,0,9,9);x.strokeStyle=R(255,0,0,.5);x.strokeRect(30,3,9,9)", |x| {
        x.set_fill_style("hsl(120,100%,50%)");
        x.fill_rect(0.0, 0.0, 9.0, 9.0);
        x.set_fill_style("tomato");
        x.fill_rect(9.0, 0.0, 9.0, 9.0);
        x.fill_rect(18.0, 0.0, 9.0, 9.0);
        x.set_stroke_style("rgba(255,0,0,0.5)");
        x.stroke_rect(30.0, 3.0, 9.0, 9.0);
    });
    // The getters serialise as the canvas does.
    let (d, _) = js("throw [x.fillStyle, (x.fillStyle='hsl(0,100%,50%)', x.fillStyle), (x.fillStyle='rgba(0,0,255,.5)', x.fillStyle), \
         (x.fillStyle='bogus', x.fillStyle), x.globalAlpha, x.lineCap, x.lineJoin, x.miterLimit, x.globalCompositeOperation].join('|')");
    assert_eq!(
        d.last_error().unwrap().message,
        "#000000|#ff0000|rgba(0, 0, 255, 0.5)|rgba(0, 0, 255, 0.5)|1|butt|miter|10|source-over"
    );
}

#[test]
fn draw_image_in_its_three_forms() {
    let setup = "x.fillStyle='#08f';x.fillRect(0,0,64,32);x.fillStyle='red';x.fillRect(10,5,8,8);";
    same(&format!("{setup}x.drawImage(c,100,50)"), |x| {
        x.set_fill_style("#08f");
        x.fill_rect(0.0, 0.0, 64.0, 32.0);
        x.set_fill_style("red");
        x.fill_rect(10.0, 5.0, 8.0, 8.0);
        x.draw_image(100.0, 50.0);
    });
    same(&format!("{setup}x.drawImage(c,-9,-9,1938,1098)"), |x| {
        x.set_fill_style("#08f");
        x.fill_rect(0.0, 0.0, 64.0, 32.0);
        x.set_fill_style("red");
        x.fill_rect(10.0, 5.0, 8.0, 8.0);
        x.draw_image_scaled(-9.0, -9.0, 1938.0, 1098.0);
    });
    same(
        &format!("{setup}x.imageSmoothingEnabled=false;x.drawImage(c,0,0,64,32,200,200,128,64)"),
        |x| {
            x.set_fill_style("#08f");
            x.fill_rect(0.0, 0.0, 64.0, 32.0);
            x.set_fill_style("red");
            x.fill_rect(10.0, 5.0, 8.0, 8.0);
            x.set_image_smoothing_enabled(false);
            x.draw_image_sub(0.0, 0.0, 64.0, 32.0, 200.0, 200.0, 128.0, 64.0);
        },
    );
    let (d, _) = js("x.drawImage(c,1,2,3)");
    assert_eq!(
        d.last_error().unwrap().message,
        "TypeError: Failed to execute 'drawImage' on 'CanvasRenderingContext2D': Valid arities are: [3, 5, 9], but 4 arguments provided."
    );
}

#[test]
fn image_data_round_trips_and_writes_back() {
    // Invert the red channel of a 4x4 area, and write a created image elsewhere.
    same(
        "x.fillStyle='rgba(200,100,50,.8)';x.fillRect(0,0,8,8);d=x.getImageData(0,0,4,4);\
         for(i=0;i<d.data.length;i+=4)d.data[i]=255-d.data[i];x.putImageData(d,10,0);\
         e=x.createImageData(2,3);e.data.fill(255);e.data[0]=300;x.putImageData(e,20,0);\
         if(d.width!=4||d.height!=4||!(d.data instanceof Uint8ClampedArray)||e.data[0]!=255||x.createImageData(d).width!=4)throw 1",
        |x| {
            x.set_fill_style("rgba(200,100,50,.8)");
            x.fill_rect(0.0, 0.0, 8.0, 8.0);
            let mut d = x.get_image_data(0.0, 0.0, 4.0, 4.0).unwrap();
            for p in d.data.chunks_mut(4) {
                p[0] = 255 - p[0];
            }
            x.put_image_data(&d, 10.0, 0.0);
            let e = dweet::ImageData {
                width: 2,
                height: 3,
                data: vec![255; 24],
            };
            x.put_image_data(&e, 20.0, 0.0);
        },
    );
    let (d, _) = js("x.getImageData(0,0,0,5)");
    assert_eq!(
        d.last_error().unwrap().message,
        "IndexSizeError: Failed to execute 'getImageData' on 'CanvasRenderingContext2D': The source width is 0."
    );
}

#[test]
fn canvas_size_setters_resize_and_reset() {
    same("x.fillStyle='red';x.translate(5,5);c.width=c.width;x.fillRect(0,0,3,3);c.width&=i=8320;x.fillRect(1,1,2,2)", |x| {
        x.set_fill_style("red");
        x.translate(5.0, 5.0);
        x.set_canvas_width(1920.0);
        x.fill_rect(0.0, 0.0, 3.0, 3.0);
        x.set_canvas_width(128.0);
        x.fill_rect(1.0, 1.0, 2.0, 2.0);
    });
    let (d, x) = js("c.height=99.9;c.width=-1");
    assert_eq!(d.last_error(), None);
    assert_eq!((x.canvas_width(), x.canvas_height()), (300, 99));
}

#[test]
fn canvas_style_shorthand_and_properties() {
    let (d, x) = js("c.style='filter:invert(1'");
    assert_eq!(d.last_error(), None);
    let mut want = Context::new();
    want.set_style("filter:invert(1");
    assert_eq!(x.style(), want.style());
    assert_ne!(x.style(), Context::new().style());

    let (d, x) = js("c.style.filter='hue-rotate(90deg)';c.style.background='#ff0';if(c.style.filter!='hue-rotate(90deg)')throw 0");
    assert_eq!(d.last_error(), None);
    let mut want = Context::new();
    want.style_mut().set("filter", "hue-rotate(90deg)");
    want.style_mut().set("background", "#ff0");
    assert_eq!(x.style(), want.style());
}

#[test]
fn too_few_arguments_throw_chromes_type_error() {
    let (d, _) = js("x.fillRect(1,2)");
    assert_eq!(
        d.last_error().unwrap().message,
        "TypeError: Failed to execute 'fillRect' on 'CanvasRenderingContext2D': 4 arguments required, but only 2 present."
    );
    let (d, _) = js("x.arc(0,0,-1,0,1)");
    assert_eq!(
        d.last_error().unwrap().message,
        "IndexSizeError: Failed to execute 'arc' on 'CanvasRenderingContext2D': The radius provided (-1) is negative."
    );
    let (d, _) = js("f=x.fillRect;f(0,0,1,1)");
    assert_eq!(
        d.last_error().unwrap().message,
        "TypeError: Illegal invocation"
    );
}

#[test]
fn text_draws_and_measures_as_the_context_does() {
    same(
        "x.font='bold 60px Arial';x.textAlign='center';x.textBaseline='middle';x.fillText('Hi!',200,100);x.strokeText('AV',100,200,40)",
        |x| {
            x.set_font("bold 60px Arial");
            x.set_text_align("center");
            x.set_text_baseline("middle");
            x.fill_text("Hi!", 200.0, 100.0, None);
            x.stroke_text("AV", 100.0, 200.0, Some(40.0));
        },
    );
    // The getters read back what Chrome serialises; measureText is a TextMetrics.
    let (d, x) = js("x.font='italic 2em serif';u.w=x.measureText('Hello').width;u.f=x.font;x.fillText(u.f+' '+u.w,9,99)");
    assert_eq!(d.last_error(), None);
    let mut want = Context::new();
    want.set_font("italic 2em serif");
    let w = want.measure_text("Hello").width;
    want.fill_text(&format!("{} {}", want.font(), w), 9.0, 99.0, None);
    assert_eq!(x.pixmap().unwrap().data(), want.pixmap().unwrap().data());
}

#[test]
fn lone_surrogates_draw_as_the_replacement_character() {
    // Rust strings cannot hold a lone UTF-16 surrogate (dweet 319 draws String.fromCharCode of
    // any 16-bit number): the text reaches the context with U+FFFD in its place, as a browser
    // draws it, instead of failing the call.
    same(
        "x.font='40px Arial';x.fillText(String.fromCharCode(55296)+'a'+String.fromCharCode(57000),50,80);u.w=x.measureText(String.fromCharCode(56000)).width;x.fillRect(0,0,u.w,5)",
        |x| {
            x.set_font("40px Arial");
            x.fill_text("\u{FFFD}a\u{FFFD}", 50.0, 80.0, None);
            let w = x.measure_text("\u{FFFD}").width;
            x.fill_rect(0.0, 0.0, w, 5.0);
        },
    );
    // A thrown string with one is shown, with U+FFFD.
    let (d, _) = js("throw 'a'+String.fromCharCode(55296)");
    assert_eq!(
        d.last_error().map(|e| e.message.as_str()),
        Some("a\u{FFFD}")
    );
}

#[test]
fn math_sin_is_v8s_under_node20() {
    // 0.9% of the photon dweet's sin arguments differ in the last bit between libm and V8;
    // under the node20 profile the engine's Math.sin and S are V8's (src/jsmath/).
    let _profile = Node20Scope::enter();
    let (d, x) = js("x.fillRect(0,0,S===Math.sin?S(1e6)*1e3:0,1)");
    assert_eq!(d.last_error(), None);
    let mut want = Context::new();
    want.fill_rect(0.0, 0.0, dweet::jsmath::sin(1e6) * 1e3, 1.0);
    assert_eq!(x.pixmap().unwrap().data(), want.pixmap().unwrap().data());
}

/// The node20 math profile on this thread until dropped (the engine reads it when it starts).
struct Node20Scope(dweet::MathProfile);

impl Node20Scope {
    fn enter() -> Self {
        Node20Scope(dweet::MathProfile::Node20.set_current())
    }
}

impl Drop for Node20Scope {
    fn drop(&mut self) {
        self.0.set_current();
    }
}

/// The numbers `code` throws as one space-separated string (JS prints doubles exactly).
fn thrown_numbers(code: &str) -> Vec<f64> {
    let (d, _) = js(code);
    let msg = d
        .last_error()
        .expect("the code throws its results")
        .message
        .clone();
    msg.split(' ')
        .map(|s| s.parse().unwrap_or_else(|_| panic!("{s:?} in {msg:?}")))
        .collect()
}

/// `expr` evaluated by the JS engine for `i = 0..n`, 50 values per thrown message (the host
/// shortens a message past 2000 characters, as docs/limits.md says).
fn js_numbers(expr: &str, n: usize) -> Vec<f64> {
    let mut v = Vec::with_capacity(n);
    for start in (0..n).step_by(50) {
        let end = (start + 50).min(n);
        v.extend(thrown_numbers(&format!(
            "var r=[];for(var i={start};i<{end};i++)r.push({expr});throw r.join(' ')"
        )));
    }
    assert_eq!(v.len(), n);
    v
}

#[test]
fn math_cos_tan_pow_and_c_t_are_v8s_under_node20() {
    let _profile = Node20Scope::enter();
    type F = fn(f64) -> f64;
    let arg = |i: usize| i as f64 * 1.37 + 1e4;
    let unary: [(&str, F, F); 5] = [
        ("Math.cos(i*1.37+1e4)", dweet::jsmath::cos, f64::cos),
        ("C(i*1.37+1e4)", dweet::jsmath::cos, f64::cos),
        ("Math.tan(i*1.37+1e4)", dweet::jsmath::tan, f64::tan),
        ("T(i*1.37+1e4)", dweet::jsmath::tan, f64::tan),
        ("S(i*1.37+1e4)", dweet::jsmath::sin, f64::sin),
    ];
    for (expr, v8, c) in unary {
        let got = js_numbers(expr, 400);
        let want: Vec<f64> = (0..400).map(|i| v8(arg(i))).collect();
        assert_eq!(got, want, "{expr}");
        // The C library differs on some of these, so the check means something.
        assert!((0..400).any(|i| c(arg(i)) != want[i]), "{expr}");
    }
    let base = |i: usize| i as f64 * 0.731 + 0.5;
    let expo = |i: usize| (i % 13) as f64 * 0.37 - 2.0;
    let got = js_numbers("Math.pow(i*0.731+0.5,(i%13)*0.37-2)", 400);
    let want: Vec<f64> = (0..400)
        .map(|i| dweet::jsmath::pow(base(i), expo(i)))
        .collect();
    assert_eq!(got, want);
    assert!((0..400).any(|i| base(i).powf(expo(i)) != want[i]));
    // ECMAScript's special cases, not C's; one argument is pow(x, undefined).
    let got = thrown_numbers(
        "throw [Math.pow(1,1/0),Math.pow(NaN,0),Math.pow(-8,1/3),Math.pow(2),Math.pow('3','2')].join(' ')",
    );
    assert!(got[0].is_nan() && got[1] == 1.0 && got[2].is_nan() && got[3].is_nan());
    assert_eq!(got[4], 9.0);
}

#[test]
fn the_exponent_operator_follows_the_profile() {
    // `a ** b`, `a **= b` and a folded constant: QuickJS's C pow is routed to the profile's
    // (src/js/pow.rs), so under node20 they are V8's fdlibm pow, not the C library's.
    assert!(dweet::js::exponent_follows_profile());
    let _profile = Node20Scope::enter();
    let base = |i: usize| i as f64 * 0.731 + 0.5;
    let expo = |i: usize| (i % 13) as f64 * 0.37 - 2.0;
    let want: Vec<f64> = (0..400)
        .map(|i| dweet::jsmath::pow(base(i), expo(i)))
        .collect();
    assert!((0..400).any(|i| base(i).powf(expo(i)) != want[i]));
    assert_eq!(js_numbers("(i*0.731+0.5)**((i%13)*0.37-2)", 400), want);
    assert_eq!(
        js_numbers(
            "(function(a){a**=(i%13)*0.37-2;return a})(i*0.731+0.5)",
            400
        ),
        want
    );
    // A pair where V8 and the C library differ, written as constants QuickJS folds.
    let i = (0..400)
        .find(|&i| base(i).powf(expo(i)) != want[i])
        .unwrap();
    let folded = thrown_numbers(&format!("throw String({:?}**{:?})", base(i), expo(i)));
    assert_eq!(folded, [want[i]]);
    // ECMAScript's special case survives the hook.
    assert!(thrown_numbers("throw String(1**(1/0))")[0].is_nan());
}

#[test]
fn dom_matrix_and_dom_point_compute_as_the_spec_says() {
    // Dweet 10902's own chain: a 16-value matrix, rotateAxisAngle, transformPoint, and the
    // point's w used as a size.
    let got = thrown_numbers(
        "var m=new DOMMatrix([...'3000030000350000']),p=m.transformPoint(new DOMPoint(1,2,3));\
         var r=new DOMMatrix().rotateAxisAngle(0,0,1,90).transformPoint(new DOMPoint(1,0));\
         var q=new DOMMatrix([2,0,0,2,10,20]),i=q.inverse().multiply(q);\
         var s=new DOMMatrix().translate(5,6).scale(2).transformPoint({x:1,y:1});\
         throw [p.x,p.y,p.z,p.w,m.is2D,q.is2D,Math.round(r.x*1e9),Math.round(r.y*1e9),i.isIdentity,s.x,s.y,q.e,q.m42].map(Number).join(' ')",
    );
    // Column-major: p = (3·1, 3·2, 3·3, 5·3); a quarter turn about z takes x to y.
    assert_eq!(
        got,
        [3.0, 6.0, 9.0, 15.0, 0.0, 1.0, 0.0, 1e9, 1.0, 7.0, 8.0, 10.0, 20.0]
    );
    // The read-only forms copy; the Self forms change the matrix; a string is not parsed.
    let got = thrown_numbers(
        "var m=new DOMMatrix(),n=m.translate(3,4);m.translateSelf(1,2);\
         var t=0;try{new DOMMatrix('matrix(1,0,0,1,0,0)')}catch(e){t=e instanceof TypeError}\
         throw [m.e,m.f,n.e,n.f,t].map(Number).join(' ')",
    );
    assert_eq!(got, [1.0, 2.0, 3.0, 4.0, 1.0]);
    // setTransform(DOMMatrix) draws where the six numbers draw.
    let (d, a) = js("x.setTransform(new DOMMatrix([2,0,0,3,40,50]));x.fillRect(0,0,10,10)");
    assert_eq!(d.last_error(), None);
    let (_, b) = js("x.setTransform(2,0,0,3,40,50);x.fillRect(0,0,10,10)");
    assert_eq!(a.pixmap().unwrap().data(), b.pixmap().unwrap().data());
}

#[test]
fn math_functions_stay_ordinary_writable_properties() {
    // Dweets reassign Math.cos and friends; C and T keep the functions the page started with.
    let got = thrown_numbers(
        "var d=Object.getOwnPropertyDescriptor(Math,'cos');\
         var ok=d.writable&&d.configurable&&!d.enumerable&&Math.pow.length==2&&Math.cos.length==1;\
         var c=C;Math.cos=function(){return 7};Math.tan=Math.pow=Math.cos;\
         throw (ok?1:0)+' '+Math.cos(0)+' '+Math.tan(0)+' '+Math.pow(2,2)+' '+(C===c?C(0):-1)",
    );
    assert_eq!(got, [1.0, 7.0, 7.0, 7.0, 1.0]);
}
