//! `tiles`: 99 translucent tiles spinning in place, each drawn between save() and restore().
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 137 characters.

use crate::{registry::Entry, Context};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "with(x){clearRect(0,0,2e3,2e3);globalAlpha=.8;for(i=99;i--;restore())save(),translate(i%11*190,i*12),rotate(t+i),fillRect(-50,-50,99,99)}";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    x.clear_rect(0.0, 0.0, 2e3, 2e3); // clearRect(0,0,2e3,2e3)
    x.set_global_alpha(0.8); // globalAlpha=.8
    for i in (0..99).rev() {
        let i = i as f64;
        x.save(); // save()
        x.translate(i % 11.0 * 190.0, i * 12.0); // translate(i%11*190,i*12)
        x.rotate(t + i); // rotate(t+i)
        x.fill_rect(-50.0, -50.0, 99.0, 99.0); // fillRect(-50,-50,99,99)
        x.restore(); // the update: restore()
    }
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "tiles",
    description: "99 translucent tiles spinning in place, each drawn between save() and restore()",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
