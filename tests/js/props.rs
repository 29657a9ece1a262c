//! Property test of the JavaScript side (issue 13): random short programs over the bound API
//! (every method and property of `x` and `c`, `Path2D`, `ImageData`, Promises), with hostile
//! arguments (NaN, 1e9, lone surrogates, objects, `undefined`), run under a small memory budget.
//! None may abort or panic the host, no error may show the binding layer's internals, and two
//! runs give the same pixels and messages.

use dweet::js::{JsDweet, JsOptions};
use dweet::{Context, Dweet};
use proptest::prelude::*;
use std::time::Duration;

#[path = "../support/js_programs.rs"]
mod programs;
use programs::{check, decode, run};

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_programs_never_abort_or_leak_binding_internals(
        bytes in prop::collection::vec(any::<u8>(), 2..60)
    ) {
        check(&decode(&bytes));
    }
}

#[test]
fn date_and_performance_follow_the_frame_clock() {
    let (msgs, _) = run("throw [Date.now(),performance.now(),new Date().getHours(),new Date(2020,1,2).getTime(),String(new Date(0))]");
    let t1 = dweet::clock::t_of(1) * 1000.0;
    let want = format!(
        "{},{},0,1580601600000,Thu Jan 01 1970 00:00:00 GMT+0000 (Coordinated Universal Time)",
        dweet::js::DATE_EPOCH_MS,
        0
    );
    assert_eq!(msgs[0], want);
    let second = msgs[1].split(',').take(2).collect::<Vec<_>>();
    assert_eq!(
        second[0],
        dweet::js_number_to_string(dweet::js::DATE_EPOCH_MS + t1)
    );
}

#[test]
fn a_long_native_call_stops_at_the_deadline_and_pauses_the_dweet() {
    let opts = JsOptions {
        frame_limit: Duration::from_millis(300),
        ..Default::default()
    };
    // 300 blurs over the whole canvas take seconds; the deadline stops them.
    let code =
        "u.n=(u.n|0)+1;x.filter='blur(1px) invert(1) '.repeat(300);x.fillRect(0,0,1920,1080)";
    let mut d = JsDweet::new(code, opts).unwrap();
    let mut x = Context::new();
    let started = std::time::Instant::now();
    x.set_frame(1);
    d.frame(0.0, &mut x);
    assert!(
        started.elapsed() < Duration::from_secs(3),
        "{:?}",
        started.elapsed()
    );
    assert!(d.timed_out());
    assert_eq!(
        d.last_error().map(|e| e.message.as_str()),
        Some(dweet::js::TIMED_OUT)
    );
    assert!(d
        .last_refusal()
        .is_some_and(|r| r.first.contains("time limit")));
    x.set_frame(2);
    d.frame(dweet::clock::t_of(1), &mut x);
    assert_eq!(
        d.eval_string("u.n").as_deref(),
        Ok("1"),
        "u was called again"
    );
}
