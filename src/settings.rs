//! Per-dweet settings from the command line (`--model cube`, `--photons 1000`), as a small
//! typed key/value bag, so the registry can build any dweet without knowing its options.

use std::collections::BTreeMap;
use std::str::FromStr;

/// Named settings for a dweet. Unknown keys are ignored by dweets that do not use them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Settings {
    values: BTreeMap<String, String>,
}

impl Settings {
    /// No settings: every dweet's defaults.
    pub fn new() -> Self {
        Self::default()
    }

    /// Sets `key` to `value`.
    pub fn set(&mut self, key: &str, value: impl ToString) -> &mut Self {
        self.values.insert(key.to_string(), value.to_string());
        self
    }

    /// Builder form of [`set`](Self::set).
    pub fn with(mut self, key: &str, value: impl ToString) -> Self {
        self.set(key, value);
        self
    }

    /// The raw string for `key`.
    pub fn get_str(&self, key: &str) -> Option<&str> {
        self.values.get(key).map(String::as_str)
    }

    /// `key` parsed as `T`; `Ok(None)` when absent, an error naming the key when it does not parse.
    pub fn get<T: FromStr>(&self, key: &str) -> anyhow::Result<Option<T>> {
        match self.values.get(key) {
            None => Ok(None),
            Some(v) => v
                .parse::<T>()
                .map(Some)
                .map_err(|_| anyhow::anyhow!("invalid value {v:?} for setting --{key}")),
        }
    }
}
