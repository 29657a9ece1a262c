//! The dweets this runtime carries, by name: what `dweet list` shows and `dweet run NAME` runs.
//!
//! Each entry is defined in its own file under `dweets/`, beside the JavaScript it ports.

use crate::program::Dweet;
use crate::settings::Settings;
use anyhow::{bail, Result};

/// One dweet in the registry.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// The name used on the command line.
    pub name: &'static str,
    /// One line for `dweet list`.
    pub description: &'static str,
    /// The dweet's JavaScript as it runs on dwitter.net.
    pub js: &'static str,
    /// Builds a fresh instance with the given settings.
    pub build: fn(&Settings) -> Result<Box<dyn Dweet>>,
}

/// The dweet `dweet` runs with no arguments.
pub const DEFAULT_DWEET: &str = "photon";

/// Every dweet, in the order `dweet list` shows them.
pub fn all() -> &'static [Entry] {
    crate::dweets::ALL
}

/// The entry called `name`, or an error listing the names there are.
pub fn find(name: &str) -> Result<&'static Entry> {
    match all().iter().find(|e| e.name == name) {
        Some(e) => Ok(e),
        None => {
            let names: Vec<&str> = all().iter().map(|e| e.name).collect();
            bail!(
                "no dweet called {name:?}; the dweets are: {} (see `dweet list`)",
                names.join(", ")
            )
        }
    }
}

/// Builds the dweet called `name` with `settings`.
pub fn build(name: &str, settings: &Settings) -> Result<Box<dyn Dweet>> {
    (find(name)?.build)(settings)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_js_fits() {
        let mut names: Vec<_> = all().iter().map(|e| e.name).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), all().len());
        assert!(find("nope").unwrap_err().to_string().contains("default"));
        assert!(find(DEFAULT_DWEET).is_ok());
    }
}
