//! The photon dweet's settings: [`Config`], read and checked from a [`Settings`] bag. Errors
//! are [`SettingError`]s naming the setting (`scale must be 1 to 15 ...`); the command line
//! adds its flag's dashes.

use super::models::ModelKind;
use super::scene;
use super::tone::Tone;
use crate::settings::Settings;
use anyhow::Result;

/// Photons per `u(t)` call in headless runs: 8320, one per pixel, as the dweet traces them.
pub const DEFAULT_PHOTONS: u64 = 8320;
/// The largest `photons` setting.
pub const MAX_PHOTONS: u64 = 100_000_000;

/// A setting with a value the photon dweet cannot use: which setting, and why. Its text
/// starts with the setting's name (`scale must be 1 to 15 ...`); a command line shows it with
/// its flag (`--scale must be ...`, [`SettingError::with_flag`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SettingError {
    /// The setting's name (`scale`, `model`, ...).
    pub setting: &'static str,
    /// What is wrong, after the name: `must be 1 to 15 ..., not 0`.
    pub problem: String,
}

impl SettingError {
    /// The error for `setting`, as an [`anyhow::Error`].
    pub fn new(setting: &'static str, problem: impl Into<String>) -> anyhow::Error {
        anyhow::Error::new(SettingError {
            setting,
            problem: problem.into(),
        })
    }

    /// The message with the setting spelled as a flag: `--scale must be ...`.
    pub fn with_flag(&self) -> String {
        format!("--{} {}", self.setting, self.problem)
    }
}

impl std::fmt::Display for SettingError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} {}", self.setting, self.problem)
    }
}

impl std::error::Error for SettingError {}

/// The settings a live window gives the photon dweet unless told otherwise: the `chains`
/// model (the dweet's own look, on every core) at the scale of the window (`auto`). Headless
/// runs keep [`Config::default`], the JavaScript-exact replay at scale 1.
pub const LIVE_DEFAULTS: [(&str, &str); 2] = [("model", "chains"), ("scale", "auto")];

/// The least scale whose canvas (128 pixels per unit of scale) is at least `width` pixels
/// wide, from 1 to 15.
pub fn scale_for_width(width: u32) -> u32 {
    width
        .div_ceil(scene::DWEET_WIDTH)
        .clamp(1, scene::MAX_SCALE)
}

/// Which map keeps the photon counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MapChoice {
    /// The cells the camera reads only ([`super::visible::VisibleMap`]), for every model but
    /// the JavaScript-exact replay, which keeps every cell.
    #[default]
    Auto,
    /// Every cell ([`super::map::DenseGrid`], or a hash map past its limit): for `brdf`,
    /// verify and tests that read cells no pixel shows.
    Full,
}

/// The photon dweet's settings, read once from [`Settings`].
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// `model`. Default: replay.
    pub model: ModelKind,
    /// `photons`, per `u(t)` call. Default: [`DEFAULT_PHOTONS`].
    pub photons: u64,
    /// `scale`, cells per unit. Default: 1.
    pub scale: u32,
    /// `scale=auto`: the scale follows the width the canvas is shown at in a live window
    /// ([`crate::Dweet::set_view_width`]: the least scale whose canvas is at least that wide,
    /// at most 15); headless, and until a window says its width, 15 (the site's 1920-wide
    /// canvas). Default: false.
    pub auto_scale: bool,
    /// `exposure` and `gamma`. Default: 1 and 2.
    pub tone: Tone,
    /// `threads` for the parallel models' tracing; 0 = all cores. Default: 0. (The pixel pass
    /// runs on the global pool, beside the display pass.)
    pub threads: usize,
    /// `rattles` (setting only): consecutive landings before absorption. Default: 1.
    pub rattles: u32,
    /// `seed` (setting only) of the per-photon PRNG of the cube, ideal and fast models.
    /// Default: 0.
    pub seed: u64,
    /// `map`: `auto` or `full`. Default: auto.
    pub map: MapChoice,
    /// `scalar` (set by the host, e.g. from `DWEET_FAST_SCALAR`): the fast model runs photon
    /// by photon and the chains model a leg at a time, instead of in AVX2 lanes (the same
    /// pixels). Default: false.
    pub scalar: bool,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            model: ModelKind::Replay,
            photons: DEFAULT_PHOTONS,
            scale: 1,
            auto_scale: false,
            tone: Tone::default(),
            threads: 0,
            rattles: 1,
            seed: 0,
            map: MapChoice::Auto,
            scalar: false,
        }
    }
}

/// `key` parsed as `T`, with a [`SettingError`] when it does not parse.
fn get<T: std::str::FromStr>(s: &Settings, key: &'static str) -> Result<Option<T>> {
    match s.get_str(key) {
        None => Ok(None),
        Some(v) => v
            .parse::<T>()
            .map(Some)
            .map_err(|_| SettingError::new(key, format!("got an invalid value {v:?}"))),
    }
}

impl Config {
    /// Reads and checks the settings; every error is a [`SettingError`] naming its setting.
    pub fn from_settings(s: &Settings) -> Result<Config> {
        let d = Config::default();
        let model = match s.get_str("model") {
            Some(m) => ModelKind::from_name(m).ok_or_else(|| {
                SettingError::new(
                    "model",
                    format!("must be one of {}, not {m:?}", ModelKind::names()),
                )
            })?,
            None => d.model,
        };
        let photons = get::<u64>(s, "photons")?.unwrap_or(d.photons);
        if photons > MAX_PHOTONS {
            return Err(SettingError::new(
                "photons",
                format!("{photons} is over the limit of {MAX_PHOTONS} per frame"),
            ));
        }
        let auto_scale = s.get_str("scale") == Some("auto");
        let scale = if auto_scale {
            scene::MAX_SCALE
        } else {
            get::<u32>(s, "scale")?.unwrap_or(d.scale)
        };
        if !(1..=scene::MAX_SCALE).contains(&scale) {
            return Err(SettingError::new(
                "scale",
                format!(
                    "must be 1 to {} (cells per unit; 15 gives a 1920-pixel-wide image) or auto, not {scale}",
                    scene::MAX_SCALE
                ),
            ));
        }
        let exposure = get(s, "exposure")?.unwrap_or(d.tone.exposure);
        let gamma = get(s, "gamma")?.unwrap_or(d.tone.gamma);
        if !(exposure.is_finite() && exposure > 0.0) {
            return Err(SettingError::new(
                "exposure",
                format!("must be a positive number, not {exposure}"),
            ));
        }
        if !(gamma.is_finite() && gamma > 0.0) {
            return Err(SettingError::new(
                "gamma",
                format!("must be a positive number, not {gamma}"),
            ));
        }
        let rattles = get::<u32>(s, "rattles")?.unwrap_or(d.rattles);
        if rattles > 1000 {
            return Err(SettingError::new(
                "rattles",
                format!("must be at most 1000, not {rattles}"),
            ));
        }
        let map = match s.get_str("map") {
            None | Some("auto") => MapChoice::Auto,
            Some("full") => MapChoice::Full,
            Some(m) => {
                return Err(SettingError::new(
                    "map",
                    format!("must be auto or full, not {m:?}"),
                ))
            }
        };
        Ok(Config {
            model,
            photons,
            scale,
            auto_scale,
            tone: Tone { exposure, gamma },
            threads: get(s, "threads")?.unwrap_or(d.threads),
            rattles,
            seed: get(s, "seed")?.unwrap_or(d.seed),
            map,
            scalar: get(s, "scalar")?.unwrap_or(d.scalar),
        })
    }

    /// True when a headless frame is the JavaScript's, operation by operation.
    pub fn is_js_exact(&self) -> bool {
        self.model == ModelKind::Replay
            && self.scale == 1
            && self.photons == DEFAULT_PHOTONS
            && self.tone == Tone::default()
            && self.rattles == 1
    }

    /// True when the map keeps every cell: asked for, or the JavaScript-exact replay (whose
    /// map is checked against the JavaScript's `u` cell for cell).
    pub fn full_map(&self) -> bool {
        self.map == MapChoice::Full || self.is_js_exact()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_are_checked() {
        let c = Config::from_settings(&Settings::new()).unwrap();
        assert!(c.is_js_exact() && c.full_map());
        let s = Settings::new()
            .with("model", "cube")
            .with("photons", 5)
            .with("scale", 2);
        let c = Config::from_settings(&s).unwrap();
        assert_eq!((c.model, c.photons, c.scale), (ModelKind::Cube, 5, 2));
        assert!(!c.full_map());
        let c = Config::from_settings(&s.clone().with("map", "full")).unwrap();
        assert!(c.full_map());
        let c = Config::from_settings(&Settings::new().with("model", "dweet")).unwrap();
        assert_eq!(c.model, ModelKind::Replay, "the old name still works");
        let c = Config::from_settings(&Settings::new().with("scale", "auto")).unwrap();
        assert_eq!((c.scale, c.auto_scale), (15, true));
        assert_eq!(
            [1, 128, 129, 960, 1920, 3840].map(scale_for_width),
            [1, 1, 2, 8, 15, 15]
        );
        for (k, v, needle) in [
            ("model", "nope", "model must be one of replay, chains"),
            ("scale", "0", "scale must be 1 to 15"),
            ("scale", "16", "scale must be 1 to 15"),
            ("exposure", "-1", "exposure must be"),
            ("gamma", "0", "gamma must be"),
            ("photons", "x", "photons got an invalid value"),
            ("photons", "1000000000", "photons 1000000000 is over"),
            ("map", "half", "map must be auto or full"),
        ] {
            let e = Config::from_settings(&Settings::new().with(k, v)).unwrap_err();
            let msg = e.to_string();
            assert!(msg.starts_with(needle), "{k}={v}: {msg}");
            assert!(!msg.contains("--"), "the library names no flag: {msg}");
            let se = e.downcast_ref::<SettingError>().expect("a SettingError");
            assert_eq!(se.setting, k);
            assert!(se.with_flag().starts_with(&format!("--{needle}")));
        }
    }
}
