//! `dweet corpus`: runs every dweet of a corpus file headless and reports how many run
//! cleanly, throw, or touch a missing API (see [`dweet::js::corpus`]); with `--node`, how many
//! end as they do in Node with a Skia canvas, and the time per frame on both sides.

use anyhow::Result;
use clap::Args as ClapArgs;
use std::path::PathBuf;
use std::process::ExitCode;

/// The corpus file's path, relative to the project directory (it is never copied into it).
pub const DEFAULT_CORPUS: &str = "../shared/dweets-corpus.json";

/// `dweet corpus`.
#[derive(Debug, Clone, ClapArgs)]
pub struct CorpusArgs {
    /// Frames to run each dweet for.
    #[arg(long, value_name = "N", default_value_t = 120)]
    pub frames: u64,
    /// Print the results as JSON (one object with every dweet's outcome).
    #[arg(long)]
    pub json: bool,
    /// The corpus file: {"dweets": [{"id", "author", "code"}, ...]}.
    #[arg(long, value_name = "PATH", default_value = DEFAULT_CORPUS)]
    pub corpus: PathBuf,
    /// Node's results for the same dweets: {"dweets": [{"id", "status": "clean"|"error",
    /// "error", "ms_per_frame"}]}, to count the dweets that end as in a browser.
    #[arg(long, value_name = "FILE")]
    pub node: Option<PathBuf>,
    /// Run only the first N dweets of the corpus (a fixed sample).
    #[arg(long, value_name = "N")]
    pub take: Option<usize>,
    /// Math.random seed (mulberry32; default 0).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u32,
    /// Frame time limit in milliseconds (the site's is 4100).
    #[arg(long, value_name = "MS", default_value_t = 4100)]
    pub frame_limit_ms: u64,
}

/// Runs `dweet corpus`.
#[cfg(not(feature = "js"))]
pub fn run(_a: CorpusArgs) -> Result<ExitCode> {
    anyhow::bail!("this build cannot run JavaScript (built without the `js` feature); rebuild with `cargo build --features js`")
}

/// Runs `dweet corpus`.
#[cfg(feature = "js")]
pub fn run(a: CorpusArgs) -> Result<ExitCode> {
    report::run(a)
}

#[cfg(feature = "js")]
#[path = "corpus_report.rs"]
mod report;
