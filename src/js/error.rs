//! What went wrong in a frame of a JavaScript dweet: [`JsError`] and its [`JsErrorKind`].
//!
//! The message is the text the site shows under the dweet, `""+e`, which for an error object
//! is `"Name: message"` (`ReferenceError: foo is not defined`). QuickJS-NG words some
//! messages differently from V8 (its `TypeError: not a function` names no expression); the
//! error names agree.

use std::fmt;

/// The class of a frame's failure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum JsErrorKind {
    /// The code does not compile; shown on every frame, as the site does.
    Syntax,
    /// `u` threw (the dweet's own error, or a wrong use of an API we do bind).
    Exception,
    /// The frame ran past the time limit and was interrupted; the dweet is paused.
    Timeout,
    /// The dweet used a browser API this runtime lacks (see [`super::JsDweet::missing_apis`]).
    MissingApi,
}

impl JsErrorKind {
    /// A short lower-case name: `syntax`, `exception`, `timeout`, `missing-api`.
    pub fn name(self) -> &'static str {
        match self {
            JsErrorKind::Syntax => "syntax",
            JsErrorKind::Exception => "exception",
            JsErrorKind::Timeout => "timeout",
            JsErrorKind::MissingApi => "missing-api",
        }
    }
}

/// One frame's error: its kind and the text the site would show.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct JsError {
    /// What kind of failure.
    pub kind: JsErrorKind,
    /// `String(e)` of the thrown value, or the site's timeout message.
    pub message: String,
}

impl JsError {
    /// An error of `kind` with `message`.
    pub fn new(kind: JsErrorKind, message: impl Into<String>) -> Self {
        JsError {
            kind,
            message: message.into(),
        }
    }
}

impl fmt::Display for JsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for JsError {}
