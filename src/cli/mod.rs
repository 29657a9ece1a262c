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
pub mod verify;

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
    // The math profile of this thread: the ports' S, C, T and every JavaScript engine started
    // from here (photon models take it when they are made).
    args.browser.0.set_current();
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
        Some(js) => js,
        None => {
            let name = a.name.clone().unwrap_or_default();
            let dweet = registry::build(&name, &a.dweet.settings())?;
            (name, dweet)
        }
    };
    let mut runner = crate::Runner::new(dweet);
    let mut out = std::io::stdout().lock();
    let mut print_err = None;
    crate::capture::capture(&mut runner, &name, &frames, &a.out, a.raw, |p| {
        if let Err(e) = writeln!(out, "{}", p.display()) {
            print_err.get_or_insert(e);
        }
    })?;
    if let Some(e) = print_err {
        return Err(e.into());
    }
    Ok(ExitCode::SUCCESS)
}

#[cfg(feature = "window")]
fn run_window(a: RunArgs) -> Result<ExitCode> {
    let mut opts = crate::window::WindowOptions {
        name: a.name.clone(),
        settings: a.dweet.settings(),
        frames: a.frames,
        paused: a.paused,
    };
    if let Some((name, dweet)) = js::build(&a.js)? {
        opts.name = name;
        crate::window::run_dweet(dweet, &opts)?;
        return Ok(ExitCode::SUCCESS);
    }
    crate::window::run(opts)?;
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
