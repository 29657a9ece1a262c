//! `dweet corpus` in child processes: each worker is this binary run as `dweet corpus
//! --worker`, reading dweets as JSON lines on stdin and writing one outcome a line on stdout.
//! The parent hands each worker one dweet at a time, so when a dweet takes its process down (an
//! abort, a signal, a crash of the engine) the parent knows which, records it as a `crash`
//! outcome, and starts a new worker for the rest: one dweet's failure never loses another's
//! result. Each outcome is passed to `on_outcome` as soon as it arrives (written to
//! `--results` as a JSON line, so a killed run keeps what it finished).

use anyhow::{Context as _, Result};
use dweet::js::corpus::{self, Entry, Outcome};
use dweet::js::JsOptions;
use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The worker's side: runs each dweet read from stdin and prints its outcome, flushed.
pub fn serve(frames: u64, opts: JsOptions) -> Result<()> {
    let stdin = std::io::stdin();
    let mut out = std::io::stdout().lock();
    for line in stdin.lock().lines() {
        let line = line.context("reading a dweet from the corpus runner")?;
        if line.trim().is_empty() {
            continue;
        }
        let e: Entry = serde_json::from_str(&line).context("parsing a dweet from the runner")?;
        let o = corpus::run_one(&e, frames, opts);
        writeln!(out, "{}", serde_json::to_string(&o)?)?;
        out.flush()?;
    }
    Ok(())
}

/// How the parent starts a worker.
#[derive(Debug, Clone)]
pub struct WorkerCommand {
    /// The arguments after the binary's path.
    pub args: Vec<String>,
}

struct Worker {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

impl Worker {
    fn start(cmd: &WorkerCommand) -> Result<Worker> {
        let exe = std::env::current_exe().context("finding the dweet binary to run workers")?;
        let mut child = Command::new(exe)
            .args(&cmd.args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .context("starting a corpus worker")?;
        let stdin = child.stdin.take().context("worker stdin")?;
        let stdout = BufReader::new(child.stdout.take().context("worker stdout")?);
        Ok(Worker {
            child,
            stdin,
            stdout,
        })
    }

    /// Runs one dweet; `Err` with the reason when the worker died on it.
    fn run(&mut self, e: &Entry) -> std::result::Result<Outcome, String> {
        let line = serde_json::to_string(e).map_err(|x| x.to_string())?;
        if writeln!(self.stdin, "{line}")
            .and_then(|_| self.stdin.flush())
            .is_err()
        {
            return Err(self.death());
        }
        let mut reply = String::new();
        match self.stdout.read_line(&mut reply) {
            Ok(n) if n > 0 => serde_json::from_str(&reply)
                .map_err(|x| format!("InternalError: the worker's answer did not parse: {x}")),
            _ => Err(self.death()),
        }
    }

    /// Why the worker is gone, once it has exited.
    fn death(&mut self) -> String {
        let status = self.child.wait();
        let how = match status {
            Ok(s) => describe_exit(s),
            Err(e) => format!("could not be waited for: {e}"),
        };
        format!("InternalError: the dweet took its worker process down ({how}); the other dweets' results are kept")
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[cfg(unix)]
fn describe_exit(s: std::process::ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (s.code(), s.signal()) {
        (Some(c), _) => format!("exit status {c}"),
        (None, Some(6)) => "signal 6, SIGABRT".into(),
        (None, Some(9)) => "signal 9, SIGKILL".into(),
        (None, Some(11)) => "signal 11, SIGSEGV".into(),
        (None, Some(sig)) => format!("signal {sig}"),
        (None, None) => "an unknown status".into(),
    }
}

#[cfg(not(unix))]
fn describe_exit(s: std::process::ExitStatus) -> String {
    format!("{s}")
}

/// Runs `entries` on `workers` child processes; returns the outcomes in the entries' order,
/// calling `on_outcome` with each as it arrives.
pub fn run_all(
    entries: &[Entry],
    workers: usize,
    cmd: &WorkerCommand,
    on_outcome: impl Fn(&Outcome) + Sync,
) -> Result<Vec<Outcome>> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Outcome>>> = Mutex::new(vec![None; entries.len()]);
    let start_error: Mutex<Option<anyhow::Error>> = Mutex::new(None);
    std::thread::scope(|s| {
        for _ in 0..workers.clamp(1, entries.len().max(1)) {
            s.spawn(|| {
                let mut w: Option<Worker> = None;
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(e) = entries.get(i) else { break };
                    if w.is_none() {
                        match Worker::start(cmd) {
                            Ok(x) => w = Some(x),
                            Err(err) => {
                                if let Ok(mut se) = start_error.lock() {
                                    se.get_or_insert(err);
                                }
                                break;
                            }
                        }
                    }
                    let o = match w.as_mut().map(|x| x.run(e)) {
                        Some(Ok(o)) => o,
                        Some(Err(why)) => {
                            w = None; // dead: a new one for the next dweet
                            Outcome::failed(e.id, "crash", why)
                        }
                        None => break,
                    };
                    on_outcome(&o);
                    if let Ok(mut r) = results.lock() {
                        r[i] = Some(o);
                    }
                }
            });
        }
    });
    if let Some(e) = start_error.into_inner().ok().flatten() {
        return Err(e);
    }
    let r = results.into_inner().unwrap_or_default();
    Ok(r.into_iter().flatten().collect())
}
