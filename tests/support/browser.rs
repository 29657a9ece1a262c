//! The real browsers of the tests (tests/harness/browser/): whether headless Chromium (and
//! Firefox) can be driven here, and the skip-or-fail rule. Included by path
//! (`#[path = "support/browser.rs"] mod browser;`).

use std::path::Path;
use std::process::Command;

/// Why `browser` ("chromium" or "firefox") cannot be driven here, or None: no node, no
/// playwright-core in tests/harness/browser/node_modules (Chromium only), or the browser is not
/// on PATH.
pub fn unavailable(root: &Path, browser: &str) -> Option<String> {
    if let Err(e) = Command::new("node").arg("--version").output() {
        return Some(format!("node is not installed ({e})"));
    }
    let modules = root.join("tests/harness/browser/node_modules");
    for pkg in ["playwright-core", "pngjs"] {
        if !modules.join(pkg).is_dir() {
            return Some(format!(
                "{pkg} is not installed in {} (cd tests/harness/browser && npm install --no-package-lock)",
                modules.display()
            ));
        }
    }
    let names: &[&str] = match browser {
        "chromium" => &["chromium", "chromium-browser"],
        _ => &["firefox-esr", "firefox"],
    };
    let found = names.iter().any(|n| {
        Command::new("sh")
            .args(["-c", &format!("command -v {n}")])
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if !found {
        let pkg = if browser == "chromium" {
            "chromium"
        } else {
            "firefox-esr"
        };
        return Some(format!(
            "no {} on PATH (apt-get install -y {pkg})",
            names.join(" or ")
        ));
    }
    None
}

/// True when `browser` can be driven for `what`. Otherwise prints why and returns false (the
/// test is skipped), or panics when `DWEET_REQUIRE_BROWSER` names it (`chromium`,
/// `chromium,firefox`; `.ci/run` sets it after installing them), so CI cannot skip it.
pub fn ready(root: &Path, browser: &str, what: &str) -> bool {
    let Some(why) = unavailable(root, browser) else {
        return true;
    };
    let required = std::env::var("DWEET_REQUIRE_BROWSER")
        .is_ok_and(|v| v.split(',').any(|b| b.trim() == browser));
    assert!(!required, "DWEET_REQUIRE_BROWSER names {browser} but {why}");
    eprintln!("skipping {what} in {browser}: {why}");
    false
}

/// Runs the harness script `tests/harness/browser/SCRIPT` with `args` in Node and returns its
/// stdout; panics with its stderr when it fails.
pub fn harness<I, S>(root: &Path, script: &str, args: I) -> Vec<u8>
where
    I: IntoIterator<Item = S>,
    S: AsRef<std::ffi::OsStr>,
{
    let o = Command::new("node")
        .arg(root.join("tests/harness/browser").join(script))
        .args(args)
        .output()
        .expect("node runs");
    assert!(
        o.status.success(),
        "{script} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o.stdout
}

/// The first number in a version text ("Chromium 156.0.8078.159 built on Debian ...",
/// "chromium 156.0.8078.159"): the major version.
pub fn major_version(text: &str) -> Option<u32> {
    text.split(|c: char| !c.is_ascii_digit())
        .find(|s| !s.is_empty())?
        .parse()
        .ok()
}

/// The major version of the `chromium` on PATH, or None when it cannot be run or read.
pub fn chromium_major() -> Option<u32> {
    let o = Command::new("chromium").arg("--version").output().ok()?;
    major_version(&String::from_utf8_lossy(&o.stdout))
}

/// The math profile that reproduces Chromium `major`: `chromium148` before 156 (the two builds
/// this project's machines have carried; docs/browsers.md), else `chromium`.
pub fn chromium_profile(major: u32) -> dweet::MathProfile {
    if major < 156 {
        dweet::MathProfile::Chromium148
    } else {
        dweet::MathProfile::Chromium
    }
}
