//! One list of photon models: the docs' model table (`docs/photon.md`) is
//! `ModelKind::ALL` with its helps, and every `--model NAME` / `--against NAME` written in
//! the README and the docs names a model the enum has (a name or an accepted alias).

use dweet::photon::models::ModelKind;

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR")))
        .unwrap_or_else(|e| panic!("reading {path}: {e}"))
}

#[test]
fn the_docs_model_table_is_the_enum() {
    let doc = read("docs/photon.md");
    let table = doc
        .split("<!-- models -->")
        .nth(1)
        .and_then(|r| r.split("<!-- /models -->").next())
        .expect("docs/photon.md has a <!-- models --> table");
    let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| `")).collect();
    let names: Vec<&str> = rows.iter().map(|r| r.split('`').nth(1).unwrap()).collect();
    let want: Vec<&str> = ModelKind::ALL.iter().map(|m| m.name()).collect();
    assert_eq!(
        names, want,
        "docs/photon.md lists other models than ModelKind::ALL"
    );
    for (row, m) in rows.iter().zip(ModelKind::ALL) {
        assert!(
            row.contains(m.help()),
            "the row of {m} does not say {:?}",
            m.help()
        );
        for a in m.aliases() {
            assert!(
                row.contains(&format!("`{a}`")),
                "the row of {m} does not give its alias {a}"
            );
        }
    }
}

#[test]
fn every_model_named_in_the_docs_exists() {
    let mut checked = 0;
    for path in ["README.md", "docs/photon.md"] {
        let text = read(path);
        for flag in ["--model ", "--against ", "--model=", "--against="] {
            for part in text.split(flag).skip(1) {
                let word: String = part
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '-' || *c == '_')
                    .collect();
                if word.is_empty() || word.chars().all(|c| c.is_ascii_uppercase()) {
                    continue; // `--model MODEL`, `--model <...>`
                }
                assert!(
                    ModelKind::from_name(&word).is_some(),
                    "{path}: `{flag}{word}` names no model ({})",
                    ModelKind::names()
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 5, "only {checked} model names found in the docs");
}
