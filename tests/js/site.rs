//! The site's semantics for a dweet's JavaScript (dwitter-runtime.md): sloppy mode, writable
//! globals, implicit globals and `u`'s properties persisting, `frame` and `t`, `with(x)`,
//! unicode-packed `eval`, the compile fallback, and seeded `Math.random`.
#![cfg(feature = "js")]

use dweet::js::{JsDweet, JsErrorKind, JsOptions};
use dweet::js_number_to_string;
use dweet::{Context, Dweet, Runner};

/// Runs `code` for `n` frames on the site's clock; returns the dweet and the canvas.
fn frames(code: &str, n: u64) -> (JsDweet, Context) {
    frames_with(code, n, JsOptions::default())
}

fn frames_with(code: &str, n: u64, opts: JsOptions) -> (JsDweet, Context) {
    let mut d = JsDweet::new(code, opts).expect("engine starts");
    let mut x = Context::new();
    for i in 0..n {
        x.set_frame(dweet::clock::frame_of(i));
        d.frame(dweet::clock::t_of(i), &mut x);
    }
    (d, x)
}

fn alpha(x: &Context, px: u32, py: u32) -> u8 {
    x.pixmap().unwrap().pixel(px, py).unwrap().alpha()
}

/// Asserts the run was clean and drew the pixel (0,0): the code draws it only when its checks pass.
fn clean_and_marked(code: &str, n: u64) {
    let (d, x) = frames(code, n);
    assert_eq!(d.last_error(), None, "{code}");
    assert_eq!(alpha(&x, 0, 0), 255, "the check in {code:?} did not pass");
}

#[test]
fn the_body_runs_in_sloppy_mode() {
    // `with` and `arguments.callee` are syntax/type errors in strict mode; `this` is the global.
    clean_and_marked(
        "with(Math) v=sin(0); if((function(){return this})()===globalThis && arguments.callee===u && v===0) x.fillRect(0,0,1,1)",
        1,
    );
}

#[test]
fn globals_are_writable_and_reassignments_stick() {
    clean_and_marked(
        "if(frame==1){R=function(){return 'red'};S=Math.cos;T=3;C=null;c.foo=1} \
         else if(R()=='red'&&S(0)==1&&T==3&&C===null&&c.foo==1) x.fillRect(0,0,1,1)",
        2,
    );
}

#[test]
fn the_helpers_are_the_sites() {
    clean_and_marked(
        "if(S===Math.sin&&C===Math.cos&&T===Math.tan&&R(1.9,-2.5,3e9,.5)=='rgba(1,-2,-1294967296,0.5)'\
         &&R(1,2,3)=='rgba(1,2,3,1)'&&R(0,0,0,null)=='rgba(0,0,0,null)'&&x===c.getContext('2d')\
         &&c.width==1920&&c.height==1080&&window===globalThis) x.fillRect(0,0,1,1)",
        1,
    );
}

#[test]
fn implicit_globals_persist_across_frames() {
    clean_and_marked(
        "if(frame==1)q=7;else if(q==7&&globalThis.q==7)x.fillRect(0,0,1,1)",
        2,
    );
}

#[test]
fn properties_of_u_persist_and_u_is_the_function() {
    let code = "u.n=(u.n|0)+1;u[u.n]=t;if(u.n==3&&typeof u=='function'&&u[2]>0)x.fillRect(0,0,1,1)";
    clean_and_marked(code, 3);
    let (_, x) = frames(code, 2);
    assert_eq!(alpha(&x, 0, 0), 0, "not before the third call");
}

#[test]
fn frame_is_n_plus_one_and_t_is_the_sites_clock() {
    let (d, x) = frames(
        "x.fillRect(frame,0,1,1);if(t==(frame-1)/60+(frame>1?1e-6:0)&&(t*60|0)==frame-1&&time===t)x.fillRect(frame,1,1,1)",
        3,
    );
    assert_eq!(d.last_error(), None);
    for f in 1..=3 {
        assert_eq!(alpha(&x, f, 0), 255, "frame {f}");
        assert_eq!(alpha(&x, f, 1), 255, "t of frame {f}");
    }
    assert_eq!(alpha(&x, 0, 0), 0);
    assert_eq!(alpha(&x, 4, 0), 0);
}

#[test]
fn with_x_finds_methods_and_properties() {
    let (d, x) = frames(
        "with(x){fillStyle='#f00';lineWidth=3;globalAlpha=1;fillRect(0,0,2,2);beginPath();rect(4,0,2,2);fill()}\
         if(x.lineWidth!=3||x.fillStyle!='#ff0000'||typeof lineWidth!='undefined')throw Error('leaked')",
        1,
    );
    assert_eq!(d.last_error(), None);
    let p = x.pixmap().unwrap().pixel(1, 1).unwrap();
    assert_eq!((p.red(), p.green(), p.alpha()), (255, 0, 255));
    assert_eq!(alpha(&x, 5, 1), 255);
}

/// Packs ASCII code two characters to a UTF-16 unit, as dweeters do.
fn pack(code: &str) -> String {
    let mut b: Vec<u8> = code.bytes().collect();
    if b.len() % 2 == 1 {
        b.push(b' ');
    }
    let packed: String = b
        .chunks(2)
        .map(|p| char::from_u32(((p[0] as u32) << 8) | p[1] as u32).unwrap())
        .collect();
    format!("eval(unescape(escape`{packed}`.replace(/u(..)/g,'$1%')))")
}

#[test]
fn unicode_packed_dweets_unpack_and_run() {
    let inner = "for(i=0;i<9;i++)x.fillRect(i*2,0,1,1);u.k=(u.k|0)+1";
    let packed = pack(inner);
    assert!(
        !packed.contains("fillRect"),
        "the code is hidden in the packing"
    );
    let (d, x) = frames(&packed, 2);
    assert_eq!(d.last_error(), None);
    for i in 0..9 {
        assert_eq!(alpha(&x, i * 2, 0), 255);
        assert_eq!(alpha(&x, i * 2 + 1, 0), 0);
    }
}

#[test]
fn reassigning_u_in_the_body_keeps_the_dweet_running() {
    // The site compiles inside a function, so `u` in the body is a local binding, not window.u.
    let (d, x) = frames("x.fillRect(frame,0,1,1);for(u=v=0;u<2;u++);", 3);
    assert_eq!(d.last_error(), None);
    assert_eq!(alpha(&x, 3, 0), 255, "the third call ran");
    // A global u that is not a function fails as V8 says it.
    let (d, _) = frames("globalThis.u=5", 2);
    assert_eq!(
        d.last_error().unwrap().message,
        "TypeError: u is not a function"
    );
}

#[test]
fn a_body_new_function_rejects_runs_in_the_function_u_form() {
    // Valid only inside `function u(t) {\n...\n}`: the body closes u early and opens a block.
    clean_and_marked("x.fillRect(0,0,1,1)}{", 1);
}

fn mulberry32(seed: u32, n: usize) -> Vec<f64> {
    let mut a = seed;
    (0..n)
        .map(|_| {
            a = a.wrapping_add(0x6D2B79F5);
            let mut t = (a ^ (a >> 15)).wrapping_mul(1 | a);
            t = (t.wrapping_add((t ^ (t >> 7)).wrapping_mul(61 | t))) ^ t;
            ((t ^ (t >> 14)) as f64) / 4294967296.0
        })
        .collect()
}

#[test]
fn math_random_is_seeded_mulberry32() {
    let code = "throw [Math.random(),Math.random(),Math.random()].join()";
    for seed in [0u32, 1, 12345] {
        let opts = JsOptions {
            seed,
            ..Default::default()
        };
        let (d, _) = frames_with(code, 1, opts);
        let want: Vec<String> = mulberry32(seed, 3)
            .into_iter()
            .map(js_number_to_string)
            .collect();
        assert_eq!(
            d.last_error().unwrap().message,
            want.join(","),
            "seed {seed}"
        );
    }
    let (a, _) = frames_with(code, 1, JsOptions::default());
    let (b, _) = frames_with(
        code,
        1,
        JsOptions {
            seed: 1,
            ..Default::default()
        },
    );
    assert_ne!(a.last_error(), b.last_error());
}

#[test]
fn a_js_dweet_runs_under_the_runner() {
    let d = JsDweet::new("x.fillRect(frame*2,0,1,1)", JsOptions::default()).unwrap();
    let mut r = Runner::new(Box::new(d));
    r.run_to(3, |f| assert!(f.error.is_none()));
    let p = r.context().pixmap().unwrap();
    assert_eq!(p.pixel(6, 0).unwrap().alpha(), 255);
    assert_eq!(p.pixel(8, 0).unwrap().alpha(), 0);
    assert_eq!(r.status(), None);
    let _ = JsErrorKind::Syntax;
}

#[test]
fn mouse_events_reach_the_handlers_and_may_draw() {
    use dweet::{PointerEvent, PointerKind};
    let (mut d, mut x) = frames(
        "if(frame==1){c.onmousemove=e=>x.fillRect(e.clientX,e.offsetY,1,1);onclick=e=>u.clicked=e.button+1;\
         c.addEventListener('mousedown',e=>{u.down=e.buttons})} if(u.clicked==1&&u.down==1)x.fillRect(0,0,1,1)",
        1,
    );
    let ev = |kind, x: f64, y: f64, buttons| PointerEvent {
        kind,
        x,
        y,
        button: 0,
        buttons,
    };
    d.pointer_event(&ev(PointerKind::Move, 5.0, 6.0, 0), &mut x);
    assert_eq!(alpha(&x, 5, 6), 255, "the move handler drew");
    d.pointer_event(&ev(PointerKind::Down, 5.0, 6.0, 1), &mut x);
    d.pointer_event(&ev(PointerKind::Up, 5.0, 6.0, 0), &mut x);
    assert_eq!(alpha(&x, 0, 0), 0);
    x.set_frame(2);
    d.frame(dweet::clock::t_of(1), &mut x);
    assert_eq!(d.last_error(), None);
    assert_eq!(alpha(&x, 0, 0), 255, "click and mousedown were seen");
}

#[test]
fn web_audio_nodes_connect_and_play_nothing() {
    // The 13653 pattern: an oscillator whose frequency is set, connected and started each frame.
    clean_and_marked(
        "a=new AudioContext;o=a.createOscillator();q=o.frequency.value=1e3/3;g=a.createGain();\
         g.gain.setValueAtTime(.5,a.currentTime);o.connect(g).connect(a.destination);o.start();\
         o.frequency.value==Math.fround(1e3/3)&&q==1e3/3&&o.type=='sine'&&\
         new webkitAudioContext().sampleRate==48e3&&x.fillRect(0,0,1,1)",
        3,
    );
    // A source starts once, as in Chrome (13653 calls start every frame: the error of frame 1 on).
    let (d, _) = frames("t||(o=new AudioContext().createOscillator());o.start()", 2);
    let e = d.last_error().expect("the second start throws");
    assert!(
        e.message.starts_with(
            "InvalidStateError: Failed to execute 'start' on 'AudioScheduledSourceNode'"
        ),
        "{e:?}"
    );
    // What it does not make is a missing API, as before.
    let (d, _) = frames("new AudioContext().createBufferSource()", 1);
    assert_eq!(
        d.last_error().map(|e| e.kind),
        Some(JsErrorKind::MissingApi),
        "{:?}",
        d.last_error()
    );
}
