//! `porthole`: a 96-pixel canvas of colour stripes cut to a round porthole by 'destination-in', which clears everything outside the circle.
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 139 characters.

use crate::{registry::Entry, Context, R};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "with(x){for(c.width=i=96;i--;fillRect(i,0,1,54))fillStyle=R(i*3,t*40%99);globalCompositeOperation='destination-in';fill(arc(48,27,25,0,7))}";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    x.set_canvas_width(96.0); // c.width=i=96
    for i in (0..96).rev() {
        let i = i as f64;
        // fillStyle=R(i*3,t*40%99): R's missing blue is undefined, and undefined|0 is 0
        x.set_fill_style(R(i * 3.0, t * 40.0 % 99.0, 0.0, None));
        x.fill_rect(i, 0.0, 1.0, 54.0); // the update: fillRect(i,0,1,54)
    }
    x.set_global_composite_operation("destination-in");
    x.arc(48.0, 27.0, 25.0, 0.0, 7.0, false); // arc(48,27,25,0,7): 7 > 2π, a whole circle
    x.fill(); // fill(undefined) is fill()
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "porthole",
    description: "a 96-pixel canvas of colour stripes cut to a round porthole by 'destination-in', which clears everything outside the circle",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
