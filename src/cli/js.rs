//! `--js FILE` (or `-` for stdin) and `--code CODE`: a dweet's JavaScript in place of a
//! registered dweet, for `dweet run` and `dweet capture`. Without the `js` feature the flags
//! still parse, and using them is a one-line error.

use super::args::JsFlags;
use anyhow::{Context as _, Result};
use std::io::Read;

/// The JavaScript given on the command line, and the name its frames are saved under.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Source {
    /// `code` for `--code`, `stdin` for `--js -`, else the file's stem (letters, digits, `-`, `_`).
    pub name: String,
    /// The body of `u(t)`, as posted.
    pub code: String,
}

/// Reads the JavaScript the flags name, if any.
pub fn source(f: &JsFlags) -> Result<Option<Source>> {
    if let Some(code) = &f.code {
        return Ok(Some(Source {
            name: "code".into(),
            code: code.clone(),
        }));
    }
    let Some(path) = &f.js else { return Ok(None) };
    if path.as_os_str() == "-" {
        let code = read_limited(std::io::stdin().lock(), "stdin")?;
        return Ok(Some(Source {
            name: "stdin".into(),
            code,
        }));
    }
    let file = std::fs::File::open(path)
        .with_context(|| format!("reading the dweet's JavaScript from {}", path.display()))?;
    let code = read_limited(file, &path.display().to_string())?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    Ok(Some(Source {
        name: if name.is_empty() { "js".into() } else { name },
        code,
    }))
}

/// The most JavaScript `--js` reads: 16 MiB (a dweet is 140 characters; the longest file the
/// project runs is a few kilobytes).
pub const MAX_CODE_BYTES: u64 = 16 << 20;

/// Reads at most [`MAX_CODE_BYTES`] of UTF-8 from `r` (`what` names it), with a clear error past
/// that, instead of reading `/dev/zero` until memory runs out.
pub fn read_limited(r: impl Read, what: &str) -> Result<String> {
    let mut bytes = Vec::new();
    r.take(MAX_CODE_BYTES + 1)
        .read_to_end(&mut bytes)
        .with_context(|| format!("reading the dweet's JavaScript from {what}"))?;
    if bytes.len() as u64 > MAX_CODE_BYTES {
        anyhow::bail!(
            "the dweet's JavaScript from {what} is longer than {} MiB, the most --js reads",
            MAX_CODE_BYTES >> 20
        );
    }
    String::from_utf8(bytes)
        .map_err(|e| anyhow::anyhow!("the dweet's JavaScript from {what} is not UTF-8: {e}"))
}

/// The dweet for the flags: `None` when no JavaScript was given.
#[cfg(feature = "js")]
pub fn build(f: &JsFlags) -> Result<Option<(String, Box<dyn dweet::Dweet>)>> {
    build_with_limit(f, dweet::FRAME_LIMIT)
}

/// [`build`], with the engine's frame limit `limit` instead of the site's.
#[cfg(feature = "js")]
pub fn build_with_limit(
    f: &JsFlags,
    limit: std::time::Duration,
) -> Result<Option<(String, Box<dyn dweet::Dweet>)>> {
    let Some(src) = source(f)? else {
        return Ok(None);
    };
    let opts = dweet::js::JsOptions {
        seed: f.seed.unwrap_or(0),
        memory: f.memory.unwrap_or(dweet::budget::DEFAULT_MEMORY),
        frame_limit: limit,
    };
    let d = dweet::js::JsDweet::new(&src.code, opts)?;
    Ok(Some((
        src.name.clone(),
        Box::new(Reporting {
            name: src.name,
            inner: d,
            log: Default::default(),
            n: 0,
        }),
    )))
}

/// A JavaScript dweet from `code` that reports its errors on stderr, or the syntax error that
/// keeps it from running (for `--watch`, which then keeps the last good version).
#[cfg(feature = "js")]
pub fn build_source(name: &str, code: &str, seed: u32) -> Result<Box<dyn dweet::Dweet>> {
    let opts = dweet::js::JsOptions {
        seed,
        ..Default::default()
    };
    let mut d = dweet::js::JsDweet::new(code, opts)?;
    if let Some(e) = d.check_syntax() {
        anyhow::bail!("{e}");
    }
    Ok(Box::new(Reporting {
        name: name.to_string(),
        inner: d,
        log: Default::default(),
        n: 0,
    }))
}

/// The dweet for the flags: `None` when no JavaScript was given.
#[cfg(not(feature = "js"))]
pub fn build(f: &JsFlags) -> Result<Option<(String, Box<dyn dweet::Dweet>)>> {
    if f.given() {
        anyhow::bail!("this build cannot run JavaScript (built without the `js` feature); rebuild with `cargo build --features js`");
    }
    Ok(None)
}

/// [`build`]; the limit has no engine to go to.
#[cfg(not(feature = "js"))]
pub fn build_with_limit(
    f: &JsFlags,
    _limit: std::time::Duration,
) -> Result<Option<(String, Box<dyn dweet::Dweet>)>> {
    build(f)
}

/// A JavaScript dweet that prints its errors to stderr, each kind once and then at 10, 100, ...
/// repeats ([`dweet::ErrorLog`]).
#[cfg(feature = "js")]
struct Reporting {
    name: String,
    inner: dweet::js::JsDweet,
    log: dweet::ErrorLog,
    n: u64,
}

#[cfg(feature = "js")]
impl std::fmt::Debug for Reporting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Reporting")
            .field("name", &self.name)
            .finish()
    }
}

#[cfg(feature = "js")]
impl dweet::Dweet for Reporting {
    fn frame(&mut self, t: f64, x: &mut dweet::Context) {
        let paused = self.inner.timed_out();
        self.inner.frame(t, x);
        if !paused {
            if let Some(r) = self.inner.last_refusal() {
                let more = if r.count > 1 {
                    format!(" ({} requests refused in this frame)", r.count)
                } else {
                    String::new()
                };
                if let Some(line) = self.log.record(&format!("{}{more}", r.first)) {
                    crate::cli::say::err_line(&format!(
                        "dweet: {} frame {}: {line}",
                        self.name, self.n
                    ));
                }
            }
            if let Some(e) = self.inner.last_error() {
                let text = if self.inner.timed_out() {
                    format!("{} (u is no longer called)", e.message)
                } else {
                    e.message.clone()
                };
                if let Some(line) = self.log.record(&text) {
                    crate::cli::say::err_line(&format!(
                        "dweet: {} frame {}: {line}",
                        self.name, self.n
                    ));
                }
            }
        }
        self.n += 1;
    }

    fn status(&self) -> Option<String> {
        self.inner.status()
    }

    fn pointer(&mut self, ev: &dweet::PointerEvent, x: &mut dweet::Context) {
        self.inner.pointer(ev, x);
    }
}
