//! How much of a corpus `dweet port` translates into Rust that compiles and verifies
//! identical to its JavaScript.
//!
//! `cargo run --release --example port_corpus -- /work/shared/dweets-corpus.json
//! [--frames 0,1,30,60] [--take N] [--target-dir DIR] [--jobs J] [--translate-only]`
//!
//! `--translate-only` stops after step 1 and prints why the rest did not translate, commonest
//! first.
//!
//! 1. Translates every dweet with `dweet::port` (in memory).
//! 2. Writes all translations as modules of one scratch crate, `target/port-corpus/` (a path
//!    dependency on this crate with the `js` feature, this project's `Cargo.lock` copied in),
//!    and builds it offline into its own target dir (`target/port-corpus/target` unless
//!    `--target-dir` says otherwise, so that this checkout's debug build is left alone);
//!    modules that fail to compile are dropped and the build repeated.
//! 3. Runs the scratch binary once per dweet (a child process with a time limit, so a port that
//!    loops forever or aborts costs only itself), which verifies the port against the
//!    JavaScript at the frames asked for, identical or fail.
//!
//! Prints a JSON summary on stdout and per-stage counts on stderr. Nothing is kept in the repo.

use anyhow::{bail, Context as _, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(corpus) = args.first() else {
        bail!("usage: port_corpus CORPUS.json [--frames LIST] [--take N]");
    };
    let opt = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let frames = opt("--frames").unwrap_or_else(|| "0,1,30,60".into());
    let take: usize = opt("--take").map_or(usize::MAX, |v| v.parse().unwrap_or(usize::MAX));
    let text = std::fs::read_to_string(corpus).with_context(|| format!("reading {corpus}"))?;
    let json: serde_json::Value = serde_json::from_str(&text)?;
    let dweets: Vec<(u64, String)> = json["dweets"]
        .as_array()
        .context("no dweets array")?
        .iter()
        .take(take)
        .map(|d| {
            (
                d["id"].as_u64().unwrap_or(0),
                d["code"].as_str().unwrap_or("").to_string(),
            )
        })
        .collect();
    let total = dweets.len();

    // 1. Translate.
    let mut reasons: BTreeMap<String, usize> = BTreeMap::new();
    let mut ported = Vec::new();
    for (id, code) in &dweets {
        let name = format!("d{id}");
        let f = dweet::port::port_file(&name, code, true, "crate");
        match &f.translated {
            Ok(()) => ported.push((*id, name, f.source)),
            Err(e) => {
                let key: String =
                    e.0.split(['`', '('])
                        .next()
                        .unwrap_or("")
                        .trim()
                        .to_string();
                let key = if key.starts_with("parsing") {
                    format!("parse: {}", e.0.split(": ").last().unwrap_or(""))
                } else {
                    e.0.clone()
                };
                *reasons.entry(key).or_default() += 1;
            }
        }
    }
    let translated = ported.len();
    eprintln!("translated {translated} of {total}");
    let mut top: Vec<(String, usize)> = reasons.into_iter().collect();
    top.sort_by(|a, b| b.1.cmp(&a.1));
    if args.iter().any(|a| a == "--translate-only") {
        for (r, n) in &top {
            println!("{n:5}  {r}");
        }
        return Ok(());
    }

    // 2. Build them all in one scratch crate.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = root.join("target/port-corpus");
    let target = opt("--target-dir").map_or_else(|| dir.join("target"), PathBuf::from);
    let mut alive: Vec<(u64, String, String)> = ported;
    let mut compile_failed = 0;
    let bin = loop {
        write_crate(root, &dir, &alive)?;
        let started = Instant::now();
        let o = Command::new(env!("CARGO"))
            .args(["build", "--offline", "--message-format=short"])
            .current_dir(&dir)
            .env("CARGO_TARGET_DIR", &target)
            .output()?;
        eprintln!(
            "built {} modules in {:.0} s: {}",
            alive.len(),
            started.elapsed().as_secs_f64(),
            if o.status.success() { "ok" } else { "errors" }
        );
        if o.status.success() {
            break target.join("debug/port-corpus");
        }
        let err = String::from_utf8_lossy(&o.stderr);
        let bad: std::collections::BTreeSet<String> = err
            .lines()
            .filter_map(|l| l.strip_prefix("src/"))
            .filter_map(|l| l.split(".rs:").next())
            .map(str::to_string)
            .collect();
        if bad.is_empty() {
            bail!("the scratch crate failed to build:\n{err}");
        }
        let before = alive.len();
        alive.retain(|(_, name, _)| !bad.contains(name));
        compile_failed += before - alive.len();
        for e in err.lines().filter(|l| l.contains("error")).take(5) {
            eprintln!("  {e}");
        }
    };

    // 3. Verify each, in its own process, `--jobs` at a time (default 1).
    let jobs: usize = opt("--jobs").map_or(1, |v| v.parse().unwrap_or(1)).max(1);
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some((id, name, _)) = alive.get(k) else {
                    break;
                };
                let outcome = verify_one(&bin, name, &frames);
                let mut r = results.lock().unwrap();
                r.push((*id, outcome));
                if r.len() % 50 == 0 {
                    let same = r.iter().filter(|x| x.1 == Outcome::Identical).count();
                    eprintln!("verified {} of {}: {same} identical", r.len(), alive.len());
                }
            });
        }
    });
    let results = results.into_inner().unwrap();
    let mut identical: Vec<u64> = results
        .iter()
        .filter(|r| r.1 == Outcome::Identical)
        .map(|r| r.0)
        .collect();
    identical.sort_unstable();
    let differ = results.iter().filter(|r| r.1 == Outcome::Differs).count();
    let crashed = results.iter().filter(|r| r.1 == Outcome::Failed).count();
    let summary = serde_json::json!({
        "corpus": corpus,
        "dweets": total,
        "translated": translated,
        "compiled": alive.len(),
        "compile_failed": compile_failed,
        "verified_identical": identical.len(),
        "differ": differ,
        "crashed_or_timed_out": crashed,
        "frames": frames,
        "share_identical": identical.len() as f64 / total.max(1) as f64,
        "not_translated_top_reasons": top.iter().take(15).map(|(r, n)| serde_json::json!([r, n])).collect::<Vec<_>>(),
        "identical_ids": identical,
    });
    println!("{}", serde_json::to_string_pretty(&summary)?);
    Ok(())
}

/// How one port's verification ended.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Outcome {
    Identical,
    Differs,
    Failed,
}

/// Runs the scratch binary on one port, killed after 90 s.
fn verify_one(bin: &Path, name: &str, frames: &str) -> Outcome {
    let Ok(mut child) = Command::new(bin)
        .args([name, frames])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
    else {
        return Outcome::Failed;
    };
    let started = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break Some(s),
            Ok(None) => {}
            Err(_) => break None,
        }
        if started.elapsed() > Duration::from_secs(90) {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut out = String::new();
    if let Some(mut so) = child.stdout.take() {
        let _ = std::io::Read::read_to_string(&mut so, &mut out);
    }
    match status {
        Some(s) if s.success() && out.trim() == "identical" => Outcome::Identical,
        Some(s) if s.code() == Some(1) => Outcome::Differs,
        _ => Outcome::Failed,
    }
}

fn write_crate(root: &Path, dir: &PathBuf, ports: &[(u64, String, String)]) -> Result<()> {
    let src = dir.join("src");
    let _ = std::fs::remove_dir_all(&src);
    std::fs::create_dir_all(&src)?;
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"port-corpus\"\nversion = \"0.1.0\"\nedition = \"2021\"\npublish = false\n\n\
             [dependencies]\ndweet = {{ path = {:?}, default-features = false, features = [\"js\"] }}\n\n\
             [profile.dev]\nopt-level = 1\ndebug = 0\n\n[profile.dev.package.\"*\"]\nopt-level = 3\n\n[workspace]\n",
            root.display().to_string()
        ),
    )?;
    std::fs::copy(root.join("Cargo.lock"), dir.join("Cargo.lock"))?;
    let mut lib = String::from("#![allow(dead_code)]\npub use dweet::*;\n");
    let mut table =
        String::from("pub static PORTS: &[(&str, fn() -> Box<dyn dweet::Dweet>, &str)] = &[\n");
    for (_, name, source) in ports {
        std::fs::write(src.join(format!("{name}.rs")), source)?;
        lib += &format!("pub mod {name};\n");
        table += &format!("    ({name:?}, {name}::build, {name}::JS),\n");
    }
    lib += &table;
    lib += "];\n";
    std::fs::write(src.join("lib.rs"), lib)?;
    std::fs::write(
        src.join("main.rs"),
        r#"//! Verifies one translated port: prints "identical" and exits 0, or exits 1.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (name, frames) = (&args[1], &args[2]);
    let Some((_, build, js)) = port_corpus::PORTS.iter().find(|p| p.0 == name) else {
        std::process::exit(3);
    };
    let opts = dweet::verify::VerifyOptions {
        frames: dweet::verify::frames(Some(frames)).unwrap(),
        frame_limit: std::time::Duration::from_secs(20),
        ..Default::default()
    };
    let report = dweet::verify::verify_dweet(name, build(), js, &opts);
    match report {
        Ok(r) if r.passed() => println!("identical"),
        Ok(_) => std::process::exit(1),
        Err(_) => std::process::exit(2),
    }
}
"#,
    )?;
    Ok(())
}
