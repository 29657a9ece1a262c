//! The real browsers (tests/harness/browser/): every math profile bit for bit against Node 20,
//! headless Chromium and headless Firefox, `hsl()` colours and `drawImage` feedback against Chromium's canvas, and the photon port against `dweets/photon.js` in
//! Chromium. Each test skips with its reason when a browser or playwright-core is missing, and
//! fails instead under `DWEET_REQUIRE_BROWSER=chromium,firefox` (as `.ci/run` sets).

#[path = "../support/browser.rs"]
mod browser;

mod colors;
mod draw_image;
mod math;
mod photon;
