//! One dweet's memory budget, shared by both sides of the engine, and the refusals it causes.
//!
//! A [`Budget`] is a byte count with a limit. Everything a dweet can make the host hold is
//! charged to it: the QuickJS heap (the engine's allocator charges every block, so `ImageData`,
//! strings, arrays and queued Promise jobs count), the canvas bitmap, the layers a filter or
//! shadow draws on, glyph outlines, and the current path. A request that would pass the limit
//! is refused: QuickJS throws its out-of-memory error (a `RangeError` or `InternalError` the
//! dweet may catch), and a drawing call draws nothing, as a browser that failed to allocate a
//! buffer draws nothing. Either way the host records a [`Refusal`] to report, and goes on.
//!
//! Work is bounded the same way: a drawing call whose cost multiplies (a chain of blurs, text
//! millions of glyphs long) checks the call's deadline ([`Budget::set_deadline`]) as it goes,
//! and stops drawing once it has passed, so the 4.1 s frame limit holds for native calls too.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The default budget: 8 GiB, so two jobs at once (a corpus run beside a capture) fit a 24 GiB
/// machine with room for the rest of the system.
pub const DEFAULT_MEMORY: usize = 8 << 30;

/// The smallest budget accepted: the 1920x1080 canvas, its engine and a few layers.
pub const MIN_MEMORY: usize = 64 << 20;

/// What was refused, for the host to report: the first refusal of a call, and how many.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Refusal {
    /// The first refused request, as one sentence (`x.filter layer of 10.2 GB ...`).
    pub first: String,
    /// How many requests were refused since the last [`Budget::take_refusal`].
    pub count: u64,
}

/// A byte budget shared by a dweet's engine and canvas. Thread-safe, so a canvas stays `Send`.
#[derive(Debug)]
pub struct Budget {
    limit: usize,
    used: AtomicUsize,
    peak: AtomicUsize,
    refused: Mutex<Option<Refusal>>,
    refusals: AtomicU64,
    /// Nanoseconds after `epoch` when the current call must stop; 0: no deadline.
    deadline_ns: AtomicU64,
    epoch: Instant,
}

impl Budget {
    /// A budget of `limit` bytes, nothing used.
    pub fn new(limit: usize) -> Arc<Budget> {
        Arc::new(Budget {
            limit,
            used: AtomicUsize::new(0),
            peak: AtomicUsize::new(0),
            refused: Mutex::new(None),
            refusals: AtomicU64::new(0),
            deadline_ns: AtomicU64::new(0),
            epoch: Instant::now(),
        })
    }

    /// The limit in bytes.
    pub fn limit(&self) -> usize {
        self.limit
    }

    /// Bytes charged now.
    pub fn used(&self) -> usize {
        self.used.load(Ordering::Relaxed)
    }

    /// The most bytes charged at once so far.
    pub fn peak(&self) -> usize {
        self.peak.load(Ordering::Relaxed)
    }

    /// Charges `bytes` if they fit; false (and nothing charged) if they would pass the limit.
    pub fn try_charge(&self, bytes: usize) -> bool {
        let mut cur = self.used.load(Ordering::Relaxed);
        loop {
            let Some(next) = cur.checked_add(bytes).filter(|&n| n <= self.limit) else {
                return false;
            };
            match self
                .used
                .compare_exchange_weak(cur, next, Ordering::Relaxed, Ordering::Relaxed)
            {
                Ok(_) => {
                    self.peak.fetch_max(next, Ordering::Relaxed);
                    return true;
                }
                Err(now) => cur = now,
            }
        }
    }

    /// Gives back `bytes` charged before.
    pub fn release(&self, bytes: usize) {
        let _ = self
            .used
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |u| {
                Some(u.saturating_sub(bytes))
            });
    }

    /// Records a refused request (`what`: a sentence naming it).
    pub fn refuse(&self, what: impl FnOnce() -> String) {
        self.refusals.fetch_add(1, Ordering::Relaxed);
        if let Ok(mut r) = self.refused.lock() {
            match r.as_mut() {
                Some(r) => r.count += 1,
                None => {
                    *r = Some(Refusal {
                        first: what(),
                        count: 1,
                    })
                }
            }
        }
    }

    /// The refusals since the last call, and clears them.
    pub fn take_refusal(&self) -> Option<Refusal> {
        self.refused.lock().ok().and_then(|mut r| r.take())
    }

    /// Every refusal since the budget was made.
    pub fn refusals(&self) -> u64 {
        self.refusals.load(Ordering::Relaxed)
    }

    /// Sets (or with `None` clears) the deadline of the current call.
    pub fn set_deadline(&self, at: Option<Instant>) {
        let ns = at.map_or(0, |d| {
            (d.saturating_duration_since(self.epoch).as_nanos() as u64).max(1)
        });
        self.deadline_ns.store(ns, Ordering::Relaxed);
    }

    /// True once the current call's deadline has passed.
    pub fn past_deadline(&self) -> bool {
        let d = self.deadline_ns.load(Ordering::Relaxed);
        d != 0 && self.epoch.elapsed().as_nanos() as u64 >= d
    }
}

/// Bytes held against a budget, given back when dropped. A clone holds nothing (the clone of a
/// canvas is the caller's copy, outside the dweet's budget).
#[derive(Debug, Default)]
pub struct Charge {
    budget: Option<Arc<Budget>>,
    bytes: usize,
}

impl Clone for Charge {
    fn clone(&self) -> Self {
        Charge::default()
    }
}

impl Charge {
    /// Charges `bytes` to `budget`; `None` when they do not fit.
    pub fn new(budget: &Arc<Budget>, bytes: usize) -> Option<Charge> {
        budget.try_charge(bytes).then(|| Charge {
            budget: Some(budget.clone()),
            bytes,
        })
    }

    /// The budget it is held against.
    pub fn budget(&self) -> Option<&Arc<Budget>> {
        self.budget.as_ref()
    }

    /// A charge of 0 bytes against the same budget, to grow later.
    pub fn empty_twin(&self) -> Charge {
        Charge {
            budget: self.budget.clone(),
            bytes: 0,
        }
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    /// Grows the charge to `bytes` in total (shrinking gives back the difference); false, and
    /// unchanged, when the growth does not fit. Without a budget it always succeeds.
    pub fn resize(&mut self, bytes: usize) -> bool {
        let Some(b) = &self.budget else {
            return true;
        };
        if bytes > self.bytes {
            if !b.try_charge(bytes - self.bytes) {
                return false;
            }
        } else {
            b.release(self.bytes - bytes);
        }
        self.bytes = bytes;
        true
    }
}

impl Drop for Charge {
    fn drop(&mut self) {
        if let Some(b) = &self.budget {
            b.release(self.bytes);
        }
    }
}

/// A byte count for a message: `1.5 GB`, `512 MB`, `12 kB` (decimal units).
pub fn bytes_text(n: u64) -> String {
    let f = n as f64;
    if f >= 1e9 {
        format!("{:.1} GB", f / 1e9)
    } else if f >= 1e6 {
        format!("{:.1} MB", f / 1e6)
    } else if f >= 1e3 {
        format!("{:.1} kB", f / 1e3)
    } else {
        format!("{n} bytes")
    }
}

/// Parses a size such as `8G`, `512M`, `300000000`, `1.5GiB` (K, M, G, T: powers of 1024; a
/// trailing `B` or `iB` is allowed).
pub fn parse_size(s: &str) -> Result<usize, String> {
    let t = s.trim();
    let lower = t.to_ascii_lowercase();
    let body = lower
        .strip_suffix("ib")
        .or_else(|| lower.strip_suffix('b'))
        .unwrap_or(&lower);
    let (num, mul) = match body.chars().last() {
        Some('k') => (&body[..body.len() - 1], 1u64 << 10),
        Some('m') => (&body[..body.len() - 1], 1 << 20),
        Some('g') => (&body[..body.len() - 1], 1 << 30),
        Some('t') => (&body[..body.len() - 1], 1 << 40),
        _ => (body, 1),
    };
    let v: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a size: use a number of bytes or 512M, 8G"))?;
    let bytes = v * mul as f64;
    if !(bytes.is_finite() && bytes >= 0.0) || bytes > usize::MAX as f64 {
        return Err(format!(
            "{s:?} is not a size: use a number of bytes or 512M, 8G"
        ));
    }
    Ok(bytes as usize)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn charges_fit_or_are_refused_and_come_back() {
        let b = Budget::new(1000);
        let a = Charge::new(&b, 600).expect("fits");
        assert!(Charge::new(&b, 500).is_none());
        assert_eq!(b.used(), 600);
        let mut c = Charge::new(&b, 300).unwrap();
        assert!(!c.resize(500));
        assert!(c.resize(400));
        assert_eq!(b.used(), 1000);
        drop(a);
        drop(c);
        assert_eq!((b.used(), b.peak()), (0, 1000));
        assert!(!b.try_charge(usize::MAX));
    }

    #[test]
    fn refusals_are_counted_and_the_first_kept() {
        let b = Budget::new(10);
        b.refuse(|| "one".into());
        b.refuse(|| "two".into());
        assert_eq!(
            b.take_refusal(),
            Some(Refusal {
                first: "one".into(),
                count: 2
            })
        );
        assert_eq!(b.take_refusal(), None);
        assert_eq!(b.refusals(), 2);
    }

    #[test]
    fn sizes() {
        assert_eq!(parse_size("8G"), Ok(8 << 30));
        assert_eq!(parse_size("512MiB"), Ok(512 << 20));
        assert_eq!(parse_size("1000"), Ok(1000));
        assert_eq!(parse_size("1.5k"), Ok(1536));
        assert!(parse_size("lots").is_err());
        assert!(parse_size("-1G").is_err());
        assert_eq!(bytes_text(10_200_000_000), "10.2 GB");
    }
}
