//! The real-window test: `dweet run` in a real X server (Xvfb), driven with xdotool, its
//! screen read back with xwd.
//!
//! It checks what a user sees: the window opens and shows the site's frame letterboxed over
//! white (the X server's pixels, compared with the library's own rendering and with where the
//! default dweet's bars must be), S saves a PNG whose pixels match a headless capture of the
//! same frame, keys pressed in a burst are all applied in order, the window survives resizes
//! to 1x1 and past the screen's size and an unmap/map (what a minimise does without a window
//! manager), and Esc quits with exit code 0; and that a JavaScript dweet's mouse handlers
//! (`c.onmousemove`, `onclick`) get the real pointer. Without X it checks that `dweet run` says so in
//! one line naming `dweet capture`, and does not panic.
//!
//! The X server: `DISPLAY` if set (`.ci/run` starts Xvfb on :99), otherwise an Xvfb started
//! here on a free display. Where neither works, or xdotool/xwd are missing, the window test is
//! skipped with a printed reason, unless `DWEET_REQUIRE_WINDOW=1` (set by `.ci/run`), where it
//! fails instead.
//!
//! Built only with the `window` feature (a headless-only build has no `dweet run` window).
#![cfg(feature = "window")]

use dweet::display::{blit_letterboxed, letterbox, render_frame};
use dweet::Runner;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_dweet");

/// Stops and reaps a child process when dropped, so a failing test leaves nothing running:
/// SIGTERM first (Xvfb then removes its lock and socket), SIGKILL if it lingers.
struct Reap(Child);
impl Drop for Reap {
    fn drop(&mut self) {
        if let Ok(None) = self.0.try_wait() {
            let pid = self.0.id().to_string();
            let _ = Command::new("kill").args(["-TERM", &pid]).status();
            let until = Instant::now() + Duration::from_secs(5);
            while matches!(self.0.try_wait(), Ok(None)) && Instant::now() < until {
                std::thread::sleep(Duration::from_millis(20));
            }
        }
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// A directory removed when dropped.
struct TempDir(PathBuf);
impl TempDir {
    fn new(tag: &str) -> Self {
        let d = std::env::temp_dir().join(format!("dweet-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }
}
impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Holds the window tests to one at a time: they may share one X server (`.ci/run`'s :99), whose
/// keyboard focus and pointer are global, so two at once would take each other's keys and clicks.
fn one_window_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner()) // a failed test must not fail the next
}

/// An X server to talk to: its `DISPLAY` name, and the Xvfb if this test started it.
struct XServer {
    display: String,
    _xvfb: Option<Reap>,
}

fn on_path(tool: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(tool).is_file()))
}

/// Skips (printing why) or, under `DWEET_REQUIRE_WINDOW=1`, fails.
fn unavailable(reason: &str) -> Option<XServer> {
    if std::env::var("DWEET_REQUIRE_WINDOW").as_deref() == Ok("1") {
        panic!("the real-window test cannot run: {reason} (DWEET_REQUIRE_WINDOW=1 requires it)");
    }
    eprintln!("skipping the real-window test: {reason}");
    None
}

/// The X server to use, or `None` (after printing why) when there is none to be had.
fn x_server() -> Option<XServer> {
    for tool in ["xdotool", "xwd", "xlogo"] {
        if !on_path(tool) {
            return unavailable(&format!(
                "`{tool}` is not installed (apt-get install xdotool x11-apps)"
            ));
        }
    }
    if let Some(d) = std::env::var("DISPLAY").ok().filter(|d| !d.is_empty()) {
        return match xdo(&d, &["getdisplaygeometry"]) {
            Ok(_) => Some(XServer {
                display: d,
                _xvfb: None,
            }),
            Err(e) => unavailable(&format!("DISPLAY={d} does not answer: {e}")),
        };
    }
    if !on_path("Xvfb") {
        return unavailable("DISPLAY is not set and Xvfb is not installed (apt-get install xvfb)");
    }
    // -displayfd: Xvfb picks a free display and writes its number once it accepts clients.
    // -noreset: by default the server resets when its last client leaves, and refuses
    // connections meanwhile, which races with the dweet connecting after an xdotool call.
    let child = Command::new("Xvfb")
        .args([
            "-displayfd",
            "1",
            "-screen",
            "0",
            "1920x1080x24",
            "-nolisten",
            "tcp",
            "-noreset",
        ])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn();
    let mut child = match child {
        Ok(c) => Reap(c),
        Err(e) => return unavailable(&format!("cannot start Xvfb: {e}")),
    };
    let out = child.0.stdout.take().unwrap();
    let (tx, rx) = channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = BufReader::new(out).read_line(&mut line);
        let _ = tx.send(line);
    });
    let display = match rx.recv_timeout(Duration::from_secs(20)) {
        Ok(n) if n.trim().parse::<u32>().is_ok() => format!(":{}", n.trim()),
        _ => return unavailable("Xvfb did not start within 20 s"),
    };
    // It said it is ready; make sure a client really gets in before the test starts.
    let until = Instant::now() + Duration::from_secs(10);
    while let Err(e) = xdo(&display, &["getdisplaygeometry"]) {
        if Instant::now() > until {
            return unavailable(&format!("Xvfb on {display} does not answer: {e}"));
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    Some(XServer {
        display,
        _xvfb: Some(child),
    })
}

/// Runs xdotool on `display`; its stdout, or what went wrong.
fn xdo(display: &str, args: &[&str]) -> Result<String, String> {
    let out = Command::new("xdotool")
        .args(args)
        .env("DISPLAY", display)
        .output()
        .map_err(|e| format!("cannot run xdotool: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "xdotool {args:?} failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Polls `f` every 50 ms until it gives `Some`, or panics with `what` after `secs`.
fn wait_for<T>(secs: u64, what: &str, mut f: impl FnMut() -> Option<T>) -> T {
    let until = Instant::now() + Duration::from_secs(secs);
    loop {
        if let Some(v) = f() {
            return v;
        }
        assert!(
            Instant::now() < until,
            "timed out after {secs} s waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// A screenshot of the X screen, as `0x00RRGGBB` pixels.
struct Screen {
    width: usize,
    height: usize,
    px: Vec<u32>,
}

impl Screen {
    /// Reads the root window with `xwd` and decodes its ZPixmap (32 bits per pixel).
    fn grab(display: &str) -> Screen {
        let out = Command::new("xwd")
            .args(["-root", "-silent", "-display", display])
            .output()
            .expect("running xwd");
        assert!(
            out.status.success(),
            "xwd failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        Screen::from_xwd(&out.stdout)
    }

    fn from_xwd(d: &[u8]) -> Screen {
        let field = |i: usize| u32::from_be_bytes(d[i * 4..i * 4 + 4].try_into().unwrap()) as usize;
        let (header, format, width, height) = (field(0), field(2), field(4), field(5));
        let (byte_order, bpp, line) = (field(7), field(11), field(12));
        let (rmask, gmask, bmask, ncolors) = (field(14), field(15), field(16), field(19));
        assert_eq!((format, bpp), (2, 32), "expected a 32-bit ZPixmap from xwd");
        let shift = |m: usize| m.trailing_zeros();
        let start = header + ncolors * 12;
        let mut px = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                let b: [u8; 4] = d[start + y * line + x * 4..][..4].try_into().unwrap();
                let v = if byte_order == 0 {
                    u32::from_le_bytes(b)
                } else {
                    u32::from_be_bytes(b)
                } as usize;
                let c = |m: usize| ((v & m) >> shift(m)) as u32;
                px.push((c(rmask) << 16) | (c(gmask) << 8) | c(bmask));
            }
        }
        Screen { width, height, px }
    }

    /// The `w` x `h` region at `(x, y)`, clipped to the screen.
    fn region(&self, x: usize, y: usize, w: usize, h: usize) -> (usize, usize, Vec<u32>) {
        let (w, h) = (w.min(self.width - x), h.min(self.height - y));
        let mut out = Vec::with_capacity(w * h);
        for j in y..y + h {
            out.extend_from_slice(&self.px[j * self.width + x..j * self.width + x + w]);
        }
        (w, h, out)
    }
}

/// What the window must show at `w` x `h` for the runner's canvas: the library's 16:9 view,
/// letterboxed over white.
fn expected_window(r: &Runner, w: u32, h: u32) -> Vec<u32> {
    let (ox, oy, fw, fh) = letterbox(w, h).unwrap();
    let frame = render_frame(r.context(), fw, fh).unwrap();
    let mut buf = vec![0; (w * h) as usize];
    blit_letterboxed(&frame, &mut buf, w, h, (ox, oy));
    buf
}

/// The share of pixels whose channels differ by more than 8.
fn mismatch(a: &[u32], b: &[u32]) -> f64 {
    assert_eq!(a.len(), b.len());
    let ch = |v: u32, s: u32| ((v >> s) & 0xff) as i32;
    let bad = a
        .iter()
        .zip(b)
        .filter(|(p, q)| {
            [0, 8, 16]
                .iter()
                .any(|&s| (ch(**p, s) - ch(**q, s)).abs() > 8)
        })
        .count();
    bad as f64 / a.len().max(1) as f64
}

/// The x ranges of dark runs along row `y` of a `w`-wide image.
fn dark_runs(px: &[u32], w: usize, y: usize) -> Vec<(usize, usize)> {
    let row = &px[y * w..(y + 1) * w];
    let mut runs = Vec::new();
    let mut start = None;
    for (x, &p) in row.iter().chain(std::iter::once(&0xffffff)).enumerate() {
        let dark = (p >> 16 & 0xff) < 128 && (p >> 8 & 0xff) < 128 && (p & 0xff) < 128;
        match (dark, start) {
            (true, None) => start = Some(x),
            (false, Some(s)) => {
                runs.push((s, x));
                start = None;
            }
            _ => {}
        }
    }
    runs
}

/// The running `dweet run` process under test.
struct Live {
    x: String,
    window: String,
    lines: Receiver<String>,
    stderr: Receiver<String>,
    child: Reap,
}

impl Live {
    fn start(x: &XServer, dir: &Path, args: &[&str]) -> Live {
        Live::start_titled(x, dir, args, "^dweet default")
    }

    /// Starts `dweet ARGS` and waits for a visible window whose title matches `title` (a regex).
    fn start_titled(x: &XServer, dir: &Path, args: &[&str], title: &str) -> Live {
        let mut child = Reap(
            Command::new(BIN)
                .args(args)
                .current_dir(dir)
                .env("DISPLAY", &x.display)
                .env_remove("WAYLAND_DISPLAY")
                .env_remove("WAYLAND_SOCKET")
                .stdin(Stdio::null())
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .expect("starting dweet"),
        );
        let (tx, lines) = channel();
        let out = child.0.stdout.take().unwrap();
        std::thread::spawn(move || {
            for l in BufReader::new(out).lines().map_while(Result::ok) {
                let _ = tx.send(l);
            }
        });
        let (etx, stderr) = channel();
        let mut err = child.0.stderr.take().unwrap();
        std::thread::spawn(move || {
            let mut s = String::new();
            let _ = err.read_to_string(&mut s);
            let _ = etx.send(s);
        });
        let d = x.display.clone();
        let window = wait_for(60, "the dweet window to appear", || {
            if let Some(status) = child.0.try_wait().unwrap() {
                let err = stderr
                    .recv_timeout(Duration::from_secs(5))
                    .unwrap_or_default();
                panic!("dweet exited before its window appeared on {d} ({status}): {err}");
            }
            let ids = xdo(&d, &["search", "--onlyvisible", "--name", title]).ok()?;
            ids.lines().next().map(str::to_string)
        });
        let live = Live {
            x: d,
            window,
            lines,
            stderr,
            child,
        };
        live.xdo(&["windowfocus", &live.window]);
        live
    }

    fn xdo(&self, args: &[&str]) -> String {
        xdo(&self.x, args).unwrap()
    }

    fn keys(&self, keys: &[&str]) {
        let mut args = vec!["key", "--delay", "20"];
        args.extend_from_slice(keys);
        self.xdo(&args);
    }

    fn title(&self) -> String {
        self.xdo(&["getwindowname", &self.window])
            .trim()
            .to_string()
    }

    /// The window's position and size on the screen.
    fn geometry(&self) -> (usize, usize, u32, u32) {
        let out = self.xdo(&["getwindowgeometry", "--shell", &self.window]);
        let get = |k: &str| -> usize {
            out.lines()
                .find_map(|l| l.strip_prefix(&format!("{k}=")))
                .and_then(|v| v.trim().parse().ok())
                .unwrap_or_else(|| panic!("no {k} in {out:?}"))
        };
        (
            get("X"),
            get("Y"),
            get("WIDTH") as u32,
            get("HEIGHT") as u32,
        )
    }

    fn resize(&self, w: u32, h: u32) {
        self.xdo(&["windowsize", &self.window, &w.to_string(), &h.to_string()]);
        wait_for(20, &format!("the window to become {w}x{h}"), || {
            {
                let (_, _, gw, gh) = self.geometry();
                (gw, gh) == (w, h)
            }
            .then_some(())
        });
    }

    /// The next line on stdout: a screenshot's path.
    fn saved(&self) -> PathBuf {
        let line = self
            .lines
            .recv_timeout(Duration::from_secs(60))
            .expect("a screenshot path on stdout within 60 s");
        PathBuf::from(line)
    }

    /// Waits until the X server shows `r`'s frame in the window, and returns that screen.
    fn shows(&self, r: &Runner, what: &str) -> Screen {
        let (x, y, w, h) = self.geometry();
        let want = expected_window(r, w, h);
        let mut last = 1.0;
        let until = Instant::now() + Duration::from_secs(30);
        loop {
            let screen = Screen::grab(&self.x);
            let (rw, rh, got) = screen.region(x, y, w as usize, h as usize);
            assert_eq!(
                (rw as u32, rh as u32),
                (w, h),
                "the window must be on screen"
            );
            last = mismatch(&got, &want).min(last);
            if last <= 0.001 {
                return screen;
            }
            assert!(
                Instant::now() < until,
                "{what}: the {w}x{h} window does not show the frame ({:.2}% of pixels differ)",
                last * 100.0
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }

    /// The process's peak resident memory (`VmHWM`), in MiB.
    fn peak_rss_mib(&self) -> u64 {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.0.id()))
            .expect("reading the dweet process's /proc status");
        let kib: u64 = status
            .lines()
            .find_map(|l| l.strip_prefix("VmHWM:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .expect("VmHWM in /proc status");
        kib / 1024
    }

    /// Waits for the process to end; its status and stderr.
    /// Waits for a clean exit and returns every line the child printed on stdout.
    fn lines_until_exit(mut self, secs: u64) -> Vec<String> {
        let lines = std::mem::replace(&mut self.lines, channel().1);
        let (status, err) = self.exit(secs);
        assert!(status.success(), "{status}: {err}");
        lines.try_iter().collect()
    }

    fn exit(mut self, secs: u64) -> (ExitStatus, String) {
        let status = wait_for(secs, "dweet to exit", || self.child.0.try_wait().unwrap());
        let err = self
            .stderr
            .recv_timeout(Duration::from_secs(5))
            .unwrap_or_default();
        (status, err)
    }
}

/// The headless runner at frame `n` (after calls 0..=n), as `dweet capture default --frames n`.
fn headless(n: u64) -> Runner {
    let mut r = Runner::new(dweet::registry::build("default", &Default::default()).unwrap());
    r.run_to(n + 1, |_| {});
    r
}

/// Checks a saved screenshot: its name is frame `n`, and its pixels are the headless capture's.
fn check_screenshot(path: &Path, dir: &Path, n: u64) {
    assert_eq!(
        path.parent(),
        Some(dir),
        "saved in the working directory: {path:?}"
    );
    assert_eq!(
        path.file_name().unwrap().to_str(),
        Some(format!("default-{n:06}.png").as_str())
    );
    let saved = tiny_skia::Pixmap::load_png(path).expect("a readable PNG");
    let want = dweet::display::render_site_frame(headless(n).context());
    assert_eq!((saved.width(), saved.height()), (1920, 1080));
    assert!(
        saved.data() == want.data(),
        "frame {n}: the screenshot's pixels differ from a headless capture"
    );
}

/// The default dweet's nine bars along the window's row through their middle: where they must
/// be at frame `n`, to within 2 pixels, inside a `w` x `h` window.
fn check_bars(screen: &Screen, (x, y, w, h): (usize, usize, u32, u32), n: u64) {
    let (ox, oy, fw, fh) = letterbox(w, h).unwrap();
    let (_, _, px) = screen.region(x, y, w as usize, h as usize);
    let s = fw as f64 / 1920.0;
    let row = oy as usize + (500.0 * fh as f64 / 1080.0) as usize; // bars span y 400..600
    let runs = dark_runs(&px, w as usize, row);
    assert_eq!(
        runs.len(),
        9,
        "nine bars in row {row} of the {w}x{h} window: {runs:?}"
    );
    let t = dweet::clock::t_of(n);
    for (i, &(a, b)) in runs.iter().enumerate() {
        let left = ox as f64 + (400.0 + i as f64 * 100.0 + t.sin() * 300.0) * s;
        assert!(
            (a as f64 - left).abs() <= 2.0,
            "bar {i} starts at {a}, not {left:.1}"
        );
        assert!(
            ((b - a) as f64 - 50.0 * s).abs() <= 2.0,
            "bar {i} is {} wide",
            b - a
        );
    }
    // Letterboxing is white: the rows above and below the frame (when there are any).
    let white = |j: usize| {
        px[j * w as usize..(j + 1) * w as usize]
            .iter()
            .all(|&p| p == 0xffffff)
    };
    if oy > 0 {
        assert!(
            white(0) && white(h as usize - 1),
            "the letterbox bands must be white"
        );
    }
}

#[test]
fn a_real_window_shows_the_frame_saves_it_survives_resizes_and_quits() {
    let _one_at_a_time = one_window_at_a_time();
    let Some(x) = x_server() else { return };
    let dir = TempDir::new("window-test");
    let live = Live::start(&x, &dir.0, &["run", "default", "--paused"]);
    assert!(
        live.title().contains("| frame 0 | paused"),
        "{}",
        live.title()
    );

    // Three steps, then S: frame 3, the same pixels as `dweet capture default --frames 3`.
    live.keys(&["Right", "Right", "Right", "s"]);
    check_screenshot(&live.saved(), &dir.0, 3);
    assert!(
        live.title()
            .starts_with("dweet default | t=0.050 | frame 3 | paused"),
        "{}",
        live.title()
    );
    let r3 = headless(3);
    let screen = live.shows(&r3, "at the first size");
    check_bars(&screen, live.geometry(), 3);

    // A wide, short window: letterboxed left and right; a tall one: white bands above and below;
    // the full screen, where the canvas is shown at its own size (the window's one-pass path).
    for (w, h) in [(800, 300), (400, 300), (1920, 1080)] {
        live.resize(w, h);
        let screen = live.shows(&r3, &format!("at {w}x{h}"));
        check_bars(&screen, live.geometry(), 3);
    }

    // Tiny and huge (past the 1920x1080 screen), then back: still drawing and answering keys.
    // At 30000x30000 (X11 allows 32767 a side) the buffer is capped at 8K's pixels
    // (`present::buffer_size`): a step there lands, and the process never holds gigabytes
    // (an uncapped buffer alone would be 3.6 GB).
    live.resize(1, 1);
    live.resize(4000, 3000);
    live.resize(30000, 30000);
    live.keys(&["Right"]);
    wait_for(30, "the step at 30000x30000", || {
        live.title().contains("| frame 4 | paused").then_some(())
    });
    let peak = live.peak_rss_mib();
    eprintln!("peak resident memory after 30000x30000: {peak} MiB");
    assert!(
        peak < 1024,
        "peak resident memory {peak} MiB at 30000x30000"
    );
    live.resize(640, 360);
    live.keys(&["s"]);
    check_screenshot(&live.saved(), &dir.0, 4);
    check_bars(
        &live.shows(&headless(4), "after the resizes"),
        live.geometry(),
        4,
    );

    // Unmapped and mapped again (a minimise, without a window manager), then a burst of keys:
    // every press lands, in order, before the S that follows them.
    live.xdo(&["windowunmap", "--sync", &live.window]);
    live.xdo(&["windowmap", "--sync", &live.window]);
    live.xdo(&["windowfocus", &live.window]);
    let mut burst = vec!["Right"; 40];
    burst.push("s");
    live.keys(&burst);
    check_screenshot(&live.saved(), &dir.0, 44);
    live.shows(&headless(44), "after the burst of keys");

    // Space runs it: the frame number moves on.
    live.keys(&["space"]);
    wait_for(30, "frames to advance after Space", || {
        let t = live.title();
        let n: u64 = t
            .split("| frame ")
            .nth(1)?
            .split(' ')
            .next()?
            .parse()
            .ok()?;
        (n > 50 && !t.contains("paused")).then_some(())
    });

    // Focus loss: another client's window takes the input focus (X11 lets a client set it
    // without a window manager). The dweet keeps running, a key pressed meanwhile goes to the
    // other window, and once the focus comes back its keys work again.
    let frame_of =
        |t: &str| -> Option<u64> { t.split("| frame ").nth(1)?.split(' ').next()?.parse().ok() };
    let mut other = Reap(
        Command::new("xlogo")
            .env("DISPLAY", &live.x)
            .spawn()
            .expect("starting xlogo (x11-apps)"),
    );
    let logo = wait_for(30, "the other window to appear", || {
        xdo(&live.x, &["search", "--onlyvisible", "--class", "xlogo"])
            .ok()?
            .lines()
            .next()
            .map(str::to_string)
    });
    live.xdo(&["windowfocus", "--sync", &logo]);
    let before = frame_of(&live.title()).unwrap();
    live.keys(&["space"]); // to xlogo, not to the dweet
    wait_for(30, "frames to advance without the focus", || {
        let t = live.title();
        (frame_of(&t)? > before + 30 && !t.contains("paused")).then_some(())
    });
    live.xdo(&["windowfocus", "--sync", &live.window]);
    live.keys(&["space"]);
    wait_for(30, "Space to pause once the focus is back", || {
        live.title().contains("| paused").then_some(())
    });
    let _ = other.0.kill();

    live.keys(&["Escape"]);
    let (status, stderr) = live.exit(30);
    assert!(
        status.success(),
        "Esc must quit cleanly, got {status}; stderr: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// A JavaScript dweet's mouse handlers get the window's pointer: `c.onmousemove` sees where
/// the cursor is (in the shown frame's pixels: at 1920x1080 those are the canvas's) and a
/// left click reaches the window's `onclick`, through the real X server's input (xdotool's
/// XTest events), winit and the engine; the dweet draws what it was told, and S saves it.
#[cfg(feature = "js")]
#[test]
fn mouse_events_reach_a_javascript_dweets_handlers() {
    let _one_at_a_time = one_window_at_a_time();
    let Some(x) = x_server() else { return };
    let dir = TempDir::new("window-mouse");
    let code = "c.onmousemove=e=>{X=e.offsetX;Y=e.clientY};onclick=e=>{K=e.button+1};\
                c.width|=0;x.fillRect(self.X-20,self.Y-20,40,40);self.K&&x.fillRect(0,0,30,30)";
    let live = Live::start_titled(&x, &dir.0, &["run", "--code", code], "^dweet code");
    live.resize(1920, 1080);
    let (ox, oy, fw, _) = letterbox(1920, 1080).unwrap();
    assert_eq!(
        (ox, oy, fw),
        (0, 0, 1920),
        "the frame fills a 1920x1080 window"
    );
    let dark = |p: &tiny_skia::Pixmap, px: u32, py: u32| {
        let c = p.pixel(px, py).unwrap();
        c.red() < 64 && c.green() < 64 && c.blue() < 64
    };
    // Saves frames until one satisfies `ok` (the dweet runs at 60 Hz; an event lands between
    // two frames), failing after 30 s.
    let until_saved = |what: &str, ok: &dyn Fn(&tiny_skia::Pixmap) -> bool| {
        let until = Instant::now() + Duration::from_secs(30);
        loop {
            live.keys(&["s"]);
            let path = live.saved();
            let png = tiny_skia::Pixmap::load_png(&path).expect("a readable PNG");
            let _ = std::fs::remove_file(&path);
            if ok(&png) {
                return png;
            }
            assert!(
                Instant::now() < until,
                "{what}: not in the saved frame {path:?}"
            );
            std::thread::sleep(Duration::from_millis(200));
        }
    };
    live.xdo(&["mousemove", "--window", &live.window, "600", "400"]);
    let png = until_saved("the square under the cursor at (600, 400)", &|p| {
        dark(p, 600, 400)
    });
    assert!(
        dark(&png, 581, 381) && dark(&png, 618, 418),
        "the 40x40 square is centred on the cursor"
    );
    assert!(
        !dark(&png, 640, 400) && !dark(&png, 600, 440),
        "and only 40 wide"
    );
    assert!(!dark(&png, 10, 10), "no click yet");
    // Moving on moves the square; a left click sets K = 1 (button 0).
    live.xdo(&["mousemove", "--window", &live.window, "1300", "700"]);
    until_saved("the square moved to (1300, 700)", &|p| {
        dark(p, 1300, 700) && !dark(p, 600, 400)
    });
    live.xdo(&["click", "1"]); // XTest, at the pointer (with --window it would be a synthetic event)
    until_saved("the click's mark at (10, 10)", &|p| {
        dark(p, 10, 10) && dark(p, 1300, 700)
    });
    live.keys(&["Escape"]);
    let (status, stderr) = live.exit(30);
    assert!(
        status.success(),
        "Esc must quit cleanly, got {status}; stderr: {stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// Runs `dweet run default` with the given display variables and no others.
fn run_without_a_window(display: Option<&str>) -> (ExitStatus, String) {
    let mut cmd = Command::new(BIN);
    cmd.args(["run", "default"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .stdin(Stdio::null());
    if let Some(d) = display {
        cmd.env("DISPLAY", d);
    }
    let out = cmd.output().expect("running dweet");
    (
        out.status,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn without_a_display_run_says_so_in_one_line_and_names_capture() {
    let (status, stderr) = run_without_a_window(None);
    assert!(!status.success(), "must fail without a display");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr:?}");
    assert!(
        stderr.contains("no display") && stderr.contains("DISPLAY is not set"),
        "{stderr}"
    );
    assert!(
        stderr.contains("dweet capture default --frames"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}

#[test]
fn an_unreachable_x_server_is_the_same_one_line_error() {
    // A display number no server listens on.
    let (status, stderr) = run_without_a_window(Some(":31999"));
    assert!(!status.success());
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr:?}");
    assert!(
        stderr.contains("no display") && stderr.contains("DISPLAY=:31999"),
        "{stderr}"
    );
    assert!(stderr.contains("dweet capture default"), "{stderr}");
    assert!(!stderr.contains(".rs:"), "no source locations: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// The frame number in a title (`... | frame 12 | ...`).
fn title_frame(t: &str) -> Option<u64> {
    t.split("| frame ").nth(1)?.split(' ').next()?.parse().ok()
}

/// The colour at the middle of the window, as the X server shows it.
fn window_centre(live: &Live) -> u32 {
    let (x, y, w, h) = live.geometry();
    let screen = Screen::grab(&live.x);
    screen.px[(y + h as usize / 2) * screen.width + x + w as usize / 2]
}

#[test]
fn watch_reloads_the_saved_file_and_keeps_the_last_good_dweet_on_a_syntax_error() {
    let _one_at_a_time = one_window_at_a_time();
    let Some(x) = x_server() else { return };
    let dir = TempDir::new("window-watch");
    let file = dir.0.join("live.js");
    std::fs::write(&file, "x.fillStyle='#f00';x.fillRect(0,0,2e3,2e3)").unwrap();
    let f = file.to_str().unwrap();
    let live = Live::start_titled(&x, &dir.0, &["run", "--js", f, "--watch"], "^dweet live");
    let wait_colour = |want: u32, what: &str| {
        wait_for(30, what, || (window_centre(&live) == want).then_some(()));
    };
    wait_colour(0xff0000, "the red first version");
    // Saved as an editor does: a new file renamed over the old one.
    let tmp = dir.0.join("live.js.swp");
    std::fs::write(&tmp, "x.fillStyle='#00f';x.fillRect(0,0,2e3,2e3)").unwrap();
    std::fs::rename(&tmp, &file).unwrap();
    wait_colour(0x0000ff, "the blue second version after the save");
    assert!(live.title().contains("| frame "), "{}", live.title());
    // A syntax error: the title says so, and the blue version keeps running.
    std::fs::write(&file, "x.fillStyle='#0f0';x.fillRect(0,0,2e3,").unwrap();
    wait_for(30, "the syntax error in the title", || {
        live.title().contains("reload failed").then_some(())
    });
    let before = title_frame(&live.title()).unwrap();
    std::thread::sleep(Duration::from_millis(500));
    assert_eq!(
        window_centre(&live),
        0x0000ff,
        "the last good version still shows"
    );
    assert!(
        title_frame(&live.title()).unwrap() > before,
        "and still runs"
    );
    // Fixed again: reloads, from frame 0.
    std::fs::write(&file, "x.fillStyle='#0f0';x.fillRect(0,0,2e3,2e3)").unwrap();
    wait_colour(0x00ff00, "the green fixed version");
    // G records a GIF and prints its path; G again writes it.
    live.keys(&["g"]);
    std::thread::sleep(Duration::from_millis(600));
    live.keys(&["g"]);
    let gif = live.saved();
    assert_eq!(gif.extension().unwrap(), "gif", "{gif:?}");
    let mut dec = gif::DecodeOptions::new();
    dec.set_color_output(gif::ColorOutput::RGBA);
    let mut d = dec.read_info(std::fs::File::open(&gif).unwrap()).unwrap();
    let mut frames = 0;
    while let Some(fr) = d.read_next_frame().unwrap() {
        frames += 1;
        let px = &fr.buffer[(fr.buffer.len() / 8) & !3..][..4];
        assert!(px[1] > 200 && px[0] < 50, "a green frame: {px:?}");
    }
    // 0.6 s at up to 50 fps; a loaded machine shows fewer frames (3 were seen at load 6), so
    // the floor is "more than one": the recording followed the running dweet.
    assert!(frames >= 2, "{frames} frames in 0.6 s");
    live.keys(&["q"]);
    let (status, err) = live.exit(20);
    assert!(status.success(), "{err}");
    assert!(
        err.contains("not reloaded"),
        "the syntax error on stderr: {err}"
    );
    assert!(err.contains("reloaded, from frame 0"), "{err}");
}

/// The fps figures in the title (`| 58 fps |`) over `secs` seconds, one reading every 250 ms.
fn fps_readings(live: &Live, secs: u64) -> Vec<f64> {
    let until = Instant::now() + Duration::from_secs(secs);
    let mut v = Vec::new();
    while Instant::now() < until {
        let t = live.title();
        if let Some(f) = t
            .split(" | ")
            .find_map(|p| p.strip_suffix(" fps"))
            .and_then(|f| f.trim().parse::<f64>().ok())
        {
            v.push(f);
        }
        std::thread::sleep(Duration::from_millis(250));
    }
    v
}

/// The frame-rate floors of the photon window, in shown frames per second (the median of the
/// title's readings, and `--report`'s whole run): the site's pace is 60. These tests run the
/// test-profile binary (opt-level 2 with overflow checks). Measured under Xvfb on the project's
/// 2-core machine (an AMD EPYC VM), 2026-12-24: this binary held a median of 60 fps with
/// `--model fast --scale 4` and with the default (chains at scale 8), every reading 59-61;
/// the release build 60.0-60.2 fps at scales 1, 4, 8 and 15 (docs/performance.md). On the
/// 2026-12-17 machine this binary showed 43-59 fps at scale 4 and 26-50 with the default, and
/// 13-29 with a third of the VM's CPU stolen by its host. The floors fail a window paced at
/// half the site's rate (30 fps) and the slideshow the issue was filed on (4-7 fps at scale 8),
/// and leave 40% for a busy CI host.
const PHOTON_FPS_FLOOR_SCALE_4: f64 = 36.0;
const PHOTON_FPS_FLOOR_DEFAULT: f64 = 36.0;

/// Issue 11: the photon window keeps the site's pace (a floor a slow present or a live budget
/// that overruns the frame fails), its title shows the photon rate and an error estimate that
/// falls, and `--report` prints the rate the whole run kept.
#[test]
fn the_photon_window_keeps_the_sites_pace_and_converges() {
    let _one_at_a_time = one_window_at_a_time();
    let Some(x) = x_server() else { return };
    let dir = TempDir::new("photon-pace");
    for args in [
        &[
            "run", "photon", "--model", "fast", "--scale", "4", "--report",
        ][..],
        &["run", "photon", "--report"][..], // the default: chains at the window's scale
    ] {
        let floor = if args.len() > 3 {
            PHOTON_FPS_FLOOR_SCALE_4
        } else {
            PHOTON_FPS_FLOOR_DEFAULT
        };
        let live = Live::start_titled(&x, &dir.0, args, "^dweet photon");
        std::thread::sleep(Duration::from_secs(2)); // the first meter periods and scale change
        let mut fps = fps_readings(&live, 6);
        assert!(
            fps.len() >= 5,
            "{args:?}: no fps in the title: {}",
            live.title()
        );
        fps.sort_by(f64::total_cmp);
        let median = fps[fps.len() / 2];
        let title = live.title();
        eprintln!("{args:?}: median {median} fps of {fps:?}; {title}");
        assert!(
            median >= floor,
            "{args:?}: the window showed {median} fps (floor {floor}): {title}"
        );
        // The title shows the photon rate and the error estimate, and the run converges.
        assert!(
            title.contains("photons, ") && title.contains("/s"),
            "{title}"
        );
        let err =
            |t: &str| -> Option<f64> { t.split("err~").nth(1)?.split('%').next()?.parse().ok() };
        let first = err(&title).unwrap_or_else(|| panic!("no error estimate in {title}"));
        std::thread::sleep(Duration::from_secs(3));
        let later = err(&live.title()).unwrap();
        assert!(
            later < first,
            "{args:?}: the error estimate went from {first}% to {later}%"
        );
        live.keys(&["Escape"]);
        let lines = live.lines_until_exit(30);
        // `--report`: "photon: N frames shown in S s: F fps, U ms in u a frame; STATUS".
        let report = lines
            .iter()
            .find(|l| l.starts_with("photon: ") && l.contains(" frames shown in "))
            .unwrap_or_else(|| panic!("{args:?}: no --report line in {lines:?}"));
        let fps: f64 = report
            .split(" fps")
            .next()
            .and_then(|s| s.rsplit(' ').next())
            .and_then(|f| f.parse().ok())
            .unwrap_or_else(|| panic!("no fps in {report}"));
        assert!(
            fps >= floor && fps <= 61.0,
            "{args:?}: the run kept {fps} fps (floor {floor}): {report}"
        );
        assert!(report.contains("photons, "), "{report}");
    }
}

#[cfg(feature = "js")]
mod pace;
