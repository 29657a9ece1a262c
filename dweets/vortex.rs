//! `vortex`: feedback: the canvas redrawn on itself a little larger and turned, every frame, so each new square streams out in a spiral.
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 139 characters.

use crate::{registry::Entry, Context, C, R, S};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "x.setTransform(1.01,.01,-.01,1.01,-4,-15);x.drawImage(c,0,0);x.fillStyle=R(t*40%255,99,200);x.fillRect(960+S(t*3)*500,540+C(t*2)*300,40,40)";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    // x.setTransform(1.01,.01,-.01,1.01,-4,-15): zoom 1% and turn 0.01 rad about (~960, 540)
    x.set_transform(1.01, 0.01, -0.01, 1.01, -4.0, -15.0);
    // x.drawImage(c,0,0): the canvas onto itself (a snapshot), under that transform
    x.draw_image(0.0, 0.0);
    // x.fillStyle=R(t*40%255,99,200)
    x.set_fill_style(R(t * 40.0 % 255.0, 99.0, 200.0, None));
    // x.fillRect(...): still under the zoom transform, as in the JS
    x.fill_rect(
        960.0 + S(t * 3.0) * 500.0,
        540.0 + C(t * 2.0) * 300.0,
        40.0,
        40.0,
    );
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "vortex",
    description: "feedback: the canvas redrawn on itself a little larger and turned, every frame, so each new square streams out in a spiral",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
