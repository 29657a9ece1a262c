//! Fuzz target: raw bytes decoded into a short JavaScript program over the bound API (the
//! property test's programs, `tests/support/js_programs.rs`), run under a small memory budget.
//! Fails on a panic or abort, an error that shows the binding layer's internals, or two runs
//! that differ.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../support/js_programs.rs"]
mod programs;

fuzz_target!(|data: &[u8]| {
    programs::check(&programs::decode(data));
});
