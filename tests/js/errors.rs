//! Errors in a dweet's JavaScript, as the site handles them: an exception is shown and the next
//! frame runs; a code error is shown every frame; a frame past the time limit is interrupted
//! and the dweet paused; a missing API is named; and no input panics the host.
#![cfg(feature = "js")]

use dweet::js::{JsDweet, JsErrorKind, JsOptions, TIMED_OUT};
use dweet::{Context, Dweet};
use std::time::{Duration, Instant};

fn step(d: &mut JsDweet, x: &mut Context, n: u64) {
    x.set_frame(dweet::clock::frame_of(n));
    d.frame(dweet::clock::t_of(n), x);
}

#[test]
fn an_exception_is_shown_and_the_next_frame_runs() {
    let mut d = JsDweet::new(
        "if(frame==2)foo();x.fillRect(frame,0,1,1)",
        JsOptions::default(),
    )
    .unwrap();
    let mut x = Context::new();
    step(&mut d, &mut x, 0);
    assert_eq!(d.last_error(), None);
    step(&mut d, &mut x, 1);
    let e = d.last_error().expect("frame 2 throws").clone();
    assert_eq!(e.kind, JsErrorKind::Exception);
    assert_eq!(e.message, "ReferenceError: foo is not defined");
    assert_eq!(
        d.status().as_deref(),
        Some("ReferenceError: foo is not defined")
    );
    step(&mut d, &mut x, 2);
    assert_eq!(d.last_error(), None, "cleared after a clean frame");
    assert_eq!(d.status(), None);
    let p = x.pixmap().unwrap();
    assert_eq!(p.pixel(1, 0).unwrap().alpha(), 255);
    assert_eq!(
        p.pixel(2, 0).unwrap().alpha(),
        0,
        "frame 2 stopped at the throw"
    );
    assert_eq!(p.pixel(3, 0).unwrap().alpha(), 255);
}

#[test]
fn thrown_values_show_as_string_of_them() {
    for (code, want) in [
        ("throw 'Infinite loop!'", "Infinite loop!"),
        ("throw 42", "42"),
        ("throw new RangeError('r')", "RangeError: r"),
        ("null.f", "TypeError: cannot read property 'f' of null"),
        ("throw {toString(){return 'custom'}}", "custom"),
        (
            "throw {toString(){throw 1}}",
            "Uncaught exception (String() of it threw too)",
        ),
    ] {
        let mut d = JsDweet::new(code, JsOptions::default()).unwrap();
        step(&mut d, &mut Context::new(), 0);
        assert_eq!(d.last_error().unwrap().message, want, "{code}");
    }
}

#[test]
fn a_syntax_error_is_shown_on_every_frame_and_draws_nothing() {
    let mut d = JsDweet::new("x.fillRect(0,0,9,9);for(", JsOptions::default()).unwrap();
    let mut x = Context::new();
    for n in 0..3 {
        step(&mut d, &mut x, n);
        let e = d.last_error().expect("every frame");
        assert_eq!(e.kind, JsErrorKind::Syntax);
        assert!(e.message.starts_with("SyntaxError: "), "{}", e.message);
    }
    assert!(d.syntax_error().is_some());
    assert!(x.pixmap().unwrap().pixels().iter().all(|p| p.alpha() == 0));
}

#[test]
fn a_frame_past_the_limit_is_interrupted_and_the_dweet_paused() {
    let opts = JsOptions {
        frame_limit: Duration::from_millis(200),
        ..Default::default()
    };
    // A try cannot catch the interrupt.
    let mut d = JsDweet::new(
        "x.fillRect(0,0,1,1);if(frame==2)try{for(;;);}catch(e){}",
        opts,
    )
    .unwrap();
    let mut x = Context::new();
    step(&mut d, &mut x, 0);
    assert!(!d.timed_out());
    let started = Instant::now();
    step(&mut d, &mut x, 1);
    let took = started.elapsed();
    assert!(
        took >= Duration::from_millis(200) && took < Duration::from_secs(3),
        "{took:?}"
    );
    assert!(d.timed_out());
    let e = d.last_error().unwrap();
    assert_eq!(
        (e.kind, e.message.as_str()),
        (JsErrorKind::Timeout, TIMED_OUT)
    );
    assert_eq!(TIMED_OUT, "Frame timed out, paused dweet.");
    // Paused: later frames do not call u.
    x.set_canvas_width(1920.0);
    let started = Instant::now();
    step(&mut d, &mut x, 2);
    assert!(started.elapsed() < Duration::from_millis(100));
    assert!(x.pixmap().unwrap().pixels().iter().all(|p| p.alpha() == 0));
    assert_eq!(d.status().as_deref(), Some(TIMED_OUT));
}

#[test]
fn an_endless_compile_time_loop_times_out_too() {
    let opts = JsOptions {
        frame_limit: Duration::from_millis(100),
        ..Default::default()
    };
    let mut d = JsDweet::new("}for(;;);{", opts).unwrap();
    step(&mut d, &mut Context::new(), 0);
    assert!(d.timed_out());
}

#[test]
fn missing_apis_are_named_and_thrown() {
    let mut d = JsDweet::new(
        "x.fillRect(0,0,1,1);if(frame==1)x.createLinearGradient(0,0,1,1);else document.body",
        JsOptions::default(),
    )
    .unwrap();
    let mut x = Context::new();
    step(&mut d, &mut x, 0);
    let e = d.last_error().unwrap();
    assert_eq!(e.kind, JsErrorKind::MissingApi);
    assert_eq!(
        e.message,
        "MissingApiError: x.createLinearGradient is not supported by dweet yet (missing API)"
    );
    step(&mut d, &mut x, 1);
    assert_eq!(d.missing_apis(), vec!["document", "x.createLinearGradient"]);
    // Setting an unbound property to its default changes nothing and throws nothing.
    let mut d = JsDweet::new(
        "x.shadowBlur=0;x.font='10px sans-serif';x.setLineDash([])",
        JsOptions::default(),
    )
    .unwrap();
    step(&mut d, &mut x, 0);
    assert_eq!(d.last_error(), None);
    assert!(d.missing_apis().is_empty());
    let mut d = JsDweet::new("x.wordSpacing='9px'", JsOptions::default()).unwrap();
    step(&mut d, &mut x, 0);
    assert_eq!(d.missing_apis(), vec!["x.wordSpacing"]);
}

#[test]
fn a_caught_missing_api_is_still_recorded() {
    let mut d = JsDweet::new("try{new OffscreenCanvas}catch(e){}", JsOptions::default()).unwrap();
    step(&mut d, &mut Context::new(), 0);
    assert_eq!(d.last_error(), None);
    assert_eq!(d.missing_apis(), vec!["OffscreenCanvas"]);
}

#[test]
fn garbage_input_never_panics() {
    let opts = JsOptions {
        frame_limit: Duration::from_millis(100),
        ..Default::default()
    };
    let mut cases: Vec<String> = [
        "",
        "}",
        "{",
        "))))",
        "\u{0}",
        "\u{feff}x",
        "`",
        "/*",
        "eval('}')",
        "function f(){f()}f()",
        "new Array(1e9).fill(0)",
        "a=[];for(;;)a.push(new Array(1e6))",
        "x.putImageData({},0,0)",
        "x.putImageData(x.getImageData(0,0,1,1))",
        "c.width=-1;c.height=1e12;x.fillRect(0,0,9,9)",
        "x.drawImage(c,NaN,0)",
        "x.drawImage(null,0,0)",
        "x.getImageData(0,0,1e5,1e5)",
        "Object.prototype.x=1;delete globalThis.x;x.fillRect(0,0,1,1)",
        "c.style=null;c.style.filter=Symbol()",
        "x.fillStyle=Symbol()",
        "x.fillRect(1n,2,3,4)",
        "x.lineWidth={valueOf(){throw 1}}",
        "with(new Proxy({},{has(){throw 2}}))a",
        "u.call=null;u.apply=null",
        "Math.random=null",
        "globalThis.__proto__=null",
        "x.__proto__=null;x.fillRect(0,0,1,1)",
        "c.onmousemove=5",
        "x.setTransform({})",
        "x.ellipse(1,1,-1,1,0,0,1)",
        "x.arc(0,0,1e308,0,1e308);x.fill()",
        "x.putImageData(new ImageData(new Uint8ClampedArray(8),1),5,5)",
        "new ImageData(0,0)",
        "x.putImageData(new ImageData(2,2),1e10,-1e10)",
        "x.createImageData(-3,2)",
        "for(i=0;i<1e4;i++)x.save();for(i=0;i<2e4;i++)x.restore()",
        "eval(unescape(escape`\\ud800`.replace(/u(..)/g,'$1%')))",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    // And deterministic noise: printable bytes, brackets and operators.
    let alphabet: Vec<char> = "x.fillRect(0,9)[]{};=+-*/%`'\"\\ cwidthS()C()T()R()u.t frame"
        .chars()
        .collect();
    let mut s = 0x2545F4914F6CDD1Du64;
    for _ in 0..60 {
        let mut code = String::new();
        for _ in 0..80 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            code.push(alphabet[(s % alphabet.len() as u64) as usize]);
        }
        cases.push(code);
    }
    for code in &cases {
        let mut d = JsDweet::new(code, opts).expect("the engine starts for any code");
        let mut x = Context::new();
        for n in 0..3 {
            step(&mut d, &mut x, n);
        }
        if let Some(e) = d.last_error() {
            assert!(!e.message.is_empty() || code.is_empty(), "{code:?}");
        }
    }
}
