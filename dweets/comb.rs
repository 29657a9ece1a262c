//! `comb`: forty round-capped strokes swaying from a line, like grass in the wind.
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 128 characters.

use crate::{registry::Entry, Context, C, S};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "c.width|=0;with(x){lineCap='round';lineWidth=30;for(i=40;i--;)moveTo(a=i*48,540),lineTo(a+S(b=t+i/5)*200,540+C(b)*400);stroke()}";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    x.set_canvas_width(x.canvas_width() as f64); // c.width|=0
    x.set_line_cap("round"); // lineCap='round'
    x.set_line_width(30.0); // lineWidth=30
    for i in (0..40).rev() {
        let a = i as f64 * 48.0; // a=i*48
        let b = t + i as f64 / 5.0; // b=t+i/5
        x.move_to(a, 540.0);
        x.line_to(a + S(b) * 200.0, 540.0 + C(b) * 400.0);
    }
    x.stroke(); // one stroke for all forty subpaths
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "comb",
    description: "forty round-capped strokes swaying from a line, like grass in the wind",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
