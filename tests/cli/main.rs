//! The `dweet` binary and headless capture: arguments and one-line errors, PNG capture, dweets
//! that panic, and the module docs every source file must have.

mod args;
mod capture;
mod module_docs;
mod panics;
