//! Keeps the code's own documentation from drifting: every Rust file of the library, the binary
//! and the dweets opens with a `//!` comment saying what it owns (the README's layout table
//! names the folders; each file says the rest). `.ci/run` also builds the docs with warnings
//! as errors, which catches broken intra-doc links and missing docs on public items.

use std::path::{Path, PathBuf};

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn every_source_file_opens_with_a_module_comment() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for d in ["src", "dweets"] {
        rust_files(&root.join(d), &mut files);
    }
    assert!(files.len() > 50, "found only {} files", files.len());
    let missing: Vec<_> = files
        .iter()
        .filter(|p| {
            let text = std::fs::read_to_string(p).unwrap();
            !text.trim_start().starts_with("//!")
        })
        .map(|p| p.strip_prefix(root).unwrap().display().to_string())
        .collect();
    assert!(
        missing.is_empty(),
        "files without a //! comment: {missing:?}"
    );
}

#[test]
fn the_layout_table_names_paths_that_exist() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let start = readme.find("## Layout").expect("README has a layout table");
    let mut checked = 0;
    for line in readme[start..]
        .lines()
        .skip(1)
        .take_while(|l| !l.starts_with("## "))
    {
        let Some(cell) = line.strip_prefix("| ").and_then(|l| l.split(" | ").next()) else {
            continue;
        };
        for path in cell.split(", ").map(|p| p.trim().trim_matches('`')) {
            if path.is_empty() || path == "path" || path.starts_with("---") {
                continue;
            }
            assert!(
                root.join(path).exists(),
                "README layout names {path}, which is not there"
            );
            checked += 1;
        }
    }
    assert!(checked >= 20, "only {checked} paths checked");
}
