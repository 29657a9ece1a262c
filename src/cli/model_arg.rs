//! `--model`'s values for clap: [`ModelArg`] wraps the library's [`ModelKind`] (which does not
//! know clap) and reads its names, aliases and one-line helps, so `--help`, the error for an
//! unknown model and the list of models come from that one enum.

use clap::builder::PossibleValue;
use dweet::photon::models::ModelKind;

/// A photon model as a command-line value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModelArg(pub ModelKind);

impl clap::ValueEnum for ModelArg {
    fn value_variants<'a>() -> &'a [Self] {
        static ALL: std::sync::OnceLock<Vec<ModelArg>> = std::sync::OnceLock::new();
        ALL.get_or_init(|| ModelKind::ALL.into_iter().map(ModelArg).collect())
    }

    fn to_possible_value(&self) -> Option<PossibleValue> {
        Some(
            PossibleValue::new(self.0.name())
                .help(self.0.help())
                .aliases(self.0.aliases().iter().copied()),
        )
    }
}

impl std::fmt::Display for ModelArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ValueEnum;

    #[test]
    fn every_model_and_alias_parses() {
        for m in ModelKind::ALL {
            assert_eq!(ModelArg::from_str(m.name(), false).unwrap().0, m);
            for a in m.aliases() {
                assert_eq!(ModelArg::from_str(a, false).unwrap().0, m);
            }
        }
        assert_eq!(ModelArg::value_variants().len(), ModelKind::ALL.len());
        assert!(ModelArg::from_str("quick", false).is_err());
    }
}
