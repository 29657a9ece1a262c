//! A hostile or buggy dweet cannot take the host down (issue 13): each row of the table
//! run with its own input through the binary, asserting the clean outcome: the exit code and
//! message, the child's peak resident memory under its budget (VmHWM polled from
//! /proc/PID/status), other dweets' results intact, and byte-identical reruns. Budgets are
//! small (`--memory`) so the hostile cases stay cheap.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

const MIB: u64 = 1 << 20;

/// What a child did: its status, output and peak resident memory (KiB; 0 if unreadable).
struct Run {
    status: ExitStatus,
    _stdout: String,
    stderr: String,
    peak_kib: u64,
    wall: Duration,
}

fn vm_hwm_kib(pid: u32) -> Option<u64> {
    let s = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// Waits for `child`, polling its peak RSS every 10 ms, reading its pipes on threads.
fn watch(mut child: Child, started: Instant, limit: Duration) -> Run {
    let mut out = child.stdout.take();
    let mut err = child.stderr.take();
    let ot = std::thread::spawn(move || {
        let mut s = Vec::new();
        if let Some(o) = out.as_mut() {
            let _ = o.read_to_end(&mut s);
        }
        s
    });
    let et = std::thread::spawn(move || {
        let mut s = Vec::new();
        if let Some(e) = err.as_mut() {
            let _ = e.read_to_end(&mut s);
        }
        s
    });
    let pid = child.id();
    let mut peak = 0;
    let status = loop {
        if let Some(k) = vm_hwm_kib(pid) {
            peak = peak.max(k);
        }
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            panic!("the child ran past {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let wall = started.elapsed();
    Run {
        status,
        _stdout: String::from_utf8_lossy(&ot.join().unwrap()).into_owned(),
        stderr: String::from_utf8_lossy(&et.join().unwrap()).into_owned(),
        peak_kib: peak,
        wall,
    }
}

fn dweet_cmd(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_dweet"));
    c.args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    c
}

fn run(args: &[&str]) -> Run {
    let started = Instant::now();
    watch(
        dweet_cmd(args).spawn().unwrap(),
        started,
        Duration::from_secs(120),
    )
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dweet-limits-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Captures `code` at `frames` under a budget of `memory`, into a fresh directory.
fn capture(name: &str, code: &str, frames: &str, memory: &str) -> (Run, PathBuf) {
    capture_with(name, code, frames, memory, &[])
}

/// [`capture`] with more flags.
fn capture_with(
    name: &str,
    code: &str,
    frames: &str,
    memory: &str,
    more: &[&str],
) -> (Run, PathBuf) {
    let out = tmp(name);
    let mut args = vec![
        "capture",
        "--code",
        code,
        "--frames",
        frames,
        "--out",
        out.to_str().unwrap(),
        "--memory",
        memory,
    ];
    args.extend_from_slice(more);
    let r = run(&args);
    (r, out)
}

/// A frame limit no call here comes near, so that a loaded machine cannot turn the outcome
/// under test into the pause (which has tests of its own).
const NO_PAUSE: [&str; 2] = ["--frame-limit-ms", "600000"];

/// The child's peak RSS stayed under the budget plus what the binary itself holds (its code,
/// fonts, the 1920x1080 canvas and the PNG encoder: under 150 MiB).
fn assert_peak_under(r: &Run, budget: u64) {
    let limit_kib = (budget + 150 * MIB) / 1024;
    assert!(r.peak_kib > 0, "VmHWM was not read");
    assert!(
        r.peak_kib < limit_kib,
        "peak RSS {} MiB, over the budget {} MiB + 150 MiB",
        r.peak_kib / 1024,
        budget / MIB
    );
}

fn assert_clean_exit(r: &Run) {
    assert!(
        r.status.success(),
        "exit {:?}\nstderr: {}",
        r.status,
        &r.stderr[..r.stderr.len().min(3000)]
    );
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
}

fn png(dir: &Path, n: u64) -> Vec<u8> {
    std::fs::read(dir.join(format!("code-{n:06}.png"))).unwrap()
}

// Row 1: a filter whose blurs need a 50 GB layer draws nothing and says so, fast, in budget.
#[test]
fn row1_a_thousand_blurs_draw_nothing_and_are_reported() {
    let (r, out) = capture(
        "blurs",
        "x.filter='blur(20px) '.repeat(400);x.fillRect(9,9,99,99)",
        "0",
        "256M",
    );
    assert_clean_exit(&r);
    assert!(
        r.stderr.contains("x.filter layer") && r.stderr.contains("nothing drawn"),
        "{}",
        r.stderr
    );
    assert!(r.wall < Duration::from_secs(20), "{:?}", r.wall);
    assert_peak_under(&r, 256 * MIB);
    // Nothing drawn: the frame is the empty canvas over white.
    let (e, empty) = capture("blurs-empty", "", "0", "256M");
    assert_clean_exit(&e);
    assert!(png(&out, 0) == png(&empty, 0), "something was drawn");
}

// Row 2 and 6: text ten million glyphs long costs what shows of it; the call is fast, within
// budget, and every frame runs. (Laying out and culling 1e7 glyphs took 0.73 s with the test
// build on 2026-12-18, idle, against 4.1 s for the frame limit: no pause is expected, so none
// is accepted.)
#[test]
fn rows2_6_huge_text_is_drawn_within_budget_and_time() {
    let (short, short_out) = capture(
        "text-short",
        "x.fillText('A'.repeat(400),0,50)",
        "0,3",
        "768M",
    );
    assert_clean_exit(&short);
    // Row 2: ten million glyphs, in budget, drawn as the short text is.
    let (r, out) = capture("text", "x.fillText('A'.repeat(1e7),0,50)", "0", "768M");
    assert_clean_exit(&r);
    assert_peak_under(&r, 768 * MIB);
    assert!(r.wall < Duration::from_secs(30), "{:?}", r.wall);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    assert!(
        png(&out, 0) == png(&short_out, 0),
        "1e7 glyphs drew otherwise"
    );
    // Row 6: a million glyphs, four frames: each call draws what shows, within the limit,
    // and no frame is paused.
    let (r, out) = capture("text6", "x.fillText('A'.repeat(1e6),0,50)", "3", "768M");
    assert_clean_exit(&r);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    assert!(png(&out, 3) == png(&short_out, 3), "frame 3 drew otherwise");
    assert!(r.wall < Duration::from_secs(40), "{:?}", r.wall);
    // measureText walks every glyph: ten million of them, in time.
    let (r, _) = capture(
        "text-measure",
        "w=x.measureText('A'.repeat(1e7)).width;if(!(w>1e7))throw w",
        "0",
        "768M",
    );
    assert_clean_exit(&r);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
}

// Row 3: ImageData lives in the budget: past it getImageData throws Chrome's RangeError, and
// resident memory stays under the budget.
#[test]
fn row3_image_data_counts_against_the_budget() {
    let (r, _) = capture(
        "imagedata",
        "a=[];for(i=0;i<5;i++)a.push(x.getImageData(0,0,16384,16384));a.forEach(d=>d.data.fill(1))",
        "0",
        "1536M",
    );
    assert_clean_exit(&r);
    assert!(
        r.stderr.contains(
            "RangeError: Failed to execute 'getImageData' on 'CanvasRenderingContext2D': Out of memory at ImageData creation"
        ),
        "{}",
        r.stderr
    );
    assert_peak_under(&r, 1536 * MIB);
}

// Row 4: a fresh 4 MB message every frame is kept and printed shortened, and counted.
#[test]
fn row4_long_messages_are_shortened_and_counted() {
    let (r, _) = capture("messages", "throw 'x'.repeat(4e6)+frame", "400", "512M");
    assert_clean_exit(&r);
    assert!(
        r.stderr.len() < 20_000,
        "{} bytes of stderr",
        r.stderr.len()
    );
    assert!(
        r.stderr.contains("more characters)"),
        "{}",
        &r.stderr[..2500]
    );
    assert!(
        r.stderr.contains("repeated 100 times"),
        "{}",
        r.stderr.len()
    );
    assert_peak_under(&r, 512 * MIB);
    // The 100 MB message is copied on its way out of the engine, which on a loaded machine can
    // pass 4.1 s; without the pause the message itself is what stderr shows, shortened.
    let (r, _) = capture_with("message-1e8", "throw 'x'.repeat(1e8)", "0", "1G", &NO_PAUSE);
    assert_clean_exit(&r);
    assert!(
        r.stderr.contains("… (99998000 more characters)"),
        "{}",
        &r.stderr[..r.stderr.len().min(3000)]
    );
    assert!(
        !r.stderr.contains("paused"),
        "{}",
        &r.stderr[..r.stderr.len().min(3000)]
    );
    assert!(r.stderr.len() < 5000);
    assert_peak_under(&r, 1024 * MIB);
}

// Row 5: --threads is capped with a clear error.
#[test]
fn row5_threads_are_capped() {
    for n in ["10000", "99999999999"] {
        let r = run(&["bench", "photon", "--seconds", "0.5", "--threads", n]);
        assert_eq!(r.status.code(), Some(2), "{}", r.stderr);
        assert!(
            r.stderr.contains("more than the 256 threads"),
            "{}",
            r.stderr
        );
        assert!(r.wall < Duration::from_secs(10));
    }
    let r = run(&[
        "capture",
        "photon",
        "--threads",
        "300",
        "--out",
        "/nonexistent",
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(r.stderr.contains("256"), "{}", r.stderr);
}

// Rows 4 and 10 run with `--frame-limit-ms`: it moves the pause, headless and in the engine,
// and refuses nonsense.
#[test]
fn the_frame_limit_flag_moves_the_pause() {
    let spin = "for(i=0;i<3e7;i++);";
    // Under the site's limit the spin is well inside one frame; under a 1 ms limit it pauses.
    let (r, _) = capture_with("limit-1ms", spin, "0,1", "256M", &["--frame-limit-ms", "1"]);
    assert_clean_exit(&r);
    assert!(
        r.stderr.contains("Frame timed out, paused dweet."),
        "{}",
        r.stderr
    );
    let (r, _) = capture_with("limit-long", spin, "0,1", "256M", &NO_PAUSE);
    assert_clean_exit(&r);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    for bad in ["0", "x", "99999999999"] {
        let r = run(&["capture", "default", "--frame-limit-ms", bad]);
        assert_eq!(r.status.code(), Some(2), "{bad}: {}", r.stderr);
        assert!(r.stderr.contains("--frame-limit-ms"), "{}", r.stderr);
    }
}

// Row 7: `Date` and `performance.now()` run on the frame clock: reruns are byte-identical.
#[test]
fn row7_date_reruns_are_byte_identical() {
    let code = "x.fillRect(new Date%1920,0,50,50);x.fillRect(Date.now()%1000,60,9,9);\
                x.fillRect(performance.now()%1920,120,50,50);x.fillText(Date(),0,200)";
    let (a, da) = capture("date-a", code, "0,30", "512M");
    std::thread::sleep(Duration::from_millis(1100));
    let (b, db) = capture("date-b", code, "0,30", "512M");
    assert_clean_exit(&a);
    assert_clean_exit(&b);
    assert!(a.stderr.is_empty(), "{}", a.stderr);
    assert!(png(&da, 30) == png(&db, 30), "reruns differ at frame 30");
    assert!(png(&da, 0) == png(&db, 0), "reruns differ at frame 0");
    assert!(png(&da, 0) != png(&da, 30), "the clock moves with t");
}

// Row 8: getImageData past Chrome's limit throws Chrome's RangeError.
#[test]
fn row8_huge_get_image_data_throws_a_range_error() {
    let (r, _) = capture(
        "gid",
        "d=x.getImageData(0,0,1e5,1e5);throw d.data",
        "0",
        "256M",
    );
    assert_clean_exit(&r);
    assert!(
        r.stderr.contains("RangeError: Failed to execute 'getImageData' on 'CanvasRenderingContext2D': Out of memory at ImageData creation"),
        "{}",
        r.stderr
    );
}

// Row 9: a full stderr does not panic; the frame is written.
#[test]
fn row9_a_full_stderr_does_not_panic() {
    let out = tmp("devfull");
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(["capture", "--code", "throw 1", "--frames", "0", "--out"])
        .arg(&out)
        .stderr(full)
        .stdout(Stdio::piped())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert!(out.join("code-000000.png").exists());
    // A full stdout is an error message (exit 2), not a panic.
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(["list"])
        .stdout(full)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(!String::from_utf8_lossy(&o.stderr).contains("panicked"));
}

// Row 10: microtasks run after each call; a queue of 2e5 jobs drains, within budget.
#[test]
fn row10_microtasks_run_after_each_call() {
    let (r, out) = capture(
        "promise",
        "Promise.resolve().then(()=>x.fillRect(0,0,500,500))",
        "0",
        "256M",
    );
    assert_clean_exit(&r);
    let (s, direct) = capture("promise-direct", "x.fillRect(0,0,500,500)", "0", "256M");
    assert_clean_exit(&s);
    assert!(
        png(&out, 0) == png(&direct, 0),
        "the Promise job did not draw"
    );
    // The jobs drain after every one of the 13 calls, and memory stays in budget (on a loaded
    // machine 2e5 jobs may pass 4.1 s, hence the long limit).
    let (r, out) = capture_with(
        "promises",
        "for(i=2e5;i--;)Promise.resolve().then(()=>0);x.fillRect(frame*9,0,9,9)",
        "0..=12",
        "256M",
        &NO_PAUSE,
    );
    assert_clean_exit(&r);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    assert_peak_under(&r, 256 * MIB);
    let (s, direct) = capture("promises-direct", "x.fillRect(frame*9,0,9,9)", "12", "256M");
    assert_clean_exit(&s);
    assert!(png(&out, 12) == png(&direct, 12), "not every call ran");
    // A queue that never empties times out like a loop. Each job of this chain keeps the
    // promise before it pending, so it also grows the heap (486 MiB of peak RSS after 5.35 s
    // here, with --memory 2G): with room for 4.1 s of it, it can only time out.
    let (r, _) = capture(
        "promise-loop",
        "f=()=>Promise.resolve().then(f);f()",
        "0,1",
        "2G",
    );
    assert_clean_exit(&r);
    assert!(
        r.stderr.contains("Frame timed out, paused dweet."),
        "{}",
        r.stderr
    );
    // In a small budget the same chain runs out of memory inside its jobs: each refusal becomes
    // a rejection nobody handles, the collector frees what it can, and the chain goes on until
    // the frame limit. The host reports both: the heap refusal (within 0.3 s here, so well
    // inside 4.1 s on a loaded machine) and the pause. Never silent, never a crash.
    let (r, _) = capture(
        "promise-oom",
        "f=()=>Promise.resolve().then(f);f()",
        "0,1",
        "64M",
    );
    assert_clean_exit(&r);
    assert!(
        r.stderr.contains("the JavaScript heap could not grow by"),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr.contains("Frame timed out, paused dweet."),
        "{}",
        r.stderr
    );
    assert_peak_under(&r, 64 * MIB);
}

// Row 11: lone surrogates in style properties are taken as Chrome takes them, and no error
// shows the binding layer.
#[test]
fn row11_odd_strings_are_accepted_as_chrome_does() {
    let s = "String.fromCharCode(0xd800)";
    let code = format!(
        "c.style={s};c.style.filter={s};x.globalCompositeOperation={s};x.lineCap={s};\
         x.textAlign={s};x.filter={s};x.fillStyle={s};new Path2D({s});x.font={s};\
         x.fillText({s},9,9);x.fillRect(0,0,9,9)"
    );
    let (r, _) = capture("surrogates", &code, "0", "256M");
    assert_clean_exit(&r);
    assert!(r.stderr.is_empty(), "{}", r.stderr);
    let (r, _) = capture(
        "fake-imagedata",
        "try{x.putImageData(Object.create(ImageData.prototype),0,0)}catch(e){throw e+''}",
        "0",
        "256M",
    );
    assert!(
        r.stderr.contains("TypeError: Failed to execute 'putImageData' on 'CanvasRenderingContext2D': parameter 1 is not of type 'ImageData'."),
        "{}",
        r.stderr
    );
}

// Row 12: SIGINT or SIGTERM during a capture leaves no `.partial` file, and every PNG is whole.
#[test]
fn row12_signals_leave_no_partial_file() {
    for (i, sig) in ["INT", "TERM", "INT"].iter().enumerate() {
        let out = tmp(&format!("signal-{i}"));
        let started = Instant::now();
        let mut c = dweet_cmd(&[
            "capture",
            "--code",
            "c.width=2000;c.height=2000;for(i=0;i<99;i++)x.fillRect(Math.random()*2e3,Math.random()*2e3,99,99)",
            "--frames",
            "0..100000",
            "--raw",
            "--out",
            out.to_str().unwrap(),
        ])
        .spawn()
        .unwrap();
        // Wait for the first frames, then interrupt, at a different moment each time.
        while std::fs::read_dir(&out).unwrap().count() < 3 + i {
            assert!(started.elapsed() < Duration::from_secs(60));
            std::thread::sleep(Duration::from_millis(5));
        }
        std::thread::sleep(Duration::from_millis(7 * i as u64));
        let k = Command::new("kill")
            .args([&format!("-{sig}"), &c.id().to_string()])
            .status()
            .unwrap();
        assert!(k.success());
        let status = c.wait().unwrap();
        assert_eq!(status.code(), Some(130), "SIG{sig}");
        for f in std::fs::read_dir(&out).unwrap() {
            let p = f.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            assert!(!name.ends_with(".partial"), "{name} left behind");
            let bytes = std::fs::read(&p).unwrap();
            assert!(
                tiny_skia::Pixmap::decode_png(&bytes).is_ok(),
                "{name} is not a whole PNG"
            );
        }
    }
}

// Row 13: every error prints its whole message.
#[test]
fn row13_the_scale_error_is_whole() {
    let r = run(&["bench", "photon", "--seconds", "0.5", "--scale", "0"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        r.stderr.contains("--scale must be 1 to") && r.stderr.contains("not 0"),
        "{}",
        r.stderr
    );
}

// Row 14: a long run shows a progress bar on a terminal, and none when stderr is a pipe. The
// terminal is a real pseudo-terminal, from util-linux's `script` (Debian's essential bsdutils).
#[test]
fn row14_long_runs_show_a_progress_bar_on_a_terminal() {
    let bin = env!("CARGO_BIN_EXE_dweet");
    let bench = "bench photon --scale 1 --seconds 2.5";
    let o = Command::new("script")
        .args(["-qec", &format!("{bin} {bench}"), "/dev/null"])
        .env_remove("DISPLAY")
        .stdin(Stdio::null())
        .output()
        .expect("util-linux's `script` runs (apt-get install bsdutils)");
    let tty = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{tty}");
    // indicatif's bar: the message, the bar's blocks, steps of the 2500 ms of tracing.
    assert!(
        tty.contains("bench photon (ms of tracing) ")
            && tty.contains("/2500 [")
            && tty.contains('█'),
        "no bar on the terminal: {}",
        &tty[..tty.len().min(2000)]
    );
    let r = run(&bench.split(' ').collect::<Vec<_>>());
    assert!(r.status.success(), "{}", r.stderr);
    assert!(
        !r.stderr.contains("ms of tracing"),
        "a bar on a pipe: {}",
        r.stderr
    );
}

// Row 14: output paths are checked before the run starts.
#[test]
fn row14_plot_paths_are_checked_first() {
    let r = run(&["converge", "photon", "--seconds", "3600", "--plot", "x.txt"]);
    assert_eq!(r.status.code(), Some(2));
    assert!(r.stderr.contains("FILE.png"), "{}", r.stderr);
    assert!(r.wall < Duration::from_secs(5), "{:?}", r.wall);
    let r = run(&[
        "converge",
        "photon",
        "--seconds",
        "3600",
        "--csv",
        "/nonexistent-dir/x.csv",
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(r.stderr.contains("does not exist"), "{}", r.stderr);
    assert!(r.wall < Duration::from_secs(5));
}

// The smaller ones: flags that do not apply, `--js -` from /dev/zero, `c.width=1e9`.
#[test]
fn smaller_rows_flags_stdin_and_width() {
    let r = run(&[
        "capture",
        "default",
        "--model",
        "cube",
        "--out",
        "/nonexistent",
    ]);
    assert_eq!(r.status.code(), Some(2));
    assert!(
        r.stderr.contains("--model only apply to the photon dweet"),
        "{}",
        r.stderr
    );
    let started = Instant::now();
    let c = dweet_cmd(&["capture", "--js", "-", "--out", "/nonexistent"])
        .stdin(std::fs::File::open("/dev/zero").unwrap())
        .spawn()
        .unwrap();
    let r = watch(c, started, Duration::from_secs(30));
    assert_eq!(r.status.code(), Some(2));
    assert!(r.stderr.contains("longer than 16 MiB"), "{}", r.stderr);
    assert!(r.peak_kib < 200 * 1024, "{} KiB", r.peak_kib);
    let (r, _) = capture("width", "c.width=1e9;throw [c.width,c.height]", "0", "256M");
    assert!(
        r.stderr.contains("frame 0: 1000000000,1080"),
        "{}",
        r.stderr
    );
}

fn corpus_file(dir: &Path, dweets: &[(u64, &str)]) -> PathBuf {
    let v: Vec<_> = dweets
        .iter()
        .map(|(id, code)| serde_json::json!({"id": id, "author": "t", "code": code}))
        .collect();
    let p = dir.join("corpus.json");
    std::fs::write(&p, serde_json::json!({ "dweets": v }).to_string()).unwrap();
    p
}

fn results(p: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(p)
        .unwrap_or_default()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect()
}

// Row 1 and 3 in `dweet corpus`: a dweet that takes its worker down (here: an 8G budget on a
// process limited to 1 GB of address space, so a 1 GiB canvas aborts it) costs only its own
// result; the hostile dweets of rows 1 and 8 end as errors; the others' results are intact.
#[test]
fn corpus_isolates_each_dweet() {
    let dir = tmp("corpus");
    let corpus = corpus_file(
        &dir,
        &[
            (1, "x.fillRect(0,0,9,9)"),
            (2, "c.width=16383;c.height=16383;x.fillRect(0,0,9,9)"),
            (
                3,
                "x.filter='blur(20px) '.repeat(400);x.fillRect(9,9,99,99)",
            ),
            (4, "d=x.getImageData(0,0,1e5,1e5);throw d.data"),
            (5, "throw 'x'.repeat(1e7)"),
            (6, "x.fillRect(0,0,9,9)"),
        ],
    );
    let res = dir.join("results.jsonl");
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -v 1000000; exec '{}' corpus --corpus '{}' --frames 3 --threads 2 --memory 8G --results '{}' --json",
            env!("CARGO_BIN_EXE_dweet"),
            corpus.display(),
            res.display()
        ))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let by_id = |id: u64| {
        j["dweets"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["id"] == id)
            .cloned()
            .unwrap_or_else(|| panic!("dweet {id} lost: {j}"))
    };
    assert_eq!(by_id(1)["status"], "clean");
    assert_eq!(by_id(6)["status"], "clean");
    let two = by_id(2);
    assert_eq!(two["kind"], "crash", "{two}");
    assert!(two["error"].as_str().unwrap().contains("SIGABRT"), "{two}");
    assert_eq!(by_id(3)["status"], "clean");
    assert!(by_id(3)["refused"]
        .as_str()
        .unwrap()
        .contains("nothing drawn"));
    assert!(by_id(4)["error"]
        .as_str()
        .unwrap()
        .starts_with("RangeError: Failed to execute 'getImageData'"));
    assert!(by_id(5)["error"]
        .as_str()
        .unwrap()
        .ends_with("(9998000 more characters)"));
    // Written as they came: one line per dweet in the results file.
    let mut ids: Vec<u64> = results(&res)
        .iter()
        .map(|r| r["id"].as_u64().unwrap())
        .collect();
    ids.sort_unstable();
    assert_eq!(ids, vec![1, 2, 3, 4, 5, 6]);
}

// A killed corpus run keeps what it finished: results are on disk before the run ends.
#[test]
fn a_killed_corpus_run_keeps_its_results() {
    let dir = tmp("corpus-kill");
    let mut dweets: Vec<(u64, &str)> = (1..=4).map(|i| (i, "x.fillRect(0,0,9,9)")).collect();
    dweets.push((99, "for(;;);"));
    let corpus = corpus_file(&dir, &dweets);
    let res = dir.join("results.jsonl");
    let mut c = dweet_cmd(&[
        "corpus",
        "--corpus",
        corpus.to_str().unwrap(),
        "--frames",
        "2",
        "--threads",
        "1",
        "--frame-limit-ms",
        "5000",
        "--memory",
        "256M",
        "--results",
        res.to_str().unwrap(),
    ])
    .spawn()
    .unwrap();
    let started = Instant::now();
    while results(&res).len() < 4 {
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "no results yet"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    c.kill().unwrap();
    c.wait().unwrap();
    let r = results(&res);
    assert_eq!(r.len(), 4);
    assert!(r.iter().all(|o| o["status"] == "clean"));
}
