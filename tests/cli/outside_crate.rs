//! The crate as an outside project uses it: a tiny crate in `target/`, with a path dependency
//! on this one (`default-features = false`, headless), this project's `Cargo.lock` copied in,
//! built offline in debug mode (overflow checks on everywhere, tiny-skia included). It holds
//! every `rust,ignore` block of `docs/porting.md` as a module (the guide's `dweets/NAME.rs`
//! file forms, which name the crate `crate::` and so cannot be doc tests), a skeleton and a
//! translation from `dweet port`, and a main that draws with every composite operation and
//! runs each module's dweet: a debug-build panic anywhere fails the test.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The `rust,ignore` blocks of a markdown file.
fn ignore_blocks(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur: Option<String> = None;
    for line in md.lines() {
        let t = line.trim_start();
        match &mut cur {
            None if t.starts_with("```rust,ignore") => cur = Some(String::new()),
            Some(b) if t.starts_with("```") => {
                out.push(std::mem::take(b));
                cur = None;
            }
            Some(b) => {
                b.push_str(line);
                b.push('\n');
            }
            None => {}
        }
    }
    out
}

fn write(p: &Path, s: &str) {
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::fs::write(p, s).unwrap();
}

#[test]
fn an_outside_crate_builds_in_debug_and_draws_with_every_composite_operation() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir: PathBuf = root.join("target").join("outside-crate");
    let _ = std::fs::remove_dir_all(dir.join("src"));
    let guide = std::fs::read_to_string(root.join("docs/porting.md")).unwrap();
    let blocks = ignore_blocks(&guide);
    assert!(blocks.len() >= 2, "the guide's file-form blocks");
    write(
        &dir.join("Cargo.toml"),
        &format!(
            r#"[package]
name = "outside"
version = "0.1.0"
edition = "2021"
publish = false

[dependencies]
dweet = {{ path = {:?}, default-features = false }}
anyhow = "1"

# As docs/porting.md recommends: the project's dependency profile, so dependencies build
# optimised once; overflow checks stay on (a dev build).
[profile.dev.package."*"]
opt-level = 3

[workspace]
"#,
            root.display().to_string()
        ),
    );
    std::fs::copy(root.join("Cargo.lock"), dir.join("Cargo.lock")).unwrap();
    let mut lib = String::from(
        "//! Modules as they sit in dweets/: `crate::` is this crate, which re-exports dweet.\n\
         #![allow(dead_code)]\npub use dweet::*;\n",
    );
    let mut runs = String::new();
    for (k, b) in blocks.iter().enumerate() {
        write(&dir.join(format!("src/guide{k}.rs")), b);
        lib += &format!("pub mod guide{k};\n");
        if b.contains("pub const ENTRY") {
            runs += &format!("    outside::guide{k}::ENTRY,\n");
        }
    }
    let js = "c.width|=0;for(i=9;i--;x.fillRect(i*99,0,50,S(t+i)*500))x.fillStyle=R(i*20,0,0)";
    let skel = dweet::port::port_file("skel", js, false, "crate");
    let tr = dweet::port::port_file("trans", js, true, "crate");
    tr.translated.as_ref().expect("this dweet translates");
    write(&dir.join("src/skel.rs"), &skel.source);
    write(&dir.join("src/trans.rs"), &tr.source);
    lib += "pub mod skel;\npub mod trans;\n";
    runs += "    outside::skel::ENTRY,\n    outside::trans::ENTRY,\n";
    write(&dir.join("src/lib.rs"), &lib);
    write(
        &dir.join("src/main.rs"),
        &format!(
            r##"use dweet::{{CompositeOp, Context, Runner}};

fn main() {{
    // Every composite operation over translucent, overlapping colours: the lanes tiny-skia's
    // low-precision pipeline discards are exercised on both sides of every select.
    for (_, name) in CompositeOp::ALL {{
        let mut x = Context::with_size(64, 64);
        for (k, fill) in ["rgba(200,40,90,.6)", "#3af", "rgba(255,255,0,.3)", "rgba(10,200,30,.9)"].iter().enumerate() {{
            x.set_fill_style(*fill);
            x.fill_rect(k as f64 * 9.0, 0.0, 40.0, 64.0);
            x.set_global_composite_operation(name);
        }}
        x.begin_path();
        x.arc(32.0, 32.0, 20.0, 0.0, 7.0, false);
        x.fill();
        x.set_fill_style("rgba(90,90,250,.5)");
        x.fill_rect(5.5, 5.5, 50.0, 50.0);
    }}
    let entries = [
{runs}    ];
    for e in entries {{
        let mut r = Runner::new((e.build)(&Default::default()).unwrap());
        r.run_to(5, |f| assert!(f.error.is_none(), "{{}}: {{:?}}", e.name, f.error));
    }}
    println!("drew {{}} composite operations and ran {{}} dweets", CompositeOp::ALL.len(), entries.len());
}}
"##
        ),
    );
    let target = root.join("target");
    let o = Command::new(env!("CARGO"))
        .args(["build", "--offline", "--quiet"])
        .current_dir(&dir)
        .env("CARGO_TARGET_DIR", target.join("outside-crate-target"))
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "the outside crate failed to build:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let bin = target.join("outside-crate-target/debug/outside");
    let o = Command::new(&bin).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.contains("drew 26 composite operations"), "{out}");
}
