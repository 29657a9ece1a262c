//! The clap definitions of the subcommands and the flags they share (each command with flags of
//! its own defines them beside its code: `bench.rs`, `brdf.rs`, `converge.rs`, `corpus.rs`,
//! `verify.rs`). Each flag's first doc paragraph is its
//! `-h` text; `--help` shows the rest.

use clap::{Args as ClapArgs, Parser, Subcommand};
use dweet::Settings;
use std::path::PathBuf;

/// A Dwitter runtime: run dweets in a window, or capture their frames headless.
///
/// With no command, runs the photon-mapping dweet in a window.
#[derive(Debug, Parser)]
#[command(name = "dweet", version, about, long_about)]
pub struct Args {
    /// What to do; default: `run photon`.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Whose Math to reproduce: S, C, T, Math.* and the ports' trigonometry, bit for bit.
    ///
    /// chromium (the default: today's Chromium, what most visitors use), chromium148 (an older
    /// build), firefox or node20. Applies to run,
    /// capture, corpus, verify and the photon tools. See docs/browsers.md.
    #[arg(long, global = true, value_name = "ENGINE", default_value = "chromium")]
    pub browser: Browser,
}

/// `--browser`: a [`MathProfile`](dweet::MathProfile) as clap parses it (an unknown name is
/// a usage error that lists the valid ones, exit code 2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Browser(pub dweet::MathProfile);

impl clap::ValueEnum for Browser {
    fn value_variants<'a>() -> &'a [Self] {
        const ALL: [Browser; 4] = [
            Browser(dweet::MathProfile::ALL[0]),
            Browser(dweet::MathProfile::ALL[1]),
            Browser(dweet::MathProfile::ALL[2]),
            Browser(dweet::MathProfile::ALL[3]),
        ];
        &ALL
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        Some(clap::builder::PossibleValue::new(self.0.name()).help(self.0.description()))
    }
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a dweet in a window at 60 Hz.
    ///
    /// Keys: Space pause, Right step (paused), R restart, S screenshot, G record a GIF
    /// (again to stop), F/F11 fullscreen,
    /// ] and [ double/halve the u calls per shown frame, Esc/Q quit.
    Run(RunArgs),
    /// Capture frames headless as PNGs.
    ///
    /// Example: dweet capture default --frames 0,90,600 --out out
    Capture(CaptureArgs),
    /// List the dweets with a one-line description each.
    List(ListArgs),
    /// Measure a photon model's reflectance on one flat surface (the photon dweet's BRDF).
    ///
    /// Example: dweet brdf --model dweet --incidence 30 --rattles 1 --photons 1000000 --json
    Brdf(crate::cli::brdf::BrdfArgs),
    /// Measure the photon dweet's error against run time, against a cached reference.
    ///
    /// Example: dweet converge photon --seconds 10 --model ideal --plot converge.png
    Converge(crate::cli::converge::ConvergeArgs),
    /// Measure a dweet's speed: the photon dweet's march steps and photons per second, or a
    /// dweet's JavaScript (--js/--code): ms per frame, u calls per second, and the split into
    /// interpreter, bindings and raster.
    ///
    /// Examples: dweet bench photon --model fast --threads 2 --seconds 3 --json;
    /// dweet bench --code 'for(i=0;i<1e4;i++)x.fillRect(i%1920,i/9,3,3)' --frames 120
    Bench(crate::cli::bench::BenchArgs),
    /// Run every dweet of a corpus headless and classify it: clean, throws, or missing API.
    ///
    /// Example: dweet corpus --frames 120 --json
    Corpus(crate::cli::corpus::CorpusArgs),
    /// Run a registered dweet's JavaScript and its Rust port side by side and compare frames.
    ///
    /// Exits 1 when a frame's PSNR is below --min-psnr. Example: dweet verify tangles
    Verify(crate::cli::verify::VerifyArgs),
    /// Start a port: write dweets/NAME.rs from a dweet's JavaScript and register it.
    ///
    /// The port is a mechanical translation where one exists, else a skeleton with a comment
    /// per statement. Example: dweet port bars --code 'for(i=9;i--;)x.fillRect(i*99,0,50,t*60)'
    Port(crate::cli::port::PortArgs),
    /// Record a dweet as an animated GIF or APNG (by the extension of --out).
    ///
    /// Example: dweet record default --seconds 3 --out bars.gif
    Record(crate::cli::record::RecordArgs),
}

/// A dweet's JavaScript instead of a registered dweet (needs the `js` feature).
#[derive(Debug, Clone, Default, ClapArgs)]
#[group(id = "js_source", multiple = true)]
pub struct JsFlags {
    /// Run dwitter JavaScript (the body of u(t)) from FILE, or from stdin with `-`.
    #[arg(long, value_name = "FILE", conflicts_with = "code")]
    pub js: Option<PathBuf>,
    /// Run this dwitter JavaScript (the body of u(t)).
    #[arg(long, value_name = "CODE")]
    pub code: Option<String>,
    /// Math.random seed for JavaScript dweets (mulberry32; default 0).
    #[arg(long, value_name = "N")]
    pub seed: Option<u32>,
    /// Memory budget of the dweet (its JavaScript heap and canvas together): bytes, or with K,
    /// M, G (powers of 1024). Default 8G. A request over it fails as in a browser and is
    /// reported.
    #[arg(long, value_name = "SIZE", value_parser = memory_size)]
    pub memory: Option<usize>,
}

impl JsFlags {
    /// True when JavaScript was given.
    pub fn given(&self) -> bool {
        self.js.is_some() || self.code.is_some()
    }
}

/// The most worker threads `--threads` accepts.
pub const MAX_THREADS: usize = 256;

/// `--threads N`: 0 (all cores) to [`MAX_THREADS`].
pub fn threads(s: &str) -> Result<usize, String> {
    let n: u64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number of threads"))?;
    if n > MAX_THREADS as u64 {
        return Err(format!(
            "{n} is more than the {MAX_THREADS} threads dweet runs at most (0 means all cores)"
        ));
    }
    Ok(n as usize)
}

/// `--memory SIZE`: at least [`dweet::budget::MIN_MEMORY`].
pub fn memory_size(s: &str) -> Result<usize, String> {
    let n = dweet::budget::parse_size(s)?;
    if n < dweet::budget::MIN_MEMORY {
        return Err(format!(
            "{s} is below the smallest budget, {} MiB",
            dweet::budget::MIN_MEMORY >> 20
        ));
    }
    Ok(n)
}

/// Settings passed to the dweet itself (used by the photon dweet; others ignore them).
#[derive(Debug, Clone, Default, ClapArgs)]
pub struct DweetFlags {
    /// Photon model (a live window's default: chains; headless: replay). `dweet`, the
    /// replay's old name, is accepted for one release.
    #[arg(long, value_name = "MODEL", value_enum)]
    pub model: Option<crate::cli::model_arg::ModelArg>,
    /// Photons traced per u(t) call in headless runs.
    #[arg(long, value_name = "N")]
    pub photons: Option<u64>,
    /// Scene scale in cells per unit (1 to 15, or auto: the window's width; a live window's
    /// default); grows the camera resolution with it.
    #[arg(long, value_name = "K")]
    pub scale: Option<String>,
    /// Tone-mapping exposure.
    #[arg(long, value_name = "E")]
    pub exposure: Option<f64>,
    /// Tone-mapping gamma.
    #[arg(long, value_name = "G")]
    pub gamma: Option<f64>,
    /// Worker threads for dweets that use them (default: all cores; at most 256).
    #[arg(long, value_name = "N", value_parser = threads)]
    pub threads: Option<usize>,
}

impl DweetFlags {
    /// The flags given, by name (`--model`), to say which do not apply to a dweet.
    pub fn given(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        let pairs = [
            ("--model", self.model.is_some()),
            ("--photons", self.photons.is_some()),
            ("--scale", self.scale.is_some()),
            ("--exposure", self.exposure.is_some()),
            ("--gamma", self.gamma.is_some()),
            ("--threads", self.threads.is_some()),
        ];
        for (name, set) in pairs {
            if set {
                v.push(name);
            }
        }
        v
    }

    /// An error when settings were given for a dweet that reads none (every dweet but
    /// `photon`, and JavaScript).
    pub fn check_applies(&self, dweet: &str) -> anyhow::Result<()> {
        let given = self.given();
        if given.is_empty() || dweet == "photon" {
            return Ok(());
        }
        anyhow::bail!(
            "{} only apply to the photon dweet; {dweet} takes no settings",
            given.join(", ")
        )
    }

    /// The flags as a settings bag for the registry.
    pub fn settings(&self) -> Settings {
        let mut s = Settings::new();
        if let Some(v) = &self.model {
            s.set("model", v.0.name());
        }
        if let Some(v) = self.photons {
            s.set("photons", v);
        }
        if let Some(v) = &self.scale {
            s.set("scale", v);
        }
        if let Some(v) = self.exposure {
            s.set("exposure", v);
        }
        if let Some(v) = self.gamma {
            s.set("gamma", v);
        }
        if let Some(v) = self.threads {
            s.set("threads", v);
        }
        if fast_scalar_from_env() {
            s.set("scalar", true);
        }
        s
    }
}

/// True when the environment variable `DWEET_FAST_SCALAR` is set (non-empty): the fast and
/// chains models then run without AVX2 lanes (the photon setting `scalar`). The
/// binary reads it; the library never reads the environment.
pub fn fast_scalar_from_env() -> bool {
    std::env::var_os("DWEET_FAST_SCALAR").is_some_and(|v| !v.is_empty())
}

/// `dweet run`.
#[derive(Debug, Clone, ClapArgs)]
pub struct RunArgs {
    /// The dweet to run (see `dweet list`).
    #[arg(default_value = dweet::registry::DEFAULT_DWEET, conflicts_with_all = ["js", "code"])]
    pub name: String,
    /// Quit after this many shown frames.
    #[arg(long, value_name = "N")]
    pub frames: Option<u64>,
    /// Start paused (Right arrow steps, Space resumes).
    #[arg(long)]
    pub paused: bool,
    /// With --js FILE: reload the dweet each time FILE is saved, from frame 0; a syntax error
    /// shows in the title and on stderr and the last good version keeps running.
    #[arg(long, requires = "js")]
    pub watch: bool,
    /// Width of the GIFs G records in the window.
    #[arg(long, value_name = "PX", default_value_t = 640)]
    pub record_width: u32,
    /// When the window closes, print on stdout the rate it kept over the whole run (frames,
    /// seconds, fps, ms in `u`) and the dweet's last status: the real window rate, as a bench.
    #[arg(long)]
    pub report: bool,
    /// Settings for the dweet.
    #[command(flatten)]
    pub dweet: DweetFlags,
    /// JavaScript to run instead of a registered dweet.
    #[command(flatten)]
    pub js: JsFlags,
}

impl RunArgs {
    /// `dweet run NAME` with every flag at its default.
    pub fn default_for(name: &str) -> Self {
        RunArgs {
            name: name.into(),
            frames: None,
            paused: false,
            watch: false,
            record_width: 640,
            report: false,
            dweet: DweetFlags::default(),
            js: JsFlags::default(),
        }
    }
}

/// `dweet list`.
#[derive(Debug, Clone, ClapArgs)]
pub struct ListArgs {
    /// Print a JSON array of {name, description, js} instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `dweet capture`.
#[derive(Debug, Clone, ClapArgs)]
pub struct CaptureArgs {
    /// The dweet to capture (see `dweet list`); not with --js or --code.
    #[arg(required_unless_present_any = ["js", "code"], conflicts_with_all = ["js", "code"])]
    pub name: Option<String>,
    /// Frames to write: numbers and ranges, like 0,90,600 or 0..=120.
    #[arg(long, value_name = "LIST", default_value = "0")]
    pub frames: String,
    /// Directory for NAME-000090.png files (created if missing).
    #[arg(long, value_name = "DIR", default_value = ".")]
    pub out: PathBuf,
    /// Write the canvas bitmap at its own size (as NAME-000090-raw.png) instead of the site's
    /// 1920x1080 view.
    #[arg(long)]
    pub raw: bool,
    /// Name the files of a --js/--code capture NAME-000090.png (default: the file's stem, or
    /// `code`/`stdin`), so they pair with `dweet capture NAME`'s files of the port.
    #[arg(
        long = "name",
        id = "label",
        value_name = "NAME",
        requires = "js_source"
    )]
    pub label: Option<String>,
    /// Settings for the dweet.
    #[command(flatten)]
    pub dweet: DweetFlags,
    /// JavaScript to capture instead of a registered dweet.
    #[command(flatten)]
    pub js: JsFlags,
    /// Pause the dweet after a call longer than MS milliseconds (the site's limit is 4100).
    #[arg(long, value_name = "MS", default_value_t = 4100, value_parser = clap::value_parser!(u64).range(1..=86_400_000))]
    pub frame_limit_ms: u64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capture_flags() {
        let a = Args::try_parse_from([
            "dweet", "capture", "default", "--frames", "0,90", "--out", "d", "--raw",
        ])
        .unwrap();
        let Some(Command::Capture(c)) = a.command else {
            panic!("capture expected")
        };
        assert_eq!(
            (c.frames.as_str(), c.raw, c.out),
            ("0,90", true, PathBuf::from("d"))
        );
        assert!(Args::try_parse_from(["dweet", "capture"]).is_err());
        assert!(Args::try_parse_from(["dweet", "capture", "x", "--bogus"]).is_err());
    }

    #[test]
    fn js_flags() {
        let a = Args::try_parse_from(["dweet", "capture", "--js", "-", "--seed", "7"]).unwrap();
        let Some(Command::Capture(c)) = a.command else {
            panic!("capture expected")
        };
        assert_eq!(c.name, None);
        assert_eq!(c.js.js, Some(PathBuf::from("-")));
        assert_eq!(c.js.seed, Some(7));
        assert!(c.js.given());
        let a = Args::try_parse_from(["dweet", "run", "--code", "x.fillRect(0,0,9,9)"]).unwrap();
        let Some(Command::Run(r)) = a.command else {
            panic!("run expected")
        };
        assert_eq!(r.js.code.as_deref(), Some("x.fillRect(0,0,9,9)"));
        assert!(Args::try_parse_from(["dweet", "capture", "default", "--code", "1"]).is_err());
        assert!(Args::try_parse_from(["dweet", "capture", "--js", "a", "--code", "1"]).is_err());
        assert!(Args::try_parse_from(["dweet", "run", "default", "--js", "a"]).is_err());
    }

    #[test]
    fn run_flags_and_defaults() {
        let a = Args::try_parse_from(["dweet"]).unwrap();
        assert!(a.command.is_none());
        let a = Args::try_parse_from([
            "dweet", "run", "--paused", "--frames", "3", "--model", "cube",
        ])
        .unwrap();
        let Some(Command::Run(r)) = a.command else {
            panic!("run expected")
        };
        assert_eq!(r.name, dweet::registry::DEFAULT_DWEET);
        assert!(r.paused);
        assert_eq!(r.frames, Some(3));
        assert_eq!(r.dweet.settings().get_str("model"), Some("cube"));
        assert!(Args::try_parse_from(["dweet", "run", "--frames", "-1"]).is_err());
    }
}
