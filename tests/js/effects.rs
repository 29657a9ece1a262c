//! The bindings of `shadowColor`, `shadowBlur`, `shadowOffsetX/Y` and `filter`: getters and
//! setters as Chrome's (invalid values ignored, strings kept as set), save/restore, and the
//! same pixels as the Rust port's calls, and the pixels of real Skia (Node + `@napi-rs/canvas`)
//! for the cases in tests/harness/skia/cases/effects-*.js.
#![cfg(feature = "js")]

use crate::support::node;

use dweet::js::{JsDweet, JsOptions};
use dweet::{Context, Dweet};
use std::path::Path;
use std::process::Command;

/// One frame of `code` on a fresh canvas; panics if it throws.
fn js(code: &str) -> Context {
    let mut d = JsDweet::new(code, JsOptions::default()).expect("engine starts");
    let mut x = Context::new();
    x.set_frame(1);
    d.frame(0.0, &mut x);
    assert_eq!(d.last_error(), None, "{code}");
    assert!(
        d.missing_apis().is_empty(),
        "{code}: {:?}",
        d.missing_apis()
    );
    x
}

/// Runs `code`, which throws (with the message) when a check fails.
fn check(code: &str) {
    js(code);
}

#[test]
fn shadow_getters_and_setters() {
    check(
        "function eq(a,b){if(a!==b)throw new Error(a+' !== '+b)}\
         eq(x.shadowColor,'rgba(0, 0, 0, 0)');eq(x.shadowBlur,0);eq(x.shadowOffsetX,0);eq(x.shadowOffsetY,0);\
         x.shadowColor='red';eq(x.shadowColor,'#ff0000');\
         x.shadowColor='bogus';eq(x.shadowColor,'#ff0000');\
         x.shadowColor='rgba(1,2,3,.5)';eq(x.shadowColor,'rgba(1, 2, 3, 0.5)');\
         x.shadowBlur=5;x.shadowBlur=-3;x.shadowBlur=NaN;x.shadowBlur=Infinity;eq(x.shadowBlur,5);\
         x.shadowBlur='7';eq(x.shadowBlur,7);\
         x.shadowOffsetX=-4.5;x.shadowOffsetX=Infinity;eq(x.shadowOffsetX,-4.5);\
         x.shadowOffsetY='2';x.shadowOffsetY=NaN;eq(x.shadowOffsetY,2);\
         x.save();x.shadowBlur=1;x.shadowColor='#fff';x.shadowOffsetX=0;x.restore();\
         eq(x.shadowBlur,7);eq(x.shadowColor,'rgba(1, 2, 3, 0.5)');eq(x.shadowOffsetX,-4.5);\
         c.width=c.width;eq(x.shadowBlur,0);eq(x.shadowColor,'rgba(0, 0, 0, 0)')",
    );
}

#[test]
fn filter_getter_and_setter() {
    check(
        "function eq(a,b){if(a!==b)throw new Error(JSON.stringify(a)+' !== '+b)}\
         eq(x.filter,'none');x.filter='blur(4px)';eq(x.filter,'blur(4px)');\
         x.filter='';x.filter='bogus(1)';x.filter='inherit';x.filter='blur(-1px)';eq(x.filter,'blur(4px)');\
         x.filter='  invert(1)  ';eq(x.filter,'  invert(1)  ');\
         x.save();x.filter='none';eq(x.filter,'none');x.restore();eq(x.filter,'  invert(1)  ');\
         x.filter='blur(5px)contrast(1%)';eq(x.filter,'blur(5px)contrast(1%)')",
    );
}

#[test]
fn shadowed_drawing_matches_the_port() {
    let got = js("x.shadowColor='#0af';x.shadowBlur=30;x.shadowOffsetY=9;\
         for(i=0;i++<9;)x.fillRect(100*i,200,50,80);\
         x.rotate(.2);x.lineWidth=5;x.strokeRect(300,400,90,40);\
         x.beginPath();x.arc(900,600,50,0,6);x.fill()");
    let mut want = Context::new();
    want.set_frame(1);
    want.set_shadow_color("#0af");
    want.set_shadow_blur(30.0);
    want.set_shadow_offset_y(9.0);
    for i in 1..10 {
        want.fill_rect(100.0 * i as f64, 200.0, 50.0, 80.0);
    }
    want.rotate(0.2);
    want.set_line_width(5.0);
    want.stroke_rect(300.0, 400.0, 90.0, 40.0);
    want.begin_path();
    want.arc(900.0, 600.0, 50.0, 0.0, 6.0, false);
    want.fill();
    assert_eq!(got.state(), want.state());
    assert_eq!(got.pixmap().unwrap().data(), want.pixmap().unwrap().data());
    // And the shadow is there: blue-ish below the first rect, where no rect is.
    let p = got.pixmap().unwrap().pixel(125, 285).unwrap();
    assert!(p.alpha() > 100 && p.blue() > p.red(), "{p:?}");
}

#[test]
fn filtered_drawing_matches_the_port() {
    let got = js(
        "x.fillStyle='#f00';x.filter='invert(1) blur(2px)';x.fillRect(10,10,50,50);\
         x.filter='none';x.fillRect(100,10,50,50);x.drawImage(c,0,100)",
    );
    let mut want = Context::new();
    want.set_fill_style("#f00");
    want.set_filter("invert(1) blur(2px)");
    want.fill_rect(10.0, 10.0, 50.0, 50.0);
    want.set_filter("none");
    want.fill_rect(100.0, 10.0, 50.0, 50.0);
    want.draw_image(0.0, 100.0);
    assert_eq!(got.pixmap().unwrap().data(), want.pixmap().unwrap().data());
    let p = got.pixmap().unwrap().pixel(35, 35).unwrap();
    assert_eq!(
        (p.red(), p.green(), p.blue(), p.alpha()),
        (0, 255, 255, 255)
    );
    let q = got.pixmap().unwrap().pixel(125, 35).unwrap();
    assert_eq!((q.red(), q.alpha()), (255, 255));
}

/// Runs `node SCRIPT ARGS` in `root`; panics with its output when it fails.
fn node(root: &Path, script: &str, args: &[&str]) {
    let out = Command::new("node")
        .arg(root.join(script))
        .args(args)
        .current_dir(root)
        .output()
        .expect("running node");
    assert!(
        out.status.success(),
        "{script} {args:?} failed ({}):\n{}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Writes the cases as a corpus file (`{dweets: [{id, code}]}`), each prefixed by `prefix`.
fn write_corpus(path: &Path, cases: &[(String, String)], prefix: &str) {
    let dweets: Vec<serde_json::Value> = cases
        .iter()
        .enumerate()
        .map(|(i, (name, code))| {
            serde_json::json!({"id": i + 1, "author": name, "awesome_count": 0,
                               "code": format!("{prefix}{code}")})
        })
        .collect();
    let j = serde_json::json!({"source": "tests/harness/skia/cases/effects-*.js", "count": dweets.len(),
                               "dweets": dweets});
    std::fs::write(path, j.to_string()).unwrap();
}

/// compare.mjs's per-dweet lowest PSNR (inf as infinity), by case number.
fn psnrs(json: &Path) -> Vec<(u64, f64)> {
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(json).unwrap()).unwrap();
    let mut v: Vec<(u64, f64)> = j["dweets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| {
            let p = &d["psnr"];
            let db = p
                .as_f64()
                .unwrap_or(if p == "inf" { f64::INFINITY } else { 0.0 });
            (d["id"].as_u64().unwrap(), db)
        })
        .collect();
    v.sort_by_key(|d| d.0);
    v
}

/// The cases of tests/harness/skia/cases/effects-*.js against real Skia: each rendered in Node with
/// `@napi-rs/canvas` and by our engine (`dweet capture --js`) through the corpus tools
/// (tests/harness/corpus/{node_run,ours_run,compare}.mjs), at the frames each case's header names.
/// Each must reach 45 dB (measured 52-74 dB), and the same cases with the shadow and filter
/// properties made inert must not (measured 15-32 dB), so the cases test the effects. Skipped
/// with a printed reason without node and the npm packages, unless `DWEET_REQUIRE_NODE=1`.
#[test]
fn shadows_and_filters_match_skia() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if !node::ready(root, "the Skia comparison of shadows and filters") {
        return;
    }
    let dir = root.join("tests/harness/skia/cases");
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with("effects-") && n.ends_with(".js"))
        .collect();
    names.sort();
    assert!(names.len() >= 6, "{names:?}");
    let mut frames = std::collections::BTreeSet::new();
    let cases: Vec<(String, String)> = names
        .iter()
        .map(|n| {
            let code = std::fs::read_to_string(dir.join(n)).unwrap();
            let header = code
                .lines()
                .find_map(|l| l.strip_prefix("// frames:"))
                .unwrap_or_else(|| panic!("{n} has no `// frames:` line"));
            frames.extend(header.split(',').map(|f| f.trim().parse::<u32>().unwrap()));
            (n.clone(), code)
        })
        .collect();
    let list = frames
        .iter()
        .map(|f| f.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let run = (frames.last().unwrap() + 1).to_string();
    let work = Path::new(env!("CARGO_TARGET_TMPDIR")).join("effects-skia");
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).unwrap();
    let p = |s: &str| work.join(s).to_str().unwrap().to_string();
    write_corpus(&work.join("fx.json"), &cases, "");
    let inert = "for(k of['shadowColor','shadowBlur','shadowOffsetX','shadowOffsetY','filter'])\
                 Object.defineProperty(x,k,{set(){},get(){}});\n";
    write_corpus(&work.join("plain.json"), &cases, inert);
    let bin = env!("CARGO_BIN_EXE_dweet");
    let common = ["--frames", &run, "--png-frames", &list];
    let fx = p("fx.json");
    let plain = p("plain.json");
    node(
        root,
        "tests/harness/corpus/node_run.mjs",
        &[
            &["--corpus", &fx, "--out", &p("node"), "--quiet"][..],
            &common,
        ]
        .concat(),
    );
    for (corpus, out) in [(&fx, "ours"), (&plain, "plain")] {
        node(
            root,
            "tests/harness/corpus/ours_run.mjs",
            &[
                &["--bin", bin, "--corpus", corpus, "--out", &p(out)][..],
                &common,
            ]
            .concat(),
        );
        let json = p(&format!("{out}.json"));
        node(
            root,
            "tests/harness/corpus/compare.mjs",
            &["--ours", &p(out), "--node", &p("node"), "--json", &json],
        );
    }
    let ours = psnrs(&work.join("ours.json"));
    let without = psnrs(&work.join("plain.json"));
    assert_eq!(ours.len(), cases.len(), "every case compared: {ours:?}");
    assert_eq!(without.len(), cases.len());
    for ((id, db), (_, bare)) in ours.iter().zip(&without) {
        let name = &cases[*id as usize - 1].0;
        eprintln!("{name}: {db:.2} dB against Skia ({bare:.2} dB without the effects)");
        assert!(*db >= 45.0, "{name}: {db:.2} dB against Skia");
        assert!(
            *bare < 35.0,
            "{name}: {bare:.2} dB even without the effects"
        );
    }
}
