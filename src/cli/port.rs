//! `dweet port NAME --code '...'|--js FILE`: writes `dweets/NAME.rs` (the JavaScript, the
//! port, `ENTRY`) and registers it in `dweets/mod.rs` ([`dweet::port`] makes the text; this
//! module owns the flags, the files and what is printed).

use super::args::JsFlags;
use anyhow::{bail, Context as _, Result};
use clap::Args as ClapArgs;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// `dweet port`.
#[derive(Debug, Clone, ClapArgs)]
pub struct PortArgs {
    /// The new dweet's name: its module `dweets/NAME.rs` and its `dweet list` name.
    pub name: String,
    /// The dweet's JavaScript (--js FILE or --code '...').
    #[command(flatten)]
    pub js: JsFlags,
    /// Write the skeleton only (comments per statement), without the mechanical translation.
    #[arg(long)]
    pub no_translate: bool,
    /// Replace an existing dweets/NAME.rs.
    #[arg(long)]
    pub force: bool,
    /// The dweets folder of the checkout.
    #[arg(long, value_name = "DIR", default_value = "dweets")]
    pub dir: PathBuf,
}

/// Runs `dweet port`.
pub fn run(a: PortArgs) -> Result<ExitCode> {
    let Some(src) = super::js::source(&a.js)? else {
        bail!("give the dweet's JavaScript with --code '...' or --js FILE");
    };
    let mod_path = a.dir.join("mod.rs");
    let mod_rs = std::fs::read_to_string(&mod_path).with_context(|| {
        format!(
            "reading {} (run dweet port in the project's checkout, or pass --dir)",
            mod_path.display()
        )
    })?;
    let file = a.dir.join(format!("{}.rs", a.name));
    let exists = file.exists();
    if exists && !a.force {
        bail!("{} exists; pass --force to replace it", file.display());
    }
    let mut taken: Vec<&str> = dweet::port::modules(&mod_rs);
    taken.extend(dweet::registry::all().iter().map(|e| e.name));
    if a.force {
        taken.retain(|n| *n != a.name);
    }
    dweet::port::check_name(&a.name, &taken)?;
    let out = dweet::port::port_file(&a.name, &src.code, !a.no_translate, "crate");
    let new_mod = dweet::port::register(&mod_rs, &a.name)?;
    write_new(&file, out.source.as_bytes())?;
    if new_mod != mod_rs {
        write_new(&mod_path, new_mod.as_bytes())?;
    }
    let mut o = std::io::stdout().lock();
    writeln!(o, "wrote {}", file.display())?;
    if new_mod != mod_rs {
        writeln!(o, "registered {} in {}", a.name, mod_path.display())?;
    }
    match &out.translated {
        Ok(()) => writeln!(
            o,
            "translated the JavaScript into a closure: review it, then `cargo run --release -- verify {}`",
            a.name
        )?,
        Err(e) if a.no_translate => {
            let _ = e;
            writeln!(o, "wrote the skeleton: write the port, then `cargo run --release -- verify {}`", a.name)?
        }
        Err(e) => writeln!(
            o,
            "no mechanical translation ({e}); wrote the skeleton: write the port, then `cargo run --release -- verify {}`",
            a.name
        )?,
    }
    Ok(ExitCode::SUCCESS)
}

/// Writes through a temporary file and a rename, so a failure leaves nothing half-written.
fn write_new(path: &std::path::Path, bytes: &[u8]) -> Result<()> {
    let tmp = path.with_extension("rs.partial");
    let r = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r.with_context(|| format!("writing {}", path.display()))
}
