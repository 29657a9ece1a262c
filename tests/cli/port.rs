//! `dweet port`: writes dweets/NAME.rs and registers it, never overwrites without --force, and
//! refuses names that cannot be modules. (That what it writes compiles, skeleton and
//! translation both, is `tests/outside_crate.rs`'s.)

use std::path::PathBuf;
use std::process::{Command, Output};

fn dweet(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dweet"))
        .args(args)
        .output()
        .unwrap()
}

fn scratch(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dweet-port-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let real =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/dweets/mod.rs")).unwrap();
    std::fs::write(d.join("mod.rs"), real).unwrap();
    d
}

#[test]
fn port_writes_the_file_registers_it_and_protects_it() {
    let d = scratch("write");
    let dir = d.to_str().unwrap();
    let js = "c.width|=0;for(i=9;i--;x.fillRect(i*99,0,50,S(t+i)*500))x.fillStyle=R(i*20,0,0)";
    let o = dweet(&["port", "bars", "--code", js, "--dir", dir]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("translated the JavaScript"), "{out}");
    let file = std::fs::read_to_string(d.join("bars.rs")).unwrap();
    assert!(
        file.contains(&format!("pub const JS: &str = r#\"{js}\"#;")),
        "{file}"
    );
    assert!(file.contains("use crate::{"), "{file}");
    assert!(file.contains("pub const ENTRY: Entry = Entry {"), "{file}");
    assert!(file.contains("x.set_fill_style(R("), "{file}");
    let m = std::fs::read_to_string(d.join("mod.rs")).unwrap();
    assert!(
        m.contains("pub mod bars;") && m.contains("    bars::ENTRY,\n];"),
        "{m}"
    );

    // Again without --force: refused in one line, the file unchanged.
    let o = dweet(&[
        "port",
        "bars",
        "--code",
        "x.fillRect(0,0,1,1)",
        "--dir",
        dir,
    ]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("--force") && e.trim().lines().count() == 1,
        "{e}"
    );
    assert_eq!(std::fs::read_to_string(d.join("bars.rs")).unwrap(), file);
    // With --force and --no-translate: the skeleton, registered once.
    let o = dweet(&[
        "port",
        "bars",
        "--code",
        "x.fillRect(0,0,1,1)",
        "--dir",
        dir,
        "--force",
        "--no-translate",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let skel = std::fs::read_to_string(d.join("bars.rs")).unwrap();
    assert!(skel.contains("        // x.fillRect(0,0,1,1)\n"), "{skel}");
    let m2 = std::fs::read_to_string(d.join("mod.rs")).unwrap();
    assert_eq!(m2.matches("pub mod bars;").count(), 1);
    // JavaScript it cannot translate: the skeleton, and why.
    let o = dweet(&[
        "port",
        "arr",
        "--code",
        "a=[1,2];x.fillRect(a[0],0,9,9)",
        "--dir",
        dir,
    ]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("no mechanical translation"));
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn names_that_cannot_be_modules_are_refused() {
    let d = scratch("names");
    let dir = d.to_str().unwrap();
    for (name, why) in [
        ("2fast", "lowercase"),
        ("My-Dweet", "lowercase"),
        ("fn", "keyword"),
        ("default", "already"),
        ("photon", "already"),
    ] {
        let o = dweet(&["port", name, "--code", "x.fillRect(0,0,1,1)", "--dir", dir]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            e.contains(why) && e.trim().lines().count() == 1,
            "{name}: {e}"
        );
    }
    let o = dweet(&["port", "x1", "--dir", dir]);
    assert_eq!(o.status.code(), Some(2), "no JavaScript given");
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1, "only mod.rs");
    let _ = std::fs::remove_dir_all(&d);
}
