//! The bindings of `shadowColor`, `shadowBlur`, `shadowOffsetX/Y` and `filter`: getters and
//! setters as Chrome's (invalid values ignored, strings kept as set), save/restore, and the
//! same pixels as the Rust port's calls.
#![cfg(feature = "js")]

use dweet::js::{JsDweet, JsOptions};
use dweet::{Context, Dweet};

/// One frame of `code` on a fresh canvas; panics if it throws.
fn js(code: &str) -> Context {
    let mut d = JsDweet::new(code, JsOptions::default()).expect("engine starts");
    let mut x = Context::new();
    x.set_frame(1);
    d.frame(0.0, &mut x);
    assert_eq!(d.last_error(), None, "{code}");
    assert!(
        d.missing_apis().is_empty(),
        "{code}: {:?}",
        d.missing_apis()
    );
    x
}

/// Runs `code`, which throws (with the message) when a check fails.
fn check(code: &str) {
    js(code);
}

#[test]
fn shadow_getters_and_setters() {
    check(
        "function eq(a,b){if(a!==b)throw new Error(a+' !== '+b)}\
         eq(x.shadowColor,'rgba(0, 0, 0, 0)');eq(x.shadowBlur,0);eq(x.shadowOffsetX,0);eq(x.shadowOffsetY,0);\
         x.shadowColor='red';eq(x.shadowColor,'#ff0000');\
         x.shadowColor='bogus';eq(x.shadowColor,'#ff0000');\
         x.shadowColor='rgba(1,2,3,.5)';eq(x.shadowColor,'rgba(1, 2, 3, 0.5)');\
         x.shadowBlur=5;x.shadowBlur=-3;x.shadowBlur=NaN;x.shadowBlur=Infinity;eq(x.shadowBlur,5);\
         x.shadowBlur='7';eq(x.shadowBlur,7);\
         x.shadowOffsetX=-4.5;x.shadowOffsetX=Infinity;eq(x.shadowOffsetX,-4.5);\
         x.shadowOffsetY='2';x.shadowOffsetY=NaN;eq(x.shadowOffsetY,2);\
         x.save();x.shadowBlur=1;x.shadowColor='#fff';x.shadowOffsetX=0;x.restore();\
         eq(x.shadowBlur,7);eq(x.shadowColor,'rgba(1, 2, 3, 0.5)');eq(x.shadowOffsetX,-4.5);\
         c.width=c.width;eq(x.shadowBlur,0);eq(x.shadowColor,'rgba(0, 0, 0, 0)')",
    );
}

#[test]
fn filter_getter_and_setter() {
    check(
        "function eq(a,b){if(a!==b)throw new Error(JSON.stringify(a)+' !== '+b)}\
         eq(x.filter,'none');x.filter='blur(4px)';eq(x.filter,'blur(4px)');\
         x.filter='';x.filter='bogus(1)';x.filter='inherit';x.filter='blur(-1px)';eq(x.filter,'blur(4px)');\
         x.filter='  invert(1)  ';eq(x.filter,'  invert(1)  ');\
         x.save();x.filter='none';eq(x.filter,'none');x.restore();eq(x.filter,'  invert(1)  ');\
         x.filter='blur(5px)contrast(1%)';eq(x.filter,'blur(5px)contrast(1%)')",
    );
}

#[test]
fn shadowed_drawing_matches_the_port() {
    let got = js("x.shadowColor='#0af';x.shadowBlur=30;x.shadowOffsetY=9;\
         for(i=0;i++<9;)x.fillRect(100*i,200,50,80);\
         x.rotate(.2);x.lineWidth=5;x.strokeRect(300,400,90,40);\
         x.beginPath();x.arc(900,600,50,0,6);x.fill()");
    let mut want = Context::new();
    want.set_frame(1);
    want.set_shadow_color("#0af");
    want.set_shadow_blur(30.0);
    want.set_shadow_offset_y(9.0);
    for i in 1..10 {
        want.fill_rect(100.0 * i as f64, 200.0, 50.0, 80.0);
    }
    want.rotate(0.2);
    want.set_line_width(5.0);
    want.stroke_rect(300.0, 400.0, 90.0, 40.0);
    want.begin_path();
    want.arc(900.0, 600.0, 50.0, 0.0, 6.0, false);
    want.fill();
    assert_eq!(got.state(), want.state());
    assert_eq!(got.pixmap().unwrap().data(), want.pixmap().unwrap().data());
    // And the shadow is there: blue-ish below the first rect, where no rect is.
    let p = got.pixmap().unwrap().pixel(125, 285).unwrap();
    assert!(p.alpha() > 100 && p.blue() > p.red(), "{p:?}");
}

#[test]
fn filtered_drawing_matches_the_port() {
    let got = js(
        "x.fillStyle='#f00';x.filter='invert(1) blur(2px)';x.fillRect(10,10,50,50);\
         x.filter='none';x.fillRect(100,10,50,50);x.drawImage(c,0,100)",
    );
    let mut want = Context::new();
    want.set_fill_style("#f00");
    want.set_filter("invert(1) blur(2px)");
    want.fill_rect(10.0, 10.0, 50.0, 50.0);
    want.set_filter("none");
    want.fill_rect(100.0, 10.0, 50.0, 50.0);
    want.draw_image(0.0, 100.0);
    assert_eq!(got.pixmap().unwrap().data(), want.pixmap().unwrap().data());
    let p = got.pixmap().unwrap().pixel(35, 35).unwrap();
    assert_eq!(
        (p.red(), p.green(), p.blue(), p.alpha()),
        (0, 255, 255, 255)
    );
    let q = got.pixmap().unwrap().pixel(125, 35).unwrap();
    assert_eq!((q.red(), q.alpha()), (255, 255));
}
