//! Every `Math` function of every math profile against the real engine on this machine, bit for
//! bit: `tests/harness/browser/math.mjs` runs one probe in Node 20 itself, headless Chromium and
//! headless Firefox, and each engine's results are compared with its profile's Rust functions
//! ([`MathProfile`]) and with our JavaScript engine's `Math` under that profile (the bindings).
//!
//! Inputs: 4 000 per function from the generator of `shared/tools/browser-math/compare.js`
//! (the photon dweet's PRNG input, small and large angles, 0..4, mapped into each domain) plus
//! special values (±0, ±∞, NaN, subnormals, huge, the edges of exp's range).
//!
//! Two Chromium builds are met on this project's machines, and the chromium engine is checked
//! against the profile of the one installed ([`chromium_profile`]): Chromium 156 (the
//! `chromium` profile, the host C library's functions, called in its own process as in ours)
//! or Chromium 148 (`chromium148`). Chromium 148's `sin` and `cos` are glibc's generic build
//! (V8's copy, compiled without FMA); glibc on a CPU with FMA picks its FMA build, which
//! differs in the last bit on about 0.06% of arguments, so under 148 they are checked in a
//! child process run with `GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA`, the setting under which the
//! profile gives that Chromium's sin and cos on such a CPU (docs/browsers.md).

use crate::browser;
use dweet::js::{JsDweet, JsOptions};
use dweet::MathProfile;
use std::path::PathBuf;
use std::process::Command;
use std::sync::OnceLock;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn num(h: &serde_json::Value) -> f64 {
    f64::from_bits(u64::from_str_radix(h.as_str().expect("hex"), 16).expect("hex"))
}

/// Same bits (any NaN equal to any NaN, 0 not equal to -0).
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// The engines' results, run once per test binary: None when Node cannot run the probe.
fn data() -> Option<&'static serde_json::Value> {
    static DATA: OnceLock<Option<serde_json::Value>> = OnceLock::new();
    DATA.get_or_init(|| {
        let root = root();
        let mut engines = vec!["node"];
        for b in ["chromium", "firefox"] {
            if browser::ready(&root, b, "the Math probe") {
                engines.push(b);
            }
        }
        let dir = root.join("target/browser-math");
        std::fs::create_dir_all(&dir).ok()?;
        let out = dir.join(format!("data-{}.json", std::process::id()));
        let o = Command::new("node")
            .arg(root.join("tests/harness/browser/math.mjs"))
            .args(["--n", "4000", "--engines", &engines.join(",")])
            .arg("--json")
            .arg(&out)
            .output();
        let o = match o {
            Ok(o) => o,
            Err(e) => {
                assert!(
                    std::env::var("DWEET_REQUIRE_NODE").is_err(),
                    "node is needed: {e}"
                );
                eprintln!("skipping: node is not installed ({e})");
                return None;
            }
        };
        assert!(
            o.status.success(),
            "math.mjs failed: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        eprintln!("{}", String::from_utf8_lossy(&o.stdout));
        let text = std::fs::read_to_string(&out).expect("math.mjs wrote its data");
        let _ = std::fs::remove_file(&out);
        Some(serde_json::from_str(&text).expect("math.mjs data is JSON"))
    })
    .as_ref()
}

/// The profile's Rust function `name` on `a`.
fn rust(p: MathProfile, name: &str, a: &[f64]) -> f64 {
    match name {
        "pow" | "**" => p.pow(a[0], a[1]),
        "atan2" => p.atan2(a[0], a[1]),
        "hypot" | "hypot3" => p.hypot(a),
        "sqrt" => a[0].sqrt(),
        f => p.unary(f).unwrap_or_else(|| panic!("no {f}"))(a[0]),
    }
}

/// The engine each profile reproduces, as math.mjs names it.
fn engine_of(p: MathProfile) -> &'static str {
    match p {
        MathProfile::Chromium | MathProfile::Chromium148 => "chromium",
        MathProfile::Firefox => "firefox",
        MathProfile::Node20 => "node",
    }
}

/// The chromium profile that reproduces the installed Chromium, from the version math.mjs
/// printed ("chromium 156.0.8078.159"; [`browser::chromium_profile`]).
fn chromium_profile(d: &serde_json::Value) -> Option<MathProfile> {
    let v = d["versions"]["chromium"].as_str()?;
    let major = browser::major_version(v).unwrap_or_else(|| panic!("no version number in {v:?}"));
    Some(browser::chromium_profile(major))
}

/// True when `p`'s engine is here to check it against: Node always, a browser when math.mjs
/// ran it, and of the two chromium profiles only the installed build's.
fn engine_here(d: &serde_json::Value, p: MathProfile) -> bool {
    match p {
        MathProfile::Chromium | MathProfile::Chromium148 => chromium_profile(d) == Some(p),
        _ => !d["versions"][engine_of(p)].is_null(),
    }
}

/// Functions whose bits depend on the host C library's build, per profile (see the module doc).
fn host_dependent(p: MathProfile, f: &str) -> bool {
    p == MathProfile::Chromium148 && (f == "sin" || f == "cos")
}

#[test]
fn the_installed_chromium_picks_its_profile() {
    let d = |v: &str| serde_json::json!({"versions": {"chromium": v}});
    assert_eq!(
        chromium_profile(&d("chromium 156.0.8078.159")),
        Some(MathProfile::Chromium)
    );
    assert_eq!(
        chromium_profile(&d("chromium 148.0.7778.167")),
        Some(MathProfile::Chromium148)
    );
    assert_eq!(chromium_profile(&serde_json::json!({"versions": {}})), None);
}

/// True when this process's glibc runs its generic (non-FMA) builds.
fn fma_off() -> bool {
    std::env::var("GLIBC_TUNABLES").is_ok_and(|v| v.contains("-FMA"))
}

/// `(function, differing inputs, first few)` of profile `p`'s Rust functions against its engine.
fn rust_differences(
    d: &serde_json::Value,
    p: MathProfile,
    only: impl Fn(&str) -> bool,
) -> Vec<String> {
    let mut bad = Vec::new();
    for (f, spec) in d["functions"].as_object().expect("functions") {
        if !only(f) {
            continue;
        }
        let Some(want) = spec["engines"][engine_of(p)].as_array() else {
            continue;
        };
        let inputs = spec["inputs"].as_array().expect("inputs");
        let mut n = 0;
        let mut first = Vec::new();
        for (row, w) in inputs.iter().zip(want) {
            let a: Vec<f64> = row.as_array().expect("row").iter().map(num).collect();
            let (got, want) = (rust(p, f, &a), num(w));
            if !same(got, want) {
                n += 1;
                if first.len() < 3 {
                    first.push(format!("{a:?}: ours {got:e}, {} {want:e}", engine_of(p)));
                }
            }
        }
        if n > 0 {
            bad.push(format!(
                "{p} {f}: {n} of {} differ, e.g. {first:?}",
                inputs.len()
            ));
        }
    }
    bad
}

#[test]
fn every_profile_matches_its_engine_bit_for_bit() {
    let Some(d) = data() else { return };
    let mut bad = Vec::new();
    let mut checked = 0;
    for p in MathProfile::ALL {
        if !engine_here(d, p) {
            continue; // that browser is not here (its reason was printed), or another build
        }
        checked += 1;
        // Host-dependent functions are checked by the FMA-off child below.
        bad.extend(rust_differences(d, p, |f| {
            !host_dependent(p, f) || fma_off()
        }));
    }
    assert!(checked >= 1, "Node itself always runs");
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// Chromium's sin and cos with glibc's generic build, in a child process when this one runs
/// glibc's FMA build (x86-64 with FMA).
#[test]
fn chromium_sin_and_cos_match_with_glibcs_generic_build() {
    if fma_off() {
        let Some(d) = data() else { return };
        if chromium_profile(d) != Some(MathProfile::Chromium148) {
            return;
        }
        let bad = rust_differences(d, MathProfile::Chromium148, |f| {
            host_dependent(MathProfile::Chromium148, f)
        });
        assert!(bad.is_empty(), "{}", bad.join("\n"));
        return;
    }
    if !cfg!(all(target_os = "linux", target_env = "gnu")) {
        eprintln!(
            "skipping: the chromium profile's sin and cos are the host libm's here, not glibc's"
        );
        return;
    }
    if !browser::ready(&root(), "chromium", "Chromium's sin and cos") {
        return;
    }
    let Some(d) = data() else { return };
    if chromium_profile(d) != Some(MathProfile::Chromium148) {
        eprintln!(
            "skipping: this Chromium ({}) calls the C library in its own process, as the chromium \
             profile does, so its sin and cos are checked with the rest",
            d["versions"]["chromium"]
        );
        return;
    }
    let o = Command::new(std::env::current_exe().expect("test binary"))
        .args([
            "--exact",
            "math::chromium_sin_and_cos_match_with_glibcs_generic_build",
            "--nocapture",
        ])
        .env("GLIBC_TUNABLES", "glibc.cpu.hwcaps=-FMA")
        .output()
        .expect("rerun the test binary");
    let text = String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{text}");
    assert!(text.contains("1 passed"), "the child ran no test: {text}");
}

/// The probe makes ~100 000 calls through the bindings in one evaluation: more than the site's
/// 4.1 s frame limit allows on a loaded machine, so it gets a minute.
fn probe_options() -> JsOptions {
    JsOptions {
        frame_limit: std::time::Duration::from_secs(60),
        ..JsOptions::default()
    }
}

/// Our JavaScript engine's `Math` (the bindings) under each profile against that engine, on the
/// same inputs: the probe itself, evaluated by QuickJS.
#[test]
fn the_javascript_engines_math_follows_the_profile() {
    let Some(d) = data() else { return };
    let probe = d["probe"].as_str().expect("probe");
    // `**` is QuickJS's own operator, routed to the profile's pow by the C build (src/js/pow.rs).
    assert!(
        dweet::js::exponent_follows_profile(),
        "this build's QuickJS calls the C library's pow for `**`: is .cargo/config.toml's CFLAGS overridden?"
    );
    let spec_for = |skip: &[&str]| {
        let mut m = serde_json::Map::new();
        for (f, s) in d["functions"].as_object().expect("functions") {
            if !skip.contains(&f.as_str()) {
                m.insert(
                    f.clone(),
                    serde_json::json!({"expr": s["expr"], "inputs": s["inputs"]}),
                );
            }
        }
        serde_json::Value::Object(m)
    };
    let mut bad = Vec::new();
    for p in MathProfile::ALL {
        let engine = engine_of(p);
        if !engine_here(d, p) {
            continue;
        }
        let skip: Vec<&str> = match p {
            MathProfile::Chromium => vec![],
            MathProfile::Chromium148 if fma_off() => vec![],
            MathProfile::Chromium148 => vec!["sin", "cos"],
            _ => vec![],
        };
        let spec = spec_for(&skip);
        let js = JsDweet::with_math("", probe_options(), p).expect("engine");
        let src = format!(
            "({probe})(JSON.parse({}))",
            serde_json::to_string(&spec.to_string()).expect("json")
        );
        let got: serde_json::Value =
            serde_json::from_str(&js.eval_string(&src).expect("the probe runs")).expect("json");
        for f in spec.as_object().expect("spec").keys() {
            let want = d["functions"][f]["engines"][engine]
                .as_array()
                .expect("results");
            let ours = got[f].as_array().expect("ours");
            let n = ours
                .iter()
                .zip(want)
                .filter(|(a, b)| !same(num(a), num(b)))
                .count();
            if n > 0 {
                bad.push(format!("{p} Math {f}: {n} of {} differ", want.len()));
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
