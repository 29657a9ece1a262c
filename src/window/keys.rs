//! The window's key bindings: one `const` table from keys to [`Action`]s.
//!
//! Keys are matched by what they type (winit's logical key), so `]` is `]` on any layout where
//! it can be typed, and `S` with Shift still saves. On a layout whose letters are not Latin (a
//! Cyrillic `ы` where `s` is on US keyboards), a key that types a non-ASCII character falls
//! back to its position (the physical key code), so every binding stays reachable.

use winit::keyboard::{Key, KeyCode, NamedKey, PhysicalKey};

/// What a key asks the window to do.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// Space: pause or resume calling `u`.
    TogglePause,
    /// Right arrow: one call of `u` while paused.
    Step,
    /// R: back to frame 0 with a cleared canvas.
    Restart,
    /// S: save the full 1920x1080 frame as a PNG in the working directory.
    Screenshot,
    /// G: start or stop recording a GIF (`NAME-NNNNNN.gif` in the working directory).
    Record,
    /// F or F11: fullscreen on and off.
    ToggleFullscreen,
    /// `]`: twice the `u` calls per shown frame (up to 64).
    Faster,
    /// `[`: half the `u` calls per shown frame (down to 1).
    Slower,
    /// Esc or Q: quit.
    Quit,
}

impl Action {
    /// True when holding the key down should repeat the action (only stepping does; a held
    /// Space must not flicker between paused and running).
    pub fn repeats(self) -> bool {
        matches!(self, Action::Step)
    }
}

/// A key as the table names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KeyName {
    /// A key that types this ASCII text (compared without case).
    Char(&'static str),
    /// A named key (Space, Escape, arrows, F11).
    Named(NamedKey),
}

/// One binding: the key, where it sits on a US keyboard, and what it does.
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    /// The key by what it types.
    pub key: KeyName,
    /// Its physical position, used when the layout types non-Latin text there.
    pub code: KeyCode,
    /// What it does.
    pub action: Action,
}

const fn bind(key: KeyName, code: KeyCode, action: Action) -> Binding {
    Binding { key, code, action }
}

/// Every key the window answers, as `dweet run --help` lists them.
pub const KEYS: &[Binding] = &[
    bind(
        KeyName::Named(NamedKey::Space),
        KeyCode::Space,
        Action::TogglePause,
    ),
    bind(
        KeyName::Named(NamedKey::ArrowRight),
        KeyCode::ArrowRight,
        Action::Step,
    ),
    bind(KeyName::Char("r"), KeyCode::KeyR, Action::Restart),
    bind(KeyName::Char("s"), KeyCode::KeyS, Action::Screenshot),
    bind(KeyName::Char("f"), KeyCode::KeyF, Action::ToggleFullscreen),
    bind(KeyName::Char("g"), KeyCode::KeyG, Action::Record),
    bind(
        KeyName::Named(NamedKey::F11),
        KeyCode::F11,
        Action::ToggleFullscreen,
    ),
    bind(KeyName::Char("]"), KeyCode::BracketRight, Action::Faster),
    bind(KeyName::Char("["), KeyCode::BracketLeft, Action::Slower),
    bind(
        KeyName::Named(NamedKey::Escape),
        KeyCode::Escape,
        Action::Quit,
    ),
    bind(KeyName::Char("q"), KeyCode::KeyQ, Action::Quit),
];

/// The action bound to a key press, from its logical key and, for non-Latin text, its
/// physical key. Keys not in [`KEYS`] give `None`.
pub fn action_for(logical: &Key, physical: PhysicalKey) -> Option<Action> {
    let by_code = || match physical {
        PhysicalKey::Code(code) => KEYS.iter().find(|b| b.code == code).map(|b| b.action),
        PhysicalKey::Unidentified(_) => None,
    };
    match logical {
        Key::Named(named) => KEYS
            .iter()
            .find(|b| b.key == KeyName::Named(*named))
            .map(|b| b.action),
        Key::Character(text) if text.is_ascii() => KEYS
            .iter()
            .find(|b| matches!(b.key, KeyName::Char(c) if c.eq_ignore_ascii_case(text)))
            .map(|b| b.action),
        Key::Character(_) | Key::Dead(_) | Key::Unidentified(_) => by_code(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use winit::keyboard::SmolStr;

    fn ch(s: &str) -> Key {
        Key::Character(SmolStr::new(s))
    }
    fn code(c: KeyCode) -> PhysicalKey {
        PhysicalKey::Code(c)
    }

    #[test]
    fn the_spec_keys_map() {
        let cases = [
            (
                Key::Named(NamedKey::Space),
                KeyCode::Space,
                Action::TogglePause,
            ),
            (
                Key::Named(NamedKey::ArrowRight),
                KeyCode::ArrowRight,
                Action::Step,
            ),
            (ch("r"), KeyCode::KeyR, Action::Restart),
            (ch("s"), KeyCode::KeyS, Action::Screenshot),
            (ch("S"), KeyCode::KeyS, Action::Screenshot),
            (ch("f"), KeyCode::KeyF, Action::ToggleFullscreen),
            (ch("g"), KeyCode::KeyG, Action::Record),
            (
                Key::Named(NamedKey::F11),
                KeyCode::F11,
                Action::ToggleFullscreen,
            ),
            (ch("]"), KeyCode::BracketRight, Action::Faster),
            (ch("["), KeyCode::BracketLeft, Action::Slower),
            (Key::Named(NamedKey::Escape), KeyCode::Escape, Action::Quit),
            (ch("Q"), KeyCode::KeyQ, Action::Quit),
        ];
        for (key, c, want) in cases {
            assert_eq!(action_for(&key, code(c)), Some(want), "{key:?}");
        }
    }

    #[test]
    fn layouts_map_by_what_is_typed() {
        // AZERTY: the key where US has Q types "a", and must not quit.
        assert_eq!(action_for(&ch("a"), code(KeyCode::KeyQ)), None);
        // German: "]" is typed with AltGr on the 9 key.
        assert_eq!(
            action_for(&ch("]"), code(KeyCode::Digit9)),
            Some(Action::Faster)
        );
        // Russian: the S key types "ы"; its position saves.
        assert_eq!(
            action_for(&ch("ы"), code(KeyCode::KeyS)),
            Some(Action::Screenshot)
        );
        // A dead key falls back to its position too.
        assert_eq!(
            action_for(&Key::Dead(None), code(KeyCode::BracketLeft)),
            Some(Action::Slower)
        );
    }

    #[test]
    fn other_keys_do_nothing() {
        assert_eq!(
            action_for(&Key::Named(NamedKey::Shift), code(KeyCode::ShiftLeft)),
            None
        );
        assert_eq!(action_for(&ch("x"), code(KeyCode::KeyX)), None);
        assert_eq!(action_for(&ch("ы"), code(KeyCode::KeyX)), None);
        assert!(Action::Step.repeats());
        assert!(!Action::TogglePause.repeats());
    }

    #[test]
    fn the_table_has_no_duplicate_keys() {
        for (i, a) in KEYS.iter().enumerate() {
            for b in &KEYS[i + 1..] {
                assert_ne!(a.key, b.key);
                assert_ne!(a.code, b.code);
            }
        }
    }
}
