//! The report of `dweet corpus`: shares per class, top missing APIs and errors, time per
//! frame, and the comparison with Node's results.

use super::CorpusArgs;
use anyhow::{Context as _, Result};
use dweet::js::corpus::{self, Outcome, Status};
use dweet::js::JsOptions;
use serde::Deserialize;
use std::collections::{BTreeMap, HashMap};
use std::io::Write;
use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// One dweet of Node's results file.
#[derive(Debug, Clone, Deserialize)]
pub struct NodeOutcome {
    /// The dweet's id.
    pub id: u64,
    /// `clean` or `error`.
    pub status: String,
    /// `String(e)` of the first error.
    #[serde(default)]
    pub error: Option<String>,
    /// Wall time per frame in Node.
    #[serde(default)]
    pub ms_per_frame: Option<f64>,
}

#[derive(Debug, Deserialize)]
struct NodeFile {
    dweets: Vec<NodeOutcome>,
}

/// The error's name: the text before the first `:` (`TypeError`), or the whole text.
pub fn error_name(e: &str) -> &str {
    e.split_once(':').map_or(e, |(n, _)| n).trim()
}

/// True when our outcome ends as Node's: both clean, or both throwing an error of one name.
pub fn matches_node(ours: &Outcome, node: &NodeOutcome) -> bool {
    match (ours.status, node.status.as_str()) {
        (Status::Clean, "clean") => true,
        (Status::Error, "error") => {
            let a = ours.error.as_deref().map(error_name);
            let b = node.error.as_deref().map(error_name);
            a.is_some() && a == b
        }
        _ => false,
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

pub(super) fn run(a: CorpusArgs) -> Result<ExitCode> {
    let mut entries = corpus::load(&a.corpus)?;
    if let Some(n) = a.take {
        entries.truncate(n);
    }
    let node: Option<HashMap<u64, NodeOutcome>> = match &a.node {
        None => None,
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .with_context(|| format!("reading Node's results {}", p.display()))?;
            let f: NodeFile = serde_json::from_str(&text)
                .with_context(|| format!("parsing Node's results {}", p.display()))?;
            Some(f.dweets.into_iter().map(|d| (d.id, d)).collect())
        }
    };
    let opts = JsOptions {
        seed: a.seed,
        frame_limit: Duration::from_millis(a.frame_limit_ms),
    };
    let started = Instant::now();
    let done = AtomicU64::new(0);
    let bar = Mutex::new(crate::cli::progress::Progress::new(
        entries.len() as u64,
        "corpus",
    ));
    let outcomes = corpus::run_all(&entries, a.frames, opts, || {
        let n = done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Ok(mut b) = bar.lock() {
            b.set(n);
        }
    });
    if let Ok(b) = bar.lock() {
        b.finish();
    }
    let wall = started.elapsed();

    let total = outcomes.len();
    let count = |s: Status| outcomes.iter().filter(|o| o.status == s).count();
    let (clean, error, missing) = (
        count(Status::Clean),
        count(Status::Error),
        count(Status::Missing),
    );
    let mut apis: BTreeMap<&str, usize> = BTreeMap::new();
    for o in &outcomes {
        for m in &o.missing {
            *apis.entry(m).or_default() += 1;
        }
    }
    let mut apis: Vec<(&str, usize)> = apis.into_iter().collect();
    apis.sort_by(|x, y| y.1.cmp(&x.1).then(x.0.cmp(y.0)));
    let mut errors: BTreeMap<String, usize> = BTreeMap::new();
    for o in outcomes.iter().filter(|o| o.status == Status::Error) {
        let e = o.error.clone().unwrap_or_default();
        *errors.entry(dweet::form_of(&e)).or_default() += 1;
    }
    let mut errors: Vec<(String, usize)> = errors.into_iter().collect();
    errors.sort_by(|x, y| y.1.cmp(&x.1).then(x.0.cmp(&y.0)));
    let ms: Vec<f64> = outcomes.iter().map(|o| o.ms_per_frame).collect();
    let ms_median = median(ms.clone());
    let ms_mean = ms.iter().sum::<f64>() / ms.len().max(1) as f64;

    // Against Node.
    let cmp = node.as_ref().map(|node| {
        let both: Vec<(&Outcome, &NodeOutcome)> = outcomes
            .iter()
            .filter_map(|o| node.get(&o.id).map(|n| (o, n)))
            .collect();
        let same = both.iter().filter(|(o, n)| matches_node(o, n)).count();
        let node_ms = median(both.iter().filter_map(|(_, n)| n.ms_per_frame).collect());
        let ours_ms = median(both.iter().map(|(o, _)| o.ms_per_frame).collect());
        let differ: Vec<serde_json::Value> = both
            .iter()
            .filter(|(o, n)| !matches_node(o, n))
            .map(|(o, n)| {
                serde_json::json!({"id": o.id, "ours": o.status.name(), "our_error": o.error,
                    "missing": o.missing, "node": n.status, "node_error": n.error})
            })
            .collect();
        (both.len(), same, ours_ms, node_ms, differ)
    });

    let mut out = std::io::stdout().lock();
    if a.json {
        let mut j = serde_json::json!({
            "corpus": a.corpus.display().to_string(),
            "frames": a.frames,
            "seed": a.seed,
            "dweets_run": total,
            "counts": {"clean": clean, "error": error, "missing": missing},
            "missing_apis": apis.iter().map(|(k, v)| serde_json::json!({"api": k, "dweets": v})).collect::<Vec<_>>(),
            "ms_per_frame": {"median": ms_median, "mean": ms_mean},
            "wall_seconds": wall.as_secs_f64(),
            "dweets": outcomes,
        });
        if let Some((n, same, ours_ms, node_ms, differ)) = &cmp {
            j["node"] = serde_json::json!({"compared": n, "same_outcome": same,
                "ms_per_frame_median": {"ours": ours_ms, "node": node_ms}, "differ": differ});
        }
        writeln!(out, "{}", serde_json::to_string_pretty(&j)?)?;
        return Ok(ExitCode::SUCCESS);
    }
    let pct = |n: usize| 100.0 * n as f64 / total.max(1) as f64;
    writeln!(
        out,
        "corpus: {total} dweets from {}, {} frames each, seed {} ({:.1} s)",
        a.corpus.display(),
        a.frames,
        a.seed,
        wall.as_secs_f64()
    )?;
    writeln!(out, "  clean    {clean:5}  {:5.1}%", pct(clean))?;
    writeln!(out, "  throws   {error:5}  {:5.1}%", pct(error))?;
    writeln!(
        out,
        "  missing  {missing:5}  {:5.1}%  (uses an API dweet lacks)",
        pct(missing)
    )?;
    writeln!(out, "top missing APIs (dweets):")?;
    for (k, v) in apis.iter().take(15) {
        writeln!(out, "  {v:5}  {k}")?;
    }
    writeln!(out, "top errors (dweets):")?;
    for (k, v) in errors.iter().take(15) {
        writeln!(out, "  {v:5}  {}", one_line(k))?;
    }
    writeln!(
        out,
        "ms per frame: median {ms_median:.2}, mean {ms_mean:.2}"
    )?;
    if let Some((n, same, ours_ms, node_ms, _)) = cmp {
        writeln!(
            out,
            "against Node: {same} of {n} ({:.1}%) end the same (clean, or the same error name); ms per frame median {ours_ms:.2} here, {node_ms:.2} in Node",
            100.0 * same as f64 / n.max(1) as f64
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

/// `s` on one line, at most 120 characters.
fn one_line(s: &str) -> String {
    let flat = s.split_whitespace().collect::<Vec<_>>().join(" ");
    if flat.chars().count() <= 120 {
        return flat;
    }
    let mut t: String = flat.chars().take(119).collect();
    t.push('…');
    t
}
