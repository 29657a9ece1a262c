//! The `dweet` command line: a thin layer over the library.
//!
//! Arguments are read in two stages, as ripgrep does: [`args`] holds the clap definitions, as
//! close to the flags as possible; the `run_*` functions here turn them into library calls.
//! Errors print as `dweet: what went wrong: why` and exit 2; a broken pipe exits 0.

pub mod args;
pub mod bench;
pub mod bench_js;
pub mod brdf;
pub mod converge;
pub mod corpus;
pub mod js;
pub mod model_arg;
pub mod plot;
pub mod port;
pub mod progress;
pub mod record;
pub mod say;
pub mod show;
pub mod signals;
pub mod verify;
#[cfg(feature = "window")]
pub mod watch;

use anyhow::{Context as _, Result};
use args::{Args, CaptureArgs, Command, ListArgs, RunArgs};
use clap::Parser;
use dweet::registry;
use std::io::Write;
use std::process::ExitCode;

/// Entry point of the `dweet` binary.
pub fn main() -> ExitCode {
    signals::install();
    let args = Args::parse();
    match run(args) {
        Ok(code) => code,
        Err(err) => {
            if is_broken_pipe(&err) {
                return ExitCode::SUCCESS;
            }
            crate::cli::say::err_line(&format!("dweet: {}", with_flags(&err)));
            ExitCode::from(2)
        }
    }
}

/// The error chain as `{err:#}` prints it, with the library's setting errors spelled as the
/// flags that set them (`scale must be ...` → `--scale must be ...`).
pub fn with_flags(err: &anyhow::Error) -> String {
    err.chain()
        .map(|e| match e.downcast_ref::<dweet::photon::SettingError>() {
            Some(s) => s.with_flag(),
            None => e.to_string(),
        })
        .collect::<Vec<_>>()
        .join(": ")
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
    let frames = dweet::parse_frames(&a.frames).context("--frames")?;
    let frame_limit = std::time::Duration::from_millis(a.frame_limit_ms);
    let (name, dweet) = match js::build_with_limit(&a.js, frame_limit)? {
        Some((stem, d)) => {
            a.dweet
                .check_applies("JavaScript given with --js or --code")?;
            (a.label.clone().unwrap_or(stem), d)
        }
        None => {
            let name = a.name.clone().unwrap_or_default();
            registry::find(&name)?;
            a.dweet.check_applies(&name)?;
            let dweet = registry::build(&name, &a.dweet.settings())?;
            (name, dweet)
        }
    };
    if !a.label.as_deref().is_none_or(is_file_name) {
        anyhow::bail!("--name takes letters, digits, '-' and '_' only");
    }
    let mut runner = dweet::Runner::new(dweet);
    runner.set_frame_limit(frame_limit);
    if !a.js.given() {
        if let Some(m) = a.js.memory {
            runner.set_budget(Some(dweet::budget::Budget::new(m)));
        }
    }
    for note in runner.take_notes() {
        crate::cli::say::err_line(&format!("dweet: {name}: {note}"));
    }
    let mut shower = show::Shower::new(format!("capturing {name}"));
    let opts = dweet::CaptureOptions::new(&name, &frames, &a.out).raw(a.raw);
    let r = dweet::capture_with(&mut runner, &opts, |e| shower.show(e));
    shower.finish()?;
    r?;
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
    let mut settings = a.dweet.settings();
    if a.name == "photon" {
        // The live window's photon dweet: the dweet's own look on every core, at the window's
        // size, unless the flags say otherwise (`--model replay --scale 1` is the JavaScript).
        for (k, v) in dweet::photon::LIVE_DEFAULTS {
            if settings.get_str(k).is_none() {
                settings.set(k, v);
            }
        }
    }
    let mut opts = dweet::window::WindowOptions {
        name: a.name.clone(),
        settings,
        frames: a.frames,
        paused: a.paused,
        screenshot_dir: std::env::current_dir()
            .context("finding the working directory for screenshots")?,
    };
    let mut shower = show::Shower::new("").with_report(a.report);
    let on_event = move |e| shower.show(e);
    let dweet = match js::build(&a.js)? {
        Some((name, dweet)) => {
            a.dweet
                .check_applies("JavaScript given with --js or --code")?;
            opts.name = name;
            dweet
        }
        None => {
            registry::find(&a.name)?;
            a.dweet.check_applies(&a.name)?;
            registry::build(&opts.name, &opts.settings)?
        }
    };
    if !(16..=1920).contains(&a.record_width) {
        anyhow::bail!(
            "--record-width must be from 16 to 1920 pixels, not {}",
            a.record_width
        );
    }
    let mut hooks = dweet::window::live::LiveHooks {
        record_width: a.record_width,
        ..Default::default()
    };
    // The watcher lives as long as the window.
    let _watcher = match (&a.js.js, a.watch) {
        (Some(file), true) if file.as_os_str() != "-" => {
            let (rx, w) = watch::watch(file, a.js.seed.unwrap_or(0), &opts.name)?;
            hooks.reload = Some(rx);
            Some(w)
        }
        (_, true) => anyhow::bail!("--watch needs --js FILE (a file to watch, not stdin)"),
        _ => None,
    };
    let r = dweet::window::live::run_dweet_live(dweet, &opts, hooks, on_event);
    match r {
        Err(e) if e.downcast_ref::<dweet::window::NoDisplay>().is_some() => {
            let what = if a.js.given() {
                "--js FILE"
            } else {
                opts.name.as_str()
            };
            Err(anyhow::anyhow!(
                "{e}. Capture frames headless instead: dweet capture {what} --frames 0,60 --out out"
            ))
        }
        r => r.map(|()| ExitCode::SUCCESS),
    }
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

#[cfg(test)]
mod tests {
    use super::args::Args;
    use clap::Parser;

    const README: &str = include_str!("../../README.md");

    /// The rows of the README table under `heading`: each row's first cell, without its
    /// backticks.
    fn first_cells(heading: &str) -> Vec<String> {
        let start = README
            .find(heading)
            .unwrap_or_else(|| panic!("README has no {heading:?}"));
        README[start..]
            .lines()
            .skip(1)
            .skip_while(|l| !l.starts_with('|'))
            .take_while(|l| l.starts_with('|'))
            .skip(2) // the header and the |---| line
            .map(|l| {
                let cell = l.trim_start_matches('|').split(" | ").next().unwrap_or("");
                cell.trim().trim_matches('`').to_string()
            })
            .collect()
    }

    /// Splits a command as a shell would for the README's commands: words, and '...' quoted.
    fn words(cmd: &str) -> Vec<String> {
        let (mut out, mut word, mut quoted, mut any) = (Vec::new(), String::new(), false, false);
        for ch in cmd.chars() {
            match ch {
                '\'' => {
                    quoted = !quoted;
                    any = true;
                }
                ' ' if !quoted => {
                    if any {
                        out.push(std::mem::take(&mut word));
                        any = false;
                    }
                }
                _ => {
                    word.push(ch);
                    any = true;
                }
            }
        }
        if any {
            out.push(word);
        }
        out
    }

    #[test]
    fn readme_commands_parse() {
        let cmds = first_cells("## Commands");
        assert!(cmds.len() >= 10, "the commands table: {cmds:?}");
        for cmd in cmds {
            let argv = words(&cmd);
            assert_eq!(argv[0], "dweet", "{cmd}");
            if let Err(e) = Args::try_parse_from(&argv) {
                panic!("README command `{cmd}` does not parse: {e}");
            }
        }
        // And a wrong one would be caught.
        assert!(Args::try_parse_from(words("dweet capture default --framez 0")).is_err());
    }

    #[test]
    fn readme_lists_the_registry_s_dweets() {
        let mut listed = first_cells("## The dweets");
        let mut names: Vec<String> = dweet::registry::all()
            .iter()
            .map(|e| e.name.to_string())
            .collect();
        listed.sort();
        names.sort();
        assert_eq!(listed, names, "README's dweets table against the registry");
    }
}
