//! Runs the Node corpus harness's self-test (`tests/harness/corpus/selftest.mjs`): it checks that the
//! browser-equivalent reference runs a dweet as dwitter.net does (clock, `frame`, `R`, implicit
//! globals, `u` properties, errors per frame, the seeded `Math.random` of `src/js/prelude.js`,
//! `c.width` resets) and writes raw frames in `dweet capture --raw` form.
//!
//! It needs Node 20.18+ (or 22.8+) and the npm packages of `tests/harness/skia` (installed by
//! `tests/harness/skia/run.sh` or `tests/harness/corpus/run.sh`). Without them the test is skipped with a printed
//! reason, unless `DWEET_REQUIRE_NODE=1`, where it fails instead.

use crate::support::node;

use std::path::Path;
use std::process::Command;

#[test]
fn node_corpus_harness_selftest() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if !node::ready(root, "the Node corpus self-test") {
        return;
    }
    let out = Command::new("node")
        .arg(root.join("tests/harness/corpus/selftest.mjs"))
        .current_dir(root)
        .output()
        .expect("running node");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "tests/harness/corpus/selftest.mjs failed ({}):\n{stdout}\n{stderr}",
        out.status
    );
    // The self-test must have run its checks, not exited early with nothing tested.
    let passed = stdout
        .lines()
        .find_map(|l| l.strip_prefix("# pass "))
        .and_then(|n| n.trim().parse::<u32>().ok());
    assert!(
        passed.is_some_and(|n| n >= 10),
        "expected at least 10 passing checks, got {passed:?}:\n{stdout}"
    );
    assert!(stdout.contains("# fail 0"), "{stdout}");
}
