//! Runs the Node corpus harness's self-test (`tests/corpus/selftest.mjs`): it checks that the
//! browser-equivalent reference runs a dweet as dwitter.net does (clock, `frame`, `R`, implicit
//! globals, `u` properties, errors per frame, the seeded `Math.random` of `src/js/prelude.js`,
//! `c.width` resets) and writes raw frames in `dweet capture --raw` form.
//!
//! It needs Node 20.18+ (or 22.8+) and the npm packages of `tests/skia` (installed by
//! `tests/skia/run.sh` or `tests/corpus/run.sh`). Without them the test is skipped with a printed
//! reason, unless `DWEET_REQUIRE_NODE=1`, where it fails instead.

use std::path::Path;
use std::process::Command;

/// Why the self-test cannot run here, or None when node and the packages are present.
fn missing(root: &Path) -> Option<String> {
    let probe = Command::new("node")
        .args([
            "-e",
            "process.exit(require('vm').constants?.DONT_CONTEXTIFY ? 0 : 3)",
        ])
        .output();
    match probe {
        Err(e) => return Some(format!("node is not installed ({e})")),
        Ok(o) if o.status.code() == Some(3) => {
            return Some("node lacks vm.constants.DONT_CONTEXTIFY (20.18+ or 22.8+ needed)".into())
        }
        Ok(o) if !o.status.success() => return Some(format!("node -e failed: {}", o.status)),
        Ok(_) => {}
    }
    let modules = root.join("tests/skia/node_modules");
    for pkg in ["@napi-rs/canvas", "pngjs"] {
        if !modules.join(pkg).is_dir() {
            return Some(format!(
                "{pkg} is not installed in {} (run tests/corpus/run.sh or tests/skia/run.sh)",
                modules.display()
            ));
        }
    }
    None
}

#[test]
fn node_corpus_harness_selftest() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let required = std::env::var("DWEET_REQUIRE_NODE").is_ok_and(|v| v == "1");
    if let Some(why) = missing(root) {
        assert!(!required, "DWEET_REQUIRE_NODE=1 but {why}");
        eprintln!("skipping the Node corpus self-test: {why}");
        return;
    }
    let out = Command::new("node")
        .arg(root.join("tests/corpus/selftest.mjs"))
        .current_dir(root)
        .output()
        .expect("running node");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "tests/corpus/selftest.mjs failed ({}):\n{stdout}\n{stderr}",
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
