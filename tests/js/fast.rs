//! The native fast paths of the hot context methods (src/js/fast.rs) and the style cache keep
//! the wrappers' behaviour: Chrome's errors in the same order, ToNumber with `valueOf` called
//! once per argument and only after the count check, natives' `name`/`length`, a `valueOf`
//! that draws, and styles that fail to parse leaving the old one.
#![cfg(feature = "js")]

use dweet::js::{JsDweet, JsOptions};
use dweet::{Context, Dweet};

fn js(code: &str) -> (JsDweet, Context) {
    let mut d = JsDweet::new(code, JsOptions::default()).expect("engine starts");
    let mut x = Context::new();
    x.set_frame(1);
    d.frame(0.0, &mut x);
    (d, x)
}

fn error(code: &str) -> String {
    let (d, _) = js(code);
    d.last_error()
        .unwrap_or_else(|| panic!("{code} should throw"))
        .message
        .clone()
}

fn clean(code: &str) -> Context {
    let (d, x) = js(code);
    assert_eq!(d.last_error(), None, "{code}");
    x
}

fn pixels(x: &Context) -> Vec<u8> {
    x.pixmap().map(|p| p.data().to_vec()).unwrap_or_default()
}

#[test]
fn errors_are_chromes_and_come_in_the_wrappers_order() {
    let ctx = "CanvasRenderingContext2D";
    assert_eq!(
        error("x.arc(0,0,1)"),
        format!("TypeError: Failed to execute 'arc' on '{ctx}': 5 arguments required, but only 3 present.")
    );
    assert_eq!(
        error("x.lineTo(1)"),
        format!("TypeError: Failed to execute 'lineTo' on '{ctx}': 2 arguments required, but only 1 present.")
    );
    assert_eq!(
        error("x.rotate()"),
        format!("TypeError: Failed to execute 'rotate' on '{ctx}': 1 argument required, but only 0 present.")
    );
    assert_eq!(
        error("x.arc(0,0,-2.5,0,1)"),
        format!("IndexSizeError: Failed to execute 'arc' on '{ctx}': The radius provided (-2.5) is negative.")
    );
    // The IndexSizeError is a DOMException, as in Chrome.
    clean("try{x.arc(0,0,-1,0,1)}catch(e){if(!(e instanceof DOMException)||e.name!='IndexSizeError')throw e}");
    // A non-finite argument skips the radius check and draws nothing.
    clean("x.arc(NaN,0,-1,0,1);x.arc(0,0,-1,0,Infinity)");
    for code in [
        "f=x.fillRect;f(0,0,1,1)",
        "x.fillRect.call(Object.create(x),0,0,1,1)",
        "x.arc.call(c,0,0,1,0,1)",
        "x.beginPath.call(undefined)",
    ] {
        assert_eq!(error(code), "TypeError: Illegal invocation", "{code}");
    }
    // A BigInt cannot become a number: a TypeError, nothing drawn.
    let (d, x) = js("x.fillRect(0,0,9,9n)");
    assert!(
        d.last_error().unwrap().message.starts_with("TypeError"),
        "{:?}",
        d.last_error()
    );
    assert!(pixels(&x).iter().all(|&b| b == 0));
}

#[test]
fn arguments_convert_once_in_order_after_the_count_check() {
    clean(
        "o=[];v=k=>({valueOf(){o.push(k);return 20}});x.fillRect(v(1),v(2),v(3),v(4),v(5));\
         if(o+''!='1,2,3,4')throw 'order '+o;\
         try{x.fillRect(v(6),v(7))}catch(e){}if(o.length!=4)throw 'converted before the count check '+o;\
         x.arc(v(8),v(9),v(10),0,7,{valueOf(){throw 'ccw is a boolean, not a number'}});\
         if(o+''!='1,2,3,4,8,9,10')throw 'arc '+o",
    );
    // A valueOf that itself draws (the canvas is borrowed only after the conversions).
    let x = clean("x.fillRect({valueOf(){x.fillRect(0,0,5,5);return 10}},0,5,5)");
    let mut want = Context::new();
    want.fill_rect(0.0, 0.0, 5.0, 5.0);
    want.fill_rect(10.0, 0.0, 5.0, 5.0);
    assert!(pixels(&x) == pixels(&want));
}

#[test]
fn the_natives_look_like_chromes() {
    clean(
        "if(x.fillRect.length!=4||x.arc.length!=5||x.beginPath.length!=0||x.rotate.length!=1)throw 'length';\
         if(x.fillRect.name!='fillRect'||x.lineTo.name!='lineTo')throw 'name';\
         if(!String(x.fillRect).includes('[native code]'))throw 'toString';\
         if(!Object.keys(Object.getPrototypeOf(x)).includes('fillRect'))throw 'enumerable';\
         if(x.hasOwnProperty('fillRect'))throw 'own';\
         x.fillRect=0;if(x.fillRect!==0)throw 'writable'",
    );
}

#[test]
fn with_x_and_golfed_aliases_draw_what_the_port_draws() {
    let x = clean(
        "with(x){beginPath();moveTo(10,10);lineTo(90,40);arc(50,50,20,0,7);closePath();fill();stroke();\
         translate(5,5);rotate(.1);scale(2,1);rect(0,0,9,9);fill();strokeRect(20,20,9,9);clearRect(0,0,3,3)}\
         for(k in x)x[k[0]+k[6]]=x[k];x.fc(100,100,5,5)",
    );
    let mut w = Context::new();
    w.begin_path();
    w.move_to(10.0, 10.0);
    w.line_to(90.0, 40.0);
    w.arc(50.0, 50.0, 20.0, 0.0, 7.0, false);
    w.close_path();
    w.fill();
    w.stroke();
    w.translate(5.0, 5.0);
    w.rotate(0.1);
    w.scale(2.0, 1.0);
    w.rect(0.0, 0.0, 9.0, 9.0);
    w.fill();
    w.stroke_rect(20.0, 20.0, 9.0, 9.0);
    w.clear_rect(0.0, 0.0, 3.0, 3.0);
    w.fill_rect(100.0, 100.0, 5.0, 5.0);
    assert!(pixels(&x) == pixels(&w), "pixels differ");
}

#[test]
fn cached_styles_give_what_parsing_gives() {
    // Ten distinct strings (more than the cache holds), invalid ones between, repeated.
    let mut code = String::new();
    let mut want = Context::new();
    let styles = [
        "red",
        "bogus",
        "#0f0",
        "hsl(200,50%,50%)",
        "rgba(1,2,3,.5)",
        "nope(",
        "blue",
        "#123",
        "hsl(9 90% 50%)",
        "white",
        "RED",
        "#0f0",
    ];
    for round in 0..3 {
        for (i, s) in styles.iter().enumerate() {
            let y = (round * styles.len() + i) as f64 * 4.0;
            code.push_str(&format!("x.fillStyle='{s}';x.strokeStyle='{s}';x.fillRect(0,{y},9,3);x.strokeRect(20,{y},9,3);"));
            want.set_fill_style(*s);
            want.set_stroke_style(*s);
            want.fill_rect(0.0, y, 9.0, 3.0);
            want.stroke_rect(20.0, y, 9.0, 3.0);
        }
    }
    let x = clean(&code);
    assert!(pixels(&x) == pixels(&want), "pixels differ");
    assert_eq!(x.state(), want.state());
}
