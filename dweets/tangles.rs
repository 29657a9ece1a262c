//! `tangles`: a real dweet from the site, ported as the guide (docs/porting.md) does it:
//! dwitter.net/d/21637 by erin, 4000 squares on a knot of sines, cosines and tangents, their size
//! falling with the cube of their depth.

use crate::{registry::Entry, Context, C, S, T};

/// The dweet as posted (the corpus keeps its CRLF line ends; the site turns them into LF).
pub const JS: &str = "c.width|=0,w=960\nfor(i=4000;i--;x.fillRect(w+w*X/Z,w-Y/Z*w,s=500/Z/Z/Z,s))\nX=2*C(U=i+t)+C(V=t+i*i),\nY=T(U)+C(V)*T(V)-2,\nZ=S(U)-5";

/// The port. The JavaScript's implicit globals `X`, `Y`, `Z`, `U`, `V`, `s` are locals here:
/// nothing reads them before the loop sets them, and nothing after it.
pub fn frame(t: f64, x: &mut Context) {
    // c.width|=0: assigning the width, even the same one, clears the canvas and its state.
    x.set_canvas_width(x.canvas_width() as f64);
    let w = 960.0;
    // for(i=4000;i--;update)body: the test `i--` runs first, so the body sees 3999 down to 0,
    // and the update (the fillRect) runs after each body.
    for i in (0..4000).rev() {
        let i = i as f64;
        let (u, v) = (i + t, t + i * i);
        let (cx, cy, z) = (2.0 * C(u) + C(v), T(u) + C(v) * T(v) - 2.0, S(u) - 5.0);
        let s = 500.0 / z / z / z; // negative (z is in [-6, -4]): fillRect extends up and left
        x.fill_rect(w + w * cx / z, w - cy / z * w, s, s);
    }
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "tangles",
    description: "a real dweet (d/21637 by erin): 4000 squares on a knot of trig functions",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
