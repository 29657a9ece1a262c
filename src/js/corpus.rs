//! A corpus of real dweets (`../shared/dweets-corpus.json`: id, author, code as posted), run
//! headless and classified, for `dweet corpus`.
//!
//! Each dweet runs in its own engine for N frames on the site's clock, with `Math.random`
//! seeded. It is then:
//! - `clean`: no frame threw;
//! - `missing`: it touched a browser API this runtime lacks (named), whatever else happened;
//! - `error`: some frame threw (or did not compile, or timed out), and no missing API was
//!   touched: the first error is kept, to be checked against what a browser throws.
//!
//! Dweets run in parallel (rayon), one engine per dweet, so the result does not depend on the
//! thread count. [`run_one`] is what one worker of `dweet corpus` runs for each dweet; the
//! binary runs workers as child processes, so that a dweet that takes its process down costs
//! that dweet's result only.

use super::{JsDweet, JsErrorKind, JsOptions};
use crate::Dweet as _;
use anyhow::{Context as _, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

/// One dweet of the corpus file.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq, Eq)]
pub struct Entry {
    /// The dweet's id on dwitter.net.
    pub id: u64,
    /// Its author.
    #[serde(default)]
    pub author: String,
    /// The body of `u(t)`, as posted.
    pub code: String,
}

#[derive(Debug, Deserialize)]
struct File {
    dweets: Vec<Entry>,
}

/// Reads a corpus file: `{"dweets": [{"id", "author", "code"}, ...]}`.
pub fn load(path: &Path) -> Result<Vec<Entry>> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("reading the corpus {}", path.display()))?;
    let f: File = serde_json::from_str(&text)
        .with_context(|| format!("parsing the corpus {}", path.display()))?;
    Ok(f.dweets)
}

/// A dweet's class after its run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, PartialOrd, Ord)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Every frame ran without an exception.
    Clean,
    /// A frame threw, and no missing API was touched.
    Error,
    /// A missing API was touched.
    Missing,
}

impl Status {
    /// `clean`, `error` or `missing`.
    pub fn name(self) -> &'static str {
        match self {
            Status::Clean => "clean",
            Status::Error => "error",
            Status::Missing => "missing",
        }
    }
}

/// What one dweet did.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Outcome {
    /// The dweet's id.
    pub id: u64,
    /// Its class.
    pub status: Status,
    /// The first error's text (`String(e)`), if any frame threw.
    pub error: Option<String>,
    /// The first error's kind (`syntax`, `exception`, `timeout`, `missing-api`; `crash` when
    /// the dweet took its worker process down, `engine` when the engine could not start).
    pub kind: Option<String>,
    /// The frame of the first error.
    pub error_frame: Option<u64>,
    /// The missing APIs it touched.
    pub missing: Vec<String>,
    /// Frames that threw.
    pub error_frames: u64,
    /// Wall time per frame, in milliseconds.
    pub ms_per_frame: f64,
    /// True when a call ran past the frame limit: the dweet was paused there, as the site
    /// pauses it, and `u` was not called again.
    #[serde(default)]
    pub paused: bool,
    /// The first request the memory budget refused (a buffer not allocated, a draw stopped at
    /// the deadline), if any.
    #[serde(default)]
    pub refused: Option<String>,
    /// The most memory the dweet's engine and canvas held at once, in bytes.
    #[serde(default)]
    pub peak_bytes: u64,
}

impl Outcome {
    /// The outcome of a dweet that never ran to the end: `kind` and the `error` text.
    pub fn failed(id: u64, kind: &str, error: String) -> Outcome {
        Outcome {
            id,
            status: Status::Error,
            error: Some(error),
            kind: Some(kind.to_string()),
            error_frame: None,
            missing: vec![],
            error_frames: 0,
            ms_per_frame: 0.0,
            paused: false,
            refused: None,
            peak_bytes: 0,
        }
    }
}

/// Runs one dweet for `frames` frames on the site's clock (as [`crate::Runner`] does), with
/// panics caught (a panic would be a bug of this runtime, reported as an `InternalError`).
pub fn run_one(e: &Entry, frames: u64, opts: JsOptions) -> Outcome {
    let started = Instant::now();
    let mut out = Outcome::failed(e.id, "", String::new());
    (out.status, out.error, out.kind) = (Status::Clean, None, None);
    let mut d = match JsDweet::new(&e.code, opts) {
        Ok(d) => d,
        Err(err) => return Outcome::failed(e.id, "engine", format!("InternalError: {err:#}")),
    };
    let mut x = crate::Context::new();
    let mut ran = 0;
    for n in 0..frames {
        x.set_frame(crate::clock::frame_of(n));
        let t = crate::clock::t_of(n);
        let r = crate::runner::call_guarded(|| d.frame(t, &mut x));
        ran += 1;
        let err = match r {
            Err(panic) => Some((
                JsErrorKind::Exception,
                format!("InternalError: panic: {panic}"),
            )),
            Ok(()) => d.last_error().map(|e| (e.kind, e.message.clone())),
        };
        if let Some((kind, message)) = err {
            out.error_frames += 1;
            if out.error.is_none() {
                out.error = Some(message);
                out.kind = Some(kind.name().to_string());
                out.error_frame = Some(n);
            }
        }
        if out.refused.is_none() {
            out.refused = d.last_refusal().map(|r| r.first.clone());
        }
        if d.timed_out() {
            out.paused = true;
            break; // paused for good, as the site pauses it: u is not called again
        }
    }
    out.peak_bytes = d.budget().peak() as u64;
    out.ms_per_frame = started.elapsed().as_secs_f64() * 1000.0 / ran.max(1) as f64;
    out.missing = d.missing_apis();
    out.status = if !out.missing.is_empty() {
        Status::Missing
    } else if out.error.is_some() {
        Status::Error
    } else {
        Status::Clean
    };
    out
}

/// Runs every entry (in parallel) and returns the outcomes in the entries' order. Each
/// dweet gets the caller's math profile ([`MathProfile::current`](crate::MathProfile::current)),
/// whichever worker thread runs it.
pub fn run_all(
    entries: &[Entry],
    frames: u64,
    opts: JsOptions,
    on_done: impl Fn() + Sync,
) -> Vec<Outcome> {
    let math = crate::MathProfile::current();
    entries
        .par_iter()
        .map(|e| {
            let o = math.scoped(|| run_one(e, frames, opts));
            on_done();
            o
        })
        .collect()
}
