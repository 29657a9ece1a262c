//! A new dweet written as a Rust closure, run live in a window.
//!
//! Run with `cargo run --release --example closure_window` (needs a display; with none it says
//! so and names the headless command). The keys are the `dweet run` keys: Space pauses, S saves
//! a screenshot, Esc quits. `-- --frames 120` quits after 120 frames.

use dweet::window::{run_dweet, WindowOptions};
use dweet::{Context, Settings, C, R, S};

fn main() -> std::process::ExitCode {
    let frames = std::env::args()
        .skip_while(|a| a != "--frames")
        .nth(1)
        .and_then(|v| v.parse().ok());
    // c.width|=0;for(i=300;i--;)x.fillStyle=R(i,i/2,255-i,.5),x.fillRect(960+S(i*.1+t)*i*3,540+C(i*.13+t)*i*1.7,40,40)
    let orbit = |t: f64, x: &mut Context| {
        x.set_canvas_width(x.canvas_width() as f64); // c.width|=0: clear
        for i in (0..300).rev() {
            let i = i as f64;
            x.set_fill_style(R(i, i / 2.0, 255.0 - i, 0.5));
            x.fill_rect(
                960.0 + S(i * 0.1 + t) * i * 3.0,
                540.0 + C(i * 0.13 + t) * i * 1.7,
                40.0,
                40.0,
            );
        }
    };
    let opts = WindowOptions {
        name: "orbit".into(),
        settings: Settings::new(),
        frames,
        paused: false,
        screenshot_dir: std::path::PathBuf::from("."),
    };
    match run_dweet(Box::new(orbit), &opts, |e| {
        if let Some(line) = e.stderr_line() {
            eprintln!("{line}");
        }
    }) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("closure_window: {e:#}");
            std::process::ExitCode::from(2)
        }
    }
}
