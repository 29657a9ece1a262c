//! `seismo`: a 99-pixel canvas scaled up: getImageData/putImageData scroll a tan() skyline, shown through c.style filter and background.
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 139 characters.

use crate::{registry::Entry, Context, T};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "t||(c.width=w=99,c.style.filter='invert(1)',c.style.background='tan');x.putImageData(x.getImageData(-1,0,w,w),0,0);x.fillRect(0,T(t)*9,1,w)";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    let w = 99.0;
    // t||(...): only on the first frame (t is exactly 0 there)
    if t == 0.0 {
        x.set_canvas_width(w); // c.width=w=99: a 99x1080 canvas, its top 99x56 shown
        x.style_mut().set("filter", "invert(1)"); // c.style.filter='invert(1)'
        x.style_mut().set("background", "tan"); // c.style.background='tan'
    }
    // x.putImageData(x.getImageData(-1,0,w,w),0,0): everything one pixel to the right, and
    // column 0 cleared (it comes from x = -1, outside the canvas: transparent)
    if let Some(d) = x.get_image_data(-1.0, 0.0, w, w) {
        x.put_image_data(&d, 0.0, 0.0);
    }
    x.fill_rect(0.0, T(t) * 9.0, 1.0, w); // x.fillRect(0,T(t)*9,1,w): a column under the curve
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "seismo",
    description: "a 99-pixel canvas scaled up: getImageData/putImageData scroll a tan() skyline, shown through c.style filter and background",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
