//! Capture frames of a dweet headless, as a test or a script would.
//!
//! Run with `cargo run --example headless_capture`. Writes `out/spiral-000060.png` (the site's
//! 1920x1080 view) and prints its path; running it again writes the same bytes.

use dweet::{capture, Context, Runner, C, R, S};

fn main() -> anyhow::Result<()> {
    // for(i=99;i--;x.fillRect(960+S(i+t)*i*4,540+C(i+t)*i*4,20,20))x.fillStyle=R(i*2,99,255-i*2)
    let spiral = |t: f64, x: &mut Context| {
        x.set_canvas_width(1920.0);
        for i in (0..99).rev() {
            let i = i as f64;
            x.set_fill_style(R(i * 2.0, 99.0, 255.0 - i * 2.0, None));
            x.fill_rect(
                960.0 + S(i + t) * i * 4.0,
                540.0 + C(i + t) * i * 4.0,
                20.0,
                20.0,
            );
        }
    };
    let mut runner = Runner::new(Box::new(spiral));
    let paths = capture(&mut runner, "spiral", &[60], "out".as_ref(), false, |_| {})?;
    for p in paths {
        println!("{}", p.display());
    }
    Ok(())
}
