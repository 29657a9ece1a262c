//! `dweet capture --js/--code`, `dweet corpus`: deterministic PNGs, stdin, seeds, and one-line
//! errors with exit 2 for bad input.
#![cfg(feature = "js")]

use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

fn dweet(args: &[&str], stdin: Option<&str>) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_dweet"));
    cmd.args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = cmd.spawn().unwrap();
    if let Some(s) = stdin {
        child.stdin.take().unwrap().write_all(s.as_bytes()).unwrap();
    }
    drop(child.stdin.take());
    child.wait_with_output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

const RANDOM_DWEET: &str = "c.width=320;for(i=99;i--;)x.fillStyle=R(Math.random()*255,99,Math.random()*255),x.fillRect(Math.random()*320,Math.random()*180,20,20)";

#[test]
fn capture_of_code_is_byte_identical_across_runs() {
    let base = std::env::temp_dir().join(format!("dweet-js-cli-{}", std::process::id()));
    let (a, b) = (base.join("a"), base.join("b"));
    for dir in [&a, &b] {
        let o = dweet(
            &[
                "capture",
                "--code",
                RANDOM_DWEET,
                "--frames",
                "0,3",
                "--out",
                dir.to_str().unwrap(),
            ],
            None,
        );
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 2);
    }
    let (fa, fb) = (files(&a), files(&b));
    assert_eq!(
        fa.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(),
        ["code-000000.png", "code-000003.png"]
    );
    assert_eq!(fa, fb, "same code, same seed: same bytes");
    // Another seed draws other squares; the same seed from stdin draws the same ones.
    let c = base.join("c");
    let o = dweet(
        &[
            "capture",
            "--js",
            "-",
            "--seed",
            "1",
            "--frames",
            "0",
            "--out",
            c.to_str().unwrap(),
        ],
        Some(RANDOM_DWEET),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let fc = files(&c);
    assert_eq!(fc[0].0, "stdin-000000.png");
    assert_ne!(fc[0].1, fa[0].1);
    let d = base.join("d");
    let o = dweet(
        &[
            "capture",
            "--js",
            "-",
            "--seed",
            "0",
            "--frames",
            "0",
            "--out",
            d.to_str().unwrap(),
        ],
        Some(RANDOM_DWEET),
    );
    assert!(o.status.success());
    assert_eq!(files(&d)[0].1, fa[0].1);
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_dweets_js_file_is_named_after_its_stem_and_errors_go_to_stderr() {
    let base = std::env::temp_dir().join(format!("dweet-js-file-{}", std::process::id()));
    std::fs::create_dir_all(&base).unwrap();
    let f = base.join("my dweet.js");
    std::fs::write(&f, "x.fillRect(0,0,9,9);if(frame>1)nope()").unwrap();
    let o = dweet(
        &[
            "capture",
            "--js",
            f.to_str().unwrap(),
            "--frames",
            "0..3",
            "--out",
            base.to_str().unwrap(),
            "--raw",
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(base.join("my_dweet-000002.png").exists());
    let err = stderr(&o);
    assert_eq!(
        err.lines().count(),
        1,
        "one line for the repeated error: {err}"
    );
    assert!(err.contains("ReferenceError: nope is not defined"), "{err}");
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn bad_input_is_a_one_line_error_with_exit_2() {
    for args in [
        vec!["capture", "--js", "/no/such/file.js"],
        vec!["capture", "default", "--code", "1"],
        vec!["capture", "--js", "a.js", "--code", "1"],
        vec!["run", "default", "--code", "1"],
        vec!["capture", "--code", "1", "--seed", "x"],
        vec!["corpus", "--corpus", "/no/such/corpus.json"],
    ] {
        let o = dweet(&args, None);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        // Ours are one `dweet: ...` line; clap's usage errors start with `error:`.
        let err = stderr(&o);
        let first = err.lines().next().unwrap_or_default();
        assert!(
            first.starts_with("dweet: ") || first.starts_with("error: "),
            "{args:?}: {err}"
        );
    }
    let o = dweet(&["capture", "--js", "/no/such/file.js"], None);
    assert_eq!(stderr(&o).lines().count(), 1);
    assert!(stderr(&o).contains("/no/such/file.js"));
}

#[test]
fn corpus_classifies_a_small_corpus() {
    let base = std::env::temp_dir().join(format!("dweet-js-corpus-{}", std::process::id()));
    std::fs::create_dir_all(&base).unwrap();
    let corpus = base.join("corpus.json");
    std::fs::write(
        &corpus,
        r#"{"dweets":[
          {"id":1,"author":"a","code":"x.fillRect(0,0,9,9)"},
          {"id":2,"author":"b","code":"if(frame>1)nope()"},
          {"id":3,"author":"c","code":"x.createLinearGradient(0,0,9,9)"},
          {"id":4,"author":"d","code":"x.fillRect("}
        ]}"#,
    )
    .unwrap();
    let node = base.join("node.json");
    std::fs::write(
        &node,
        r#"{"dweets":[{"id":1,"status":"clean","ms_per_frame":0.1},
          {"id":2,"status":"error","error":"ReferenceError: nope is not defined"},
          {"id":3,"status":"clean"},{"id":4,"status":"error","error":"SyntaxError: Unexpected token '}'"}]}"#,
    )
    .unwrap();
    let o = dweet(
        &[
            "corpus",
            "--frames",
            "3",
            "--json",
            "--corpus",
            corpus.to_str().unwrap(),
            "--node",
            node.to_str().unwrap(),
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        j["counts"],
        serde_json::json!({"clean": 1, "error": 2, "missing": 1})
    );
    assert_eq!(j["missing_apis"][0]["api"], "x.createLinearGradient");
    let d = &j["dweets"];
    assert_eq!(d[1]["error"], "ReferenceError: nope is not defined");
    assert_eq!(d[1]["error_frame"], 1);
    assert_eq!(d[3]["kind"], "syntax");
    assert_eq!(j["node"]["compared"], 4);
    assert_eq!(j["node"]["same_outcome"], 3, "all but the missing gradient");
    let text = dweet(
        &[
            "corpus",
            "--frames",
            "2",
            "--corpus",
            corpus.to_str().unwrap(),
        ],
        None,
    );
    let out = String::from_utf8_lossy(&text.stdout);
    assert!(out.contains("missing      1   25.0%"), "{out}");
    let _ = std::fs::remove_dir_all(&base);
}
