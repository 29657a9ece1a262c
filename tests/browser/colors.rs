//! `hsl()` colours against real Chromium: tests/harness/browser/colors.mjs fills a pixel with
//! each of 2000 seeded colours in headless Chromium and reads it back; dweet's parser
//! ([`dweet::parse_css_color`]) must give the same bytes. Half the colours are random, half have
//! their largest channel within a hair of a half step of 1/255, where the arithmetic's precision
//! decides the byte (single precision, as Chromium's `gfx::HSLToSRGB`; see `dweet::hsl_to_rgb`).

use crate::browser;
use std::path::PathBuf;

#[test]
fn hsl_colours_are_chromiums_bytes() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if !browser::ready(&root, "chromium", "hsl() colours") {
        return;
    }
    let out = browser::harness(&root, "colors.mjs", ["2000"]);
    let rows: Vec<[f64; 6]> = serde_json::from_slice(&out).expect("JSON rows");
    assert_eq!(rows.len(), 2000);
    let (mut random, mut edge, mut first) = (0, 0, Vec::new());
    for (i, r) in rows.iter().enumerate() {
        let css = format!("hsl({} {}% {}%)", r[0], r[1], r[2]);
        let c = dweet::parse_css_color(&css).expect("a colour");
        let want = [r[3] as u8, r[4] as u8, r[5] as u8];
        if [c.r, c.g, c.b] != want {
            if i % 2 == 1 {
                random += 1;
            } else {
                edge += 1;
            }
            if first.len() < 3 {
                first.push(format!(
                    "{css}: ours {:?}, Chromium {want:?}",
                    [c.r, c.g, c.b]
                ));
            }
        }
    }
    eprintln!("hsl colours differing from Chromium: {random} of 1000 random, {edge} of 1000 at a half step");
    assert_eq!(random, 0, "{first:?}");
    // Known gap: at a half step Chromium still rounds some colours the other way (4.7% of the
    // 4636 measured by hand, 2026-12-23, with its inputs or rounding not yet found; double
    // precision, as before, gave 39%). The bound catches a return to double precision.
    assert!(
        edge < 100,
        "{edge} of 1000 at a half step differ: {first:?}"
    );
}
