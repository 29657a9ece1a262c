//! Fuzz target: raw bytes decoded into a script of 2D-context calls (the property test's
//! calls, `tests/support/calls.rs`), run on a small canvas. Fails on a panic, an invalid
//! premultiplied pixel, or two runs that differ.
#![no_main]

use libfuzzer_sys::fuzz_target;

#[path = "../../support/calls.rs"]
mod calls;

fuzz_target!(|data: &[u8]| {
    let script = calls::decode(data);
    let a = calls::run(&script);
    calls::assert_valid(&a);
    let b = calls::run(&script);
    assert_eq!(a.pixmap().map(|p| p.data().to_vec()), b.pixmap().map(|p| p.data().to_vec()));
});
