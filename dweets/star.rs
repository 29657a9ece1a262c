//! `star`: a turning pentagram whose tips are cut to bevels whenever miterLimit = sin(t)+3 drops below their 3.24.
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 128 characters.

use crate::{registry::Entry, Context, C, S};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "c.width|=0;with(x){lineWidth=40;miterLimit=S(t)+3;for(i=5;i--;)lineTo(960+S(a=i*2.513+t)*400,540+C(a)*400);closePath();stroke()}";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    x.set_canvas_width(x.canvas_width() as f64); // c.width|=0: clear and reset
    x.set_line_width(40.0); // lineWidth=40
    x.set_miter_limit(S(t) + 3.0); // miterLimit=S(t)+3: the tips need 1/sin(18°) = 3.24
    for i in (0..5).rev() {
        // for(i=5;i--;): i = 4..0; the first lineTo, on an empty path, is a moveTo
        let a = i as f64 * 2.513 + t;
        x.line_to(960.0 + S(a) * 400.0, 540.0 + C(a) * 400.0);
    }
    x.close_path(); // closePath()
    x.stroke(); // stroke()
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "star",
    description: "a turning pentagram whose tips are cut to bevels whenever miterLimit = sin(t)+3 drops below their 3.24",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
