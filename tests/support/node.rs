//! The Node side of the tests that compare with real Skia (`@napi-rs/canvas`): whether it can
//! run here, and the one skip-or-fail rule they share.

use std::path::Path;
use std::process::Command;

/// Why the Node comparisons cannot run here (no node, a node without
/// `vm.constants.DONT_CONTEXTIFY`, or tests/harness/skia's npm packages not installed), or None.
pub fn unavailable(root: &Path) -> Option<String> {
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
    let modules = root.join("tests/harness/skia/node_modules");
    for pkg in ["@napi-rs/canvas", "pngjs"] {
        if !modules.join(pkg).is_dir() {
            return Some(format!(
                "{pkg} is not installed in {} (run tests/harness/corpus/run.sh or tests/harness/skia/run.sh)",
                modules.display()
            ));
        }
    }
    None
}

/// True when `what` can run against Node here. Otherwise prints why and returns false (the test
/// is skipped), or panics when `DWEET_REQUIRE_NODE=1` (as `.ci/run` sets), so CI cannot skip it.
pub fn ready(root: &Path, what: &str) -> bool {
    let Some(why) = unavailable(root) else {
        return true;
    };
    let required = std::env::var("DWEET_REQUIRE_NODE").is_ok_and(|v| v == "1");
    assert!(!required, "DWEET_REQUIRE_NODE=1 but {why}");
    eprintln!("skipping {what}: {why}");
    false
}
