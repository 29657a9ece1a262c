//! `squares`: thirty round-cornered squares, each turned and shrunk from the last, winding and unwinding.
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 139 characters.

use crate::{registry::Entry, Context, S};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "c.width|=0;with(x){translate(960,540);lineJoin='round';lineWidth=40;for(i=30;i--;strokeRect(-500,-500,1e3,1e3))rotate(S(t)/5),scale(.9,.9)}";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    x.set_canvas_width(x.canvas_width() as f64); // c.width|=0
    x.translate(960.0, 540.0); // translate(960,540)
    x.set_line_join("round"); // lineJoin='round'
    x.set_line_width(40.0); // lineWidth=40 (scaled down with each square)
    for _ in 0..30 {
        // the loop body, then its update expression strokeRect(...)
        x.rotate(S(t) / 5.0); // rotate(S(t)/5)
        x.scale(0.9, 0.9); // scale(.9,.9)
        x.stroke_rect(-500.0, -500.0, 1e3, 1e3); // strokeRect(-500,-500,1e3,1e3)
    }
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "squares",
    description:
        "thirty round-cornered squares, each turned and shrunk from the last, winding and unwinding",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
