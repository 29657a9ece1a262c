//! The window title: the dweet, its clock, the meters, and what went wrong.
//!
//! The title is the window's only text, so it carries what the site shows around a dweet: the
//! clock (`t` and the frame), a frames-per-second readout like the site's stats panel, the time
//! spent in `u`, the dweet's own status line (the photon dweet shows its photon count and
//! error there), and the error message the site would print under the dweet. It is one line,
//! and a long message is cut so window managers do not choke on it.

/// The most characters of a dweet's status or error shown in the title.
pub const MAX_MESSAGE_CHARS: usize = 160;

/// What the title shows.
#[derive(Debug, Clone, Default)]
pub struct TitleInfo<'a> {
    /// The dweet's registry name.
    pub name: &'a str,
    /// The `t` of the last call of `u`.
    pub t: f64,
    /// The number of the last call, from 0, as `dweet capture --frames` counts frames and S
    /// names its file (the dweet's `frame` global was one more; `t` is this over 60).
    pub frame: u64,
    /// Shown frames per second, once measured.
    pub fps: Option<f64>,
    /// Milliseconds spent in `u` per shown frame, once measured.
    pub u_ms: Option<f64>,
    /// Calls of `u` per shown frame (1 unless fast-forwarding).
    pub speed: u32,
    /// Whether `u` is paused.
    pub paused: bool,
    /// The dweet's own status line.
    pub status: Option<&'a str>,
    /// An error or time-out message.
    pub message: Option<&'a str>,
}

/// The title text: `dweet NAME | t=1.250 | frame 75 | 60 fps | u 0.42 ms | ...`.
pub fn format_title(i: &TitleInfo) -> String {
    let mut parts = vec![
        format!("dweet {}", i.name),
        format!("t={:.3}", i.t),
        format!("frame {}", i.frame),
    ];
    if i.paused {
        parts.push("paused".into());
    } else if let Some(fps) = i.fps {
        parts.push(format!("{fps:.0} fps"));
    }
    if let Some(ms) = i.u_ms {
        parts.push(format!("u {ms:.2} ms"));
    }
    if i.speed > 1 {
        parts.push(format!("x{} speed", i.speed));
    }
    if let Some(s) = i.status.map(one_line).filter(|s| !s.is_empty()) {
        parts.push(s);
    }
    if let Some(m) = i.message.map(one_line).filter(|s| !s.is_empty()) {
        parts.push(m);
    }
    parts.join(" | ")
}

/// A message as one line of at most [`MAX_MESSAGE_CHARS`] characters.
pub fn one_line(s: &str) -> String {
    let s = crate::output::shorten(s, 4 * MAX_MESSAGE_CHARS);
    let flat: String = s
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .chars()
        .filter(|c| !c.is_control())
        .collect();
    if flat.chars().count() <= MAX_MESSAGE_CHARS {
        return flat;
    }
    let mut cut: String = flat.chars().take(MAX_MESSAGE_CHARS - 3).collect();
    cut.push_str("...");
    cut
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn running_title_shows_clock_and_meters() {
        let t = format_title(&TitleInfo {
            name: "default",
            t: 1.25,
            frame: 75,
            fps: Some(59.6),
            u_ms: Some(0.4234),
            speed: 1,
            ..Default::default()
        });
        assert_eq!(t, "dweet default | t=1.250 | frame 75 | 60 fps | u 0.42 ms");
    }

    #[test]
    fn paused_fast_status_and_error() {
        let t = format_title(&TitleInfo {
            name: "photon",
            t: 0.05,
            frame: 3,
            fps: Some(60.0),
            u_ms: None,
            speed: 8,
            paused: true,
            status: Some("1.2M photons, err 3.1%"),
            message: Some("Frame timed out, paused dweet."),
        });
        assert_eq!(
            t,
            "dweet photon | t=0.050 | frame 3 | paused | x8 speed | 1.2M photons, err 3.1% | Frame timed out, paused dweet."
        );
    }

    #[test]
    fn messages_are_one_short_line() {
        assert_eq!(
            one_line("index out of bounds:\n  the len is 3\t"),
            "index out of bounds: the len is 3"
        );
        let long = "x".repeat(1000);
        let cut = one_line(&long);
        assert_eq!(cut.chars().count(), MAX_MESSAGE_CHARS);
        assert!(cut.ends_with("..."));
        let t = format_title(&TitleInfo {
            name: "d",
            message: Some("a\nb"),
            status: Some("  "),
            ..Default::default()
        });
        assert_eq!(t, "dweet d | t=0.000 | frame 0 | a b");
    }
}
