//! `rain`: slanted rgba streaks falling, each placed with translate/rotate and undone with resetTransform.
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 139 characters.

use crate::{registry::Entry, Context};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "c.width|=0;with(x){fillStyle='rgba(0,99,255,.5)';for(i=99;i--;resetTransform())translate(i*20,(t+i)*400%1e3),rotate(.3),fillRect(0,0,3,60)}";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    x.set_canvas_width(x.canvas_width() as f64); // c.width|=0
    x.set_fill_style("rgba(0,99,255,.5)");
    for i in (0..99).rev() {
        let i = i as f64;
        x.translate(i * 20.0, (t + i) * 400.0 % 1e3); // translate(i*20,(t+i)*400%1e3)
        x.rotate(0.3); // rotate(.3)
        x.fill_rect(0.0, 0.0, 3.0, 60.0); // fillRect(0,0,3,60)
        x.reset_transform(); // the update: resetTransform()
    }
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "rain",
    description: "slanted rgba streaks falling, each placed with translate/rotate and undone with resetTransform",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
