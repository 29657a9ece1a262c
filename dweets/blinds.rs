//! `blinds`: venetian blinds: twenty rect() slats opening and closing, filled with a turning hsl colour and outlined in rgb navy.
//!
//! One of the project's own dweets (issue 2): the JavaScript as it runs on dwitter.net, and
//! beside it the port, call for call with the same arguments in the same order. The JS is
//! 135 characters.

use crate::{jsnum::js_number_to_string as js, registry::Entry, Context, S};

/// The dweet as it runs on dwitter.net.
pub const JS: &str = "c.width|=0;with(x){for(i=20;i--;)rect(0,i*60,2e3,S(t+i)*30);fillStyle=`hsl(${t*60},80%,50%)`;fill();strokeStyle='rgb(0,0,40)';stroke()}";

/// The port: the same calls, in the same order.
pub fn frame(t: f64, x: &mut Context) {
    x.set_canvas_width(x.canvas_width() as f64); // c.width|=0
    for i in (0..20).rev() {
        let i = i as f64;
        x.rect(0.0, i * 60.0, 2e3, S(t + i) * 30.0); // rect(0,i*60,2e3,S(t+i)*30)
    }
    x.set_fill_style(format!("hsl({},80%,50%)", js(t * 60.0))); // fillStyle=`hsl(${t*60},80%,50%)`
    x.fill();
    x.set_stroke_style("rgb(0,0,40)"); // strokeStyle='rgb(0,0,40)'
    x.stroke();
}

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "blinds",
    description: "venetian blinds: twenty rect() slats opening and closing, filled with a turning hsl colour and outlined in rgb navy",
    js: JS,
    build: |_| Ok(Box::new(frame)),
};
