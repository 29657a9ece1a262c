//! The `dweet` binary and headless capture: arguments and one-line errors, PNG capture, dweets
//! that panic, the module docs every source file must have, `dweet port`, `dweet record`, and the
//! crate used from an outside crate's debug build.

mod args;
mod capture;
#[cfg(feature = "js")]
mod limits;
mod module_docs;
mod outside_crate;
mod panics;
mod port;
mod record;
