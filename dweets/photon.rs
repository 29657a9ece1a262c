//! `photon`: the photon-mapping dweet, rebuilt from its author's write-up
//! (`shared/photon-dweet-writeup.txt`), as JavaScript for dwitter.net and as a Rust port.
//!
//! The JavaScript is [`JS`] (the file `dweets/photon.js`): one line of 348 characters that runs
//! as it is on dwitter.net, using only `u`, `t`, `c`, `x` and `S`. It is the readable long form,
//! not a 140-character dweet: every mechanism the write-up names is in it, spelled out. Laid
//! out, with what each part is:
//!
//! ```js
//! c.width&=i=8320;                 // 1920&8320 = 128: a 128-wide canvas, cleared; 65 rows of it
//! c.style='filter:invert(1';       // black ink shows as light
//! H=_=>(X-1|Z-1)>>7|Y-1>>6         // inside a surface: outside the room (0,129)x(0,65)x(0,129)
//!    ||!((X-40|Z-56)>>5|Y-40>>5);  //   or inside the block (39,72)x(39,65)x(55,88)
//! for(t||(a=b=z=.5);               // the first frame starts the step (a,b,z)
//!     i--;x.fillRect(i&127,i>>7,1,v)){   // pixel i: a 1 x v black rect, v grey by anti-aliasing
//!   for(X=88,Y=12,Z=64,r=0;r<2;)   // a photon from the light; absorbed after 2 landings in a row
//!     X+=a,Y+=b,Z+=z,              // a step: a point in the cube, not a unit vector
//!     H()?(u[k=[~X,~Y,~Z]]|=z,u[k]++,   // landed inside: count its cell in the map on u
//!          r++,a=b,b=z,            // rattle: Y and Z move to X and Y,
//!          z=S(X*1e3+t)*1e4%1)     //   only Z is new: a feedback PRNG of t and X
//!        :r=0;                     // in the air: the run of landings is over
//!   for(p=(i&127)/64-1,q=(i>>7)/64-.5,X=64,Y=32,Z=.5;!H();Z++)X+=p,Y+=q;  // camera ray
//!   v=(u[[~X,~Y,~Z]]/t)**.5/7      // the cell's photons per second, square-rooted
//! }
//! ```
//!
//! The port is [`crate::photon`]: the `dweet` model is this code operation by operation (f64,
//! ToInt32 for `~`, `|` and `>>`, V8's `Math.sin` bit for bit for `S`, the same scene and order), checked
//! against this very file run in Node (`tests/photon/js.rs`); `cube` and `ideal` are cleaner
//! models beside it.

use crate::registry::Entry;

/// The dweet as it runs on dwitter.net.
pub const JS: &str = include_str!("photon.js");

/// The registry entry.
pub const ENTRY: Entry = Entry {
    name: "photon",
    description: "photon mapping by random marching: a lit room and its block converging (--model dweet|cube|ideal|fast)",
    js: JS,
    build: crate::photon::build,
};
