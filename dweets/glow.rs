//! `glow`: fifty translucent squares added together with 'lighter', brightest where they crowd.
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 132 characters.

use crate::{registry::Entry, Context, C, S};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "c.width|=0;with(x){globalCompositeOperation='lighter';fillStyle='#f415';for(i=50;i--;)fillRect(960+S(t+i)*800,540+C(t*i)*300,99,99)}";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    x.set_canvas_width(x.canvas_width() as f64); // c.width|=0
    x.set_global_composite_operation("lighter");
    x.set_fill_style("#f415"); // #RGBA: (255,68,17) at alpha 0x55
    for i in (0..50).rev() {
        let i = i as f64;
        x.fill_rect(
            960.0 + S(t + i) * 800.0,
            540.0 + C(t * i) * 300.0,
            99.0,
            99.0,
        );
    }
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "glow",
    description:
        "fifty translucent squares added together with 'lighter', brightest where they crowd",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
