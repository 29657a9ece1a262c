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
        let mut code = String::new();
        std::io::stdin()
            .read_to_string(&mut code)
            .context("reading the dweet's JavaScript from stdin")?;
        return Ok(Some(Source {
            name: "stdin".into(),
            code,
        }));
    }
    let code = std::fs::read_to_string(path)
        .with_context(|| format!("reading the dweet's JavaScript from {}", path.display()))?;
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

/// The dweet for the flags: `None` when no JavaScript was given.
#[cfg(feature = "js")]
pub fn build(f: &JsFlags) -> Result<Option<(String, Box<dyn dweet::Dweet>)>> {
    let Some(src) = source(f)? else {
        return Ok(None);
    };
    let opts = dweet::js::JsOptions {
        seed: f.seed.unwrap_or(0),
        ..Default::default()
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

/// The dweet for the flags: `None` when no JavaScript was given.
#[cfg(not(feature = "js"))]
pub fn build(f: &JsFlags) -> Result<Option<(String, Box<dyn dweet::Dweet>)>> {
    if f.given() {
        anyhow::bail!("this build cannot run JavaScript (built without the `js` feature); rebuild with `cargo build --features js`");
    }
    Ok(None)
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
        if let (Some(e), false) = (self.inner.last_error(), paused) {
            if let Some(line) = self.log.record(&e.message) {
                eprintln!("dweet: {} frame {}: {line}", self.name, self.n);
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
