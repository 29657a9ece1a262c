//! Number formatting for the photon dweet's status line and tables.

/// A number with an SI suffix: 1234567 → "1.23M".
pub fn si(v: f64) -> String {
    let (d, s) = if v >= 1e9 {
        (1e9, "G")
    } else if v >= 1e6 {
        (1e6, "M")
    } else if v >= 1e3 {
        (1e3, "k")
    } else {
        return format!("{v:.0}");
    };
    format!("{:.2}{s}", v / d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn si_suffixes() {
        assert_eq!(si(999.0), "999");
        assert_eq!(si(1234567.0), "1.23M");
        assert_eq!(si(2.5e9), "2.50G");
    }
}
