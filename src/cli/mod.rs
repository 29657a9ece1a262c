//! The `dweet` command line: a thin layer over the library.
//!
//! Arguments are read in two stages, as ripgrep does: [`args`] holds the clap definitions, as
//! close to the flags as possible; the `run_*` functions here turn them into library calls.
//! Errors print as `dweet: what went wrong: why` and exit 2; a broken pipe exits 0.

pub mod args;
pub mod bench;
pub mod brdf;
pub mod converge;
pub mod corpus;
pub mod js;
pub mod port;
pub mod record;
pub mod verify;
#[cfg(feature = "window")]
pub mod watch;

use crate::registry;
use anyhow::{Context as _, Result};
use args::{Args, CaptureArgs, Command, ListArgs, RunArgs};
use clap::Parser;
use std::io::Write;
use std::process::ExitCode;

/// Entry point of the `dweet` binary.
pub fn main() -> ExitCode {
    let args = Args::parse();
    match run(args) {
        Ok(code) => code,
        Err(err) => {
            if is_broken_pipe(&err) {
                return ExitCode::SUCCESS;
            }
            eprintln!("dweet: {err:#}");
            ExitCode::from(2)
        }
    }
}

fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        e.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// Runs parsed arguments.
pub fn run(args: Args) -> Result<ExitCode> {
    match args.command {
        None => run_window(RunArgs::default_for(registry::DEFAULT_DWEET)),
        Some(Command::Run(a)) => run_window(a),
        Some(Command::Capture(a)) => run_capture(a),
        Some(Command::List(a)) => run_list(a),
        Some(Command::Brdf(a)) => brdf::run(a),
        Some(Command::Converge(a)) => converge::run(a),
        Some(Command::Bench(a)) => bench::run(a),
        Some(Command::Corpus(a)) => corpus::run(a),
        Some(Command::Verify(a)) => verify::run(a),
        Some(Command::Port(a)) => port::run(a),
        Some(Command::Record(a)) => record::run(a),
    }
}

fn run_list(a: ListArgs) -> Result<ExitCode> {
    let mut out = std::io::stdout().lock();
    if a.json {
        let list: Vec<_> = registry::all()
            .iter()
            .map(|e| serde_json::json!({"name": e.name, "description": e.description, "js": e.js}))
            .collect();
        writeln!(out, "{}", serde_json::to_string_pretty(&list)?)?;
        return Ok(ExitCode::SUCCESS);
    }
    let w = registry::all()
        .iter()
        .map(|e| e.name.len())
        .max()
        .unwrap_or(0);
    for e in registry::all() {
        writeln!(out, "{:w$}  {}", e.name, e.description)?;
    }
    Ok(ExitCode::SUCCESS)
}

fn run_capture(a: CaptureArgs) -> Result<ExitCode> {
    let frames = crate::capture::parse_frames(&a.frames).context("--frames")?;
    let (name, dweet) = match js::build(&a.js)? {
        Some((stem, d)) => (a.label.clone().unwrap_or(stem), d),
        None => {
            let name = a.name.clone().unwrap_or_default();
            let dweet = registry::build(&name, &a.dweet.settings())?;
            (name, dweet)
        }
    };
    let mut runner = crate::Runner::new(dweet);
    let mut out = std::io::stdout().lock();
    let mut print_err = None;
    if !a.label.as_deref().is_none_or(is_file_name) {
        anyhow::bail!("--name takes letters, digits, '-' and '_' only");
    }
    let opts = crate::capture::CaptureOptions::new(&name, &frames, &a.out).raw(a.raw);
    crate::capture::capture_with(&mut runner, &opts, |p| {
        if let Err(e) = writeln!(out, "{}", p.display()) {
            print_err.get_or_insert(e);
        }
    })?;
    if let Some(e) = print_err {
        return Err(e.into());
    }
    Ok(ExitCode::SUCCESS)
}

/// True for a name fit for frame files: letters, digits, `-` and `_`.
fn is_file_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

#[cfg(feature = "window")]
fn run_window(a: RunArgs) -> Result<ExitCode> {
    use crate::window::live::{run_dweet_live, LiveHooks};
    let mut opts = crate::window::WindowOptions {
        name: a.name.clone(),
        settings: a.dweet.settings(),
        frames: a.frames,
        paused: a.paused,
    };
    let dweet = match js::build(&a.js)? {
        Some((name, dweet)) => {
            opts.name = name;
            dweet
        }
        None => registry::build(&opts.name, &opts.settings)?,
    };
    if !(16..=1920).contains(&a.record_width) {
        anyhow::bail!(
            "--record-width must be from 16 to 1920 pixels, not {}",
            a.record_width
        );
    }
    let name = opts.name.clone();
    let (mut hooks, _watcher) = match (&a.js.js, a.watch) {
        (Some(file), true) if file.as_os_str() != "-" => {
            #[cfg(feature = "js")]
            {
                let (h, w) = watch::hooks(file, a.js.seed.unwrap_or(0), &name)?;
                (h, Some(w))
            }
            #[cfg(not(feature = "js"))]
            {
                let _ = file;
                anyhow::bail!("--watch needs the `js` feature");
            }
        }
        (_, true) => anyhow::bail!("--watch needs --js FILE (a file to watch, not stdin)"),
        _ => (LiveHooks::new(move |e| watch::print_event(&name, e)), None),
    };
    hooks.record_width = a.record_width;
    run_dweet_live(dweet, &opts, hooks)?;
    Ok(ExitCode::SUCCESS)
}

#[cfg(not(feature = "window"))]
fn run_window(a: RunArgs) -> Result<ExitCode> {
    if js::build(&a.js)?.is_some() {
        anyhow::bail!("this build has no window (built without the `window` feature); capture frames headless instead: dweet capture --js FILE --frames 0,60 --out out");
    }
    registry::find(&a.name)?;
    anyhow::bail!(
        "this build has no window (built without the `window` feature); capture frames headless instead: dweet capture {} --frames 0,60 --out out",
        a.name
    )
}
