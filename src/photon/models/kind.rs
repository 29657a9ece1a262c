//! The list of photon models, in one place: [`ModelKind`], with each model's name on the
//! command line, its accepted aliases and its one-line help. Everything that lists the models
//! (the CLI's `--model` help and errors, the registry's description, the README and
//! `docs/photon.md`) is generated from this list or checked against it (`tests/photon/models.rs`).

/// Which photon model, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ModelKind {
    /// The JavaScript replayed operation by operation: the faithful model.
    #[default]
    Replay,
    /// The replay's physics in independent chains on every core, flights in closed form.
    Chains,
    /// Cube steps, good PRNG.
    Cube,
    /// Unit-sphere steps, uniform depth, good PRNG.
    Ideal,
    /// `ideal` with closed-form flights: the fast path.
    Fast,
    /// `ideal` marched in f32 lanes.
    Lanes,
}

impl ModelKind {
    /// Every model, in `--model` help order.
    pub const ALL: [ModelKind; 6] = [
        ModelKind::Replay,
        ModelKind::Chains,
        ModelKind::Cube,
        ModelKind::Ideal,
        ModelKind::Fast,
        ModelKind::Lanes,
    ];

    /// The model's name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Replay => "replay",
            ModelKind::Chains => "chains",
            ModelKind::Cube => "cube",
            ModelKind::Ideal => "ideal",
            ModelKind::Fast => "fast",
            ModelKind::Lanes => "lanes",
        }
    }

    /// Other spellings accepted for the model: old names kept for one release.
    pub fn aliases(self) -> &'static [&'static str] {
        match self {
            ModelKind::Replay => &["dweet"],
            _ => &[],
        }
    }

    /// One line saying what the model is, for `--help` and the docs.
    pub fn help(self) -> &'static str {
        match self {
            ModelKind::Replay => {
                "the JavaScript replayed operation by operation (faithful; one core; \
                 `dweet` is its old name, accepted for one release)"
            }
            ModelKind::Chains => {
                "the replay's physics (cube steps, feedback PRNG) in independent chains on \
                 every core, flights in closed form: the dweet's own look, fast"
            }
            ModelKind::Cube => "cube steps like the replay's, from a good per-photon PRNG",
            ModelKind::Ideal => {
                "unit steps in uniform directions (Lambert's law), marched step by step"
            }
            ModelKind::Fast => "ideal with each flight solved in closed form",
            ModelKind::Lanes => "ideal marched in f32 SIMD lanes",
        }
    }

    /// The names, `"replay, chains, cube, ideal, fast, lanes"`.
    pub fn names() -> String {
        Self::ALL.map(Self::name).join(", ")
    }

    /// Finds a model by name or alias.
    pub fn from_name(s: &str) -> Option<ModelKind> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == s || m.aliases().contains(&s))
    }

    /// Parses a model name or alias, with an error that lists the names.
    pub fn parse(s: &str) -> anyhow::Result<ModelKind> {
        Self::from_name(s)
            .ok_or_else(|| anyhow::anyhow!("unknown model {s:?}: the models are {}", Self::names()))
    }

    /// True for the models whose randomness comes from `t` and the landings (no seed).
    pub fn uses_t(self) -> bool {
        matches!(self, ModelKind::Replay | ModelKind::Chains)
    }
}

impl std::fmt::Display for ModelKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_aliases_round_trip() {
        for m in ModelKind::ALL {
            assert_eq!(ModelKind::parse(m.name()).unwrap(), m);
            for a in m.aliases() {
                assert_eq!(ModelKind::parse(a).unwrap(), m);
            }
            assert!(!m.help().is_empty());
        }
        assert_eq!(ModelKind::parse("dweet").unwrap(), ModelKind::Replay);
        let e = ModelKind::parse("quick").unwrap_err().to_string();
        assert!(
            e.contains("replay, chains, cube, ideal, fast, lanes"),
            "{e}"
        );
        // No name or alias is used twice.
        let mut all: Vec<&str> = ModelKind::ALL
            .iter()
            .flat_map(|m| std::iter::once(m.name()).chain(m.aliases().iter().copied()))
            .collect();
        let n = all.len();
        all.sort_unstable();
        all.dedup();
        assert_eq!(all.len(), n);
    }
}
