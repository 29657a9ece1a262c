//! `bubbles`: forty translucent hsla ellipses drifting sideways, all turning together.
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 139 characters.

use crate::{jsnum::js_number_to_string as js, registry::Entry, Context, C, S};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "c.width|=0;with(x){for(i=40;i--;fill())beginPath(fillStyle=`hsla(${i*9},90%,60%,.5)`),ellipse(960+S(t+i)*800,540+C(i*i)*400,i*3,i*2,t,0,7)}";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    x.set_canvas_width(x.canvas_width() as f64); // c.width|=0
    for i in (0..40).rev() {
        let i = i as f64;
        // beginPath(fillStyle=`hsla(${i*9},90%,60%,.5)`): the argument is evaluated first
        x.set_fill_style(format!("hsla({},90%,60%,.5)", js(i * 9.0)));
        x.begin_path();
        // ellipse(960+S(t+i)*800,540+C(i*i)*400,i*3,i*2,t,0,7)
        x.ellipse(
            960.0 + S(t + i) * 800.0,
            540.0 + C(i * i) * 400.0,
            i * 3.0,
            i * 2.0,
            t,
            0.0,
            7.0,
            false,
        );
        x.fill(); // the update: fill()
    }
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "bubbles",
    description: "forty translucent hsla ellipses drifting sideways, all turning together",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
