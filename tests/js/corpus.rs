//! Real dweets from the corpus (`../shared/dweets-corpus.json`, read where it lies; set
//! `DWEET_CORPUS` to another path): a fixed sample runs, and a unicode-packed one unpacks.
//! Skipped, with a message, when the corpus is not there.
#![cfg(feature = "js")]

use dweet::js::corpus::{load, run_one, Entry, Status};
use dweet::js::JsOptions;
use std::path::PathBuf;

fn corpus() -> Option<Vec<Entry>> {
    let path = std::env::var_os("DWEET_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/dweets-corpus.json")
        });
    if !path.exists() {
        eprintln!("skipped: no corpus at {}", path.display());
        return None;
    }
    Some(load(&path).expect("the corpus parses"))
}

#[test]
fn the_packed_dweet_21705_unpacks_and_runs_cleanly() {
    let Some(c) = corpus() else { return };
    let e = c
        .iter()
        .find(|e| e.id == 21705)
        .expect("dweet 21705 is in the corpus");
    assert!(e.code.starts_with("eval(unescape(escape`"));
    let o = run_one(e, 3, JsOptions::default());
    assert_eq!((o.status, o.error.as_deref()), (Status::Clean, None));
}

#[test]
fn a_fixed_sample_mostly_runs_cleanly_and_every_failure_is_named() {
    let Some(c) = corpus() else { return };
    let sample: Vec<&Entry> = c.iter().step_by(20).collect();
    let mut clean = 0;
    for e in &sample {
        let o = run_one(e, 3, JsOptions::default());
        match o.status {
            Status::Clean => clean += 1,
            Status::Missing => assert!(!o.missing.is_empty()),
            Status::Error => assert!(
                o.error.as_deref().is_some_and(|m| !m.is_empty()),
                "{}",
                e.id
            ),
        }
    }
    assert!(
        clean * 10 >= sample.len() * 7,
        "{clean} of {} clean",
        sample.len()
    );
}
