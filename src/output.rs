//! Text the host keeps or shows on a dweet's behalf, shortened to a stated length.
//!
//! A dweet controls its error messages (`throw 'x'.repeat(1e8)`), so every message is cut to
//! [`MAX_MESSAGE`] characters before it is stored, printed or put in a window title, with
//! `… (N more characters)` saying how much was left out.

use std::borrow::Cow;

/// The longest message, in characters, the host stores or prints whole.
pub const MAX_MESSAGE: usize = 2000;

/// `s` cut to `max` characters, with `… (N more characters)` when something was cut.
pub fn shorten(s: &str, max: usize) -> Cow<'_, str> {
    match s.char_indices().nth(max) {
        None => Cow::Borrowed(s),
        Some((at, _)) => {
            let more = s[at..].chars().count();
            Cow::Owned(format!("{}… ({more} more characters)", &s[..at]))
        }
    }
}

/// [`shorten`] to [`MAX_MESSAGE`], owned.
pub fn message(s: &str) -> String {
    shorten(s, MAX_MESSAGE).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_messages_say_what_was_cut() {
        assert_eq!(shorten("abc", 3), "abc");
        assert_eq!(shorten("abcdef", 3), "abc… (3 more characters)");
        assert_eq!(shorten("ééééé", 2), "éé… (3 more characters)");
        let m = message(&"x".repeat(100_000_000));
        assert!(
            m.ends_with("… (99998000 more characters)"),
            "{}",
            &m[1990..]
        );
        assert_eq!(
            m.chars().count(),
            MAX_MESSAGE + "… (99998000 more characters)".len() - 2
        );
    }
}
