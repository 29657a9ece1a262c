//! `dweet port`: a new `dweets/NAME.rs` from a dweet's JavaScript, and its line in
//! `dweets/mod.rs`.
//!
//! The file holds the JavaScript as posted (`JS`), a port with the right imports, and `ENTRY`.
//! The port is the mechanical translation of [`translate`] where it succeeds (to review, then
//! `dweet verify NAME`), else a skeleton closure that compiles as it is, with one comment per
//! JavaScript statement to write the Rust beside. Everything here returns text or errors; the
//! binary writes the files.

pub mod parse;
pub mod translate;

use anyhow::{bail, Result};

/// What [`port_file`] made.
#[derive(Debug, Clone)]
pub struct PortFile {
    /// The Rust source of `dweets/NAME.rs`.
    pub source: String,
    /// `Ok` when the port is a translation; otherwise why it is only a skeleton.
    pub translated: std::result::Result<(), translate::TranslateError>,
}

/// Rust keywords (strict, reserved and weak) a module cannot be called.
const KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen", "union",
];

/// Checks that `name` can be a dweet module: a lowercase Rust identifier, not a keyword, not
/// already one of `taken` (the modules `dweets/mod.rs` has, or the registry's names).
pub fn check_name(name: &str, taken: &[&str]) -> Result<()> {
    let ok_chars = name
        .chars()
        .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
    let ok_start = name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_lowercase() || c == '_');
    if name.is_empty() || !ok_chars || !ok_start || name == "_" {
        bail!("{name:?} cannot name a dweet module: use lowercase letters, digits and '_', starting with a letter (like my_dweet)");
    }
    if KEYWORDS.contains(&name) {
        bail!("{name:?} is a Rust keyword and cannot name a module; pick another name");
    }
    if matches!(name, "mod" | "all" | "tests") || taken.contains(&name) {
        bail!("there is already a dweet or module called {name:?}; pick another name (or use --force to replace dweets/{name}.rs)");
    }
    Ok(())
}

/// The modules `dweets/mod.rs` declares (`pub mod NAME;`).
pub fn modules(mod_rs: &str) -> Vec<&str> {
    mod_rs
        .lines()
        .filter_map(|l| l.trim().strip_prefix("pub mod "))
        .filter_map(|l| l.strip_suffix(';'))
        .collect()
}

/// `dweets/mod.rs` with `name` added: its `pub mod` line after the others and its entry at the
/// end of `ALL`. Unchanged when it is already there.
pub fn register(mod_rs: &str, name: &str) -> Result<String> {
    if modules(mod_rs).contains(&name) {
        return Ok(mod_rs.to_string());
    }
    let lines: Vec<&str> = mod_rs.lines().collect();
    let Some(last_mod) = lines.iter().rposition(|l| l.trim().starts_with("pub mod ")) else {
        bail!("dweets/mod.rs has no `pub mod` lines to add to");
    };
    let Some(all) = lines.iter().position(|l| l.contains("pub static ALL")) else {
        bail!("dweets/mod.rs has no `pub static ALL` list to add to");
    };
    let Some(close) = lines[all..]
        .iter()
        .position(|l| l.trim() == "];")
        .map(|p| p + all)
    else {
        bail!("dweets/mod.rs: the ALL list has no closing `];`");
    };
    let mut out: Vec<String> = Vec::new();
    for (k, l) in lines.iter().enumerate() {
        if k == close {
            out.push(format!("    {name}::ENTRY,"));
        }
        out.push(l.to_string());
        if k == last_mod {
            out.push(format!("pub mod {name};"));
        }
    }
    Ok(out.join("\n") + "\n")
}

/// A Rust string literal holding `s` exactly: a raw string where it can be, else escaped.
fn rust_str(s: &str) -> String {
    if !s.contains('\r') && !s.contains('\0') {
        let mut hashes = String::from("#");
        while s.contains(&format!("\"{hashes}")) {
            hashes.push('#');
        }
        format!("r{hashes}\"{s}\"{hashes}")
    } else {
        format!("{s:?}")
    }
}

/// The skeleton's body: one comment per JavaScript statement (nested ones indented).
fn statement_comments(js: &str, depth: usize) -> String {
    use parse::StmtKind;
    fn walk(js: &str, s: &parse::Stmt, d: usize, out: &mut String) {
        let head_end = match &s.kind {
            StmtKind::For(.., b) | StmtKind::While(_, b) | StmtKind::With(_, b) => b.span.0,
            StmtKind::If(_, a, _) => a.span.0,
            StmtKind::DoWhile(..) => s.span.0 + 2,
            _ => s.span.1,
        };
        if !matches!(s.kind, StmtKind::Block(_) | StmtKind::Empty) {
            let text: Vec<&str> = js
                .get(s.span.0..head_end.max(s.span.0))
                .unwrap_or("")
                .split_whitespace()
                .collect();
            out.push_str(&format!("{}// {}\n", "    ".repeat(d), text.join(" ")));
        }
        let inner = d + 1;
        match &s.kind {
            StmtKind::For(.., b)
            | StmtKind::While(_, b)
            | StmtKind::DoWhile(b, _)
            | StmtKind::With(_, b) => walk(js, b, inner, out),
            StmtKind::If(_, a, b) => {
                walk(js, a, inner, out);
                if let Some(b) = b {
                    out.push_str(&format!("{}// else\n", "    ".repeat(d)));
                    walk(js, b, inner, out);
                }
            }
            StmtKind::Block(v) => v.iter().for_each(|s| walk(js, s, d, out)),
            _ => {}
        }
    }
    let mut out = String::new();
    match parse::parse_program(js) {
        Ok(prog) => prog.iter().for_each(|s| walk(js, s, depth, &mut out)),
        Err(_) => {
            // Not in the subset the parser reads: one comment per line of the JavaScript.
            for l in js.lines().filter(|l| !l.trim().is_empty()) {
                out.push_str(&format!("{}// {}\n", "    ".repeat(depth), l.trim()));
            }
        }
    }
    out
}

/// The source of `dweets/NAME.rs` for `js`. `krate` is how the file names this crate: `crate`
/// inside it (the `dweets/` folder), `dweet` from an outside crate. With `translate`, the port
/// is the mechanical translation where there is one.
pub fn port_file(name: &str, js: &str, translate: bool, krate: &str) -> PortFile {
    let translation = if translate {
        translate::translate(js).map(Some)
    } else {
        Ok(None)
    };
    let mut s = String::new();
    s += &format!("//! `{name}`: a dweet ported from its JavaScript by `dweet port`.\n//!\n");
    match &translation {
        Ok(Some(_)) => s += &format!("//! The port below is a mechanical translation: review it, then run `dweet verify {name}`.\n"),
        _ => s += &format!("//! Write the port in `build`, call for call, beside the comments; `dweet verify {name}` checks it.\n"),
    }
    s += "#![allow(non_snake_case, unused_imports, unused_mut, unused_variables, unused_assignments, unused_parens, unused_braces)]\n";
    s += "#![allow(clippy::all)]\n\n";
    s += &format!(
        "use {krate}::{{jsmath, jsnum as js, registry::Entry, to_int32, Context, Dweet, JsRandom, C, R, S, T}};\n\n"
    );
    s += "/// The dweet as it runs on dwitter.net.\n";
    s += &format!("pub const JS: &str = {};\n\n", rust_str(js));
    let translated = match translation {
        Ok(Some(t)) => {
            s += &t
                .code
                .replace("dweet verify NAME", &format!("dweet verify {name}"));
            Ok(())
        }
        other => {
            s += "/// The port: write the Rust for each JavaScript statement below its comment.\n";
            s += "pub fn build() -> Box<dyn Dweet> {\n";
            s += "    Box::new(move |t: f64, x: &mut Context| {\n";
            s += &statement_comments(js, 2);
            s += "    })\n}\n";
            match other {
                Err(e) => Err(e),
                _ => Err(translate::TranslateError(
                    "translation not asked for".into(),
                )),
            }
        }
    };
    s += &format!(
        "\n/// The registry entry.\npub const ENTRY: Entry = Entry {{\n    name: {name:?},\n    description: \"ported with `dweet port`: describe it here\",\n    js: JS,\n    build: |_| Ok(build()),\n}};\n"
    );
    PortFile {
        source: s,
        translated,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_checked() {
        assert!(check_name("my_dweet2", &["default"]).is_ok());
        for bad in [
            "", "2x", "My", "a-b", "fn", "type", "_", "default", "mod", "é",
        ] {
            assert!(check_name(bad, &["default"]).is_err(), "{bad}");
        }
        let e = check_name("fn", &[]).unwrap_err().to_string();
        assert!(e.contains("keyword"), "{e}");
    }

    #[test]
    fn registering_adds_the_module_and_the_entry_once() {
        let m = "use x;\n\npub mod a;\npub mod b;\n\npub static ALL: &[Entry] = &[\n    a::ENTRY,\n    b::ENTRY,\n];\n";
        let r = register(m, "c").unwrap();
        assert_eq!(modules(&r), vec!["a", "b", "c"]);
        assert!(r.contains("    b::ENTRY,\n    c::ENTRY,\n];"), "{r}");
        assert_eq!(register(&r, "c").unwrap(), r);
        assert!(register("nothing", "c").is_err());
    }

    #[test]
    fn the_skeleton_has_a_comment_per_statement_and_the_js_exactly() {
        let js = "c.width|=0\r\nfor(i=9;i--;)x.fillRect(i,0,1,1)";
        let f = port_file("demo", js, false, "crate");
        assert!(f.translated.is_err());
        assert!(f.source.contains("// c.width|=0\n"), "{}", f.source);
        assert!(f.source.contains("// for(i=9;i--;)\n"), "{}", f.source);
        assert!(
            f.source.contains("            // x.fillRect(i,0,1,1)\n"),
            "{}",
            f.source
        );
        assert!(f.source.contains("\"c.width|=0\\r\\nfor"), "{}", f.source);
        assert!(f.source.contains("pub const ENTRY: Entry"));
        let f = port_file("demo", "x.fillRect(0,0,9,9)", true, "crate");
        assert!(f.translated.is_ok());
        assert!(
            f.source.contains("x.fill_rect(0.0, 0.0, 9.0, 9.0);"),
            "{}",
            f.source
        );
        assert!(
            f.source.contains("r#\"x.fillRect(0,0,9,9)\"#"),
            "{}",
            f.source
        );
    }
}
