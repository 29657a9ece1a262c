//! `drawImage` of the canvas onto itself against real Chromium, pixel for pixel: a 64x64
//! pattern scaled up, down and under `globalAlpha`, once and fed back ten times, in headless
//! Chromium (tests/harness/browser/draw_image.mjs) and in our engine. These are the calls of
//! the corpus's feedback dweets, which Skia draws with its legacy bitmap shader (four-bit
//! weights, truncation: src/canvas/legacy_image.rs); an exact bilinear sample differs in most
//! pixels and drifts further with each frame of feedback.

use crate::browser;
use dweet::js::{JsDweet, JsOptions};
use dweet::{Context, Dweet};
use std::path::PathBuf;

const PATTERN: &str = "for(var i=0;i<64;i++)for(var j=0;j<64;j++){x.fillStyle='rgb('+(i*4)+','+(j*4)+','+((i*j)%256)+')';x.fillRect(i,j,1,1)}";

#[test]
fn draw_image_feedback_is_chromiums_pixels() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    if !browser::ready(&root, "chromium", "drawImage feedback") {
        return;
    }
    let cases: Vec<String> = [
        "x.drawImage(c,-5,5,70,69)",
        "x.globalAlpha=.7;x.drawImage(c,-2.3,-2.7,68.2,69.9)",
        "x.drawImage(c,3,2,32,27)",
        "for(var k=0;k<10;k++)x.drawImage(c,-1,1,66,65.5)",
        "x.translate(4,3);x.scale(1.5,.75);for(var k=0;k<10;k++)x.drawImage(c,-1.5,2,60,61)",
    ]
    .iter()
    .map(|s| format!("{PATTERN};{s}"))
    .collect();
    let out = browser::harness(&root, "draw_image.mjs", &cases);
    let chromium: Vec<Vec<u8>> = serde_json::from_slice(&out).expect("JSON pixels");
    assert_eq!(chromium.len(), cases.len());
    let mut bad = Vec::new();
    for (code, want) in cases.iter().zip(&chromium) {
        let mut d = JsDweet::new(&format!("c.width=c.height=64;{code}"), JsOptions::default())
            .expect("engine");
        let mut x = Context::new();
        d.frame(0.0, &mut x);
        assert_eq!(d.last_error(), None, "{code}");
        let p = x.pixmap().expect("a canvas");
        assert_eq!((p.width(), p.height()), (64, 64));
        // Ours is premultiplied; every pixel here is opaque, so its bytes are straight RGBA.
        let ours = p.data();
        let n = ours
            .chunks_exact(4)
            .zip(want.chunks_exact(4))
            .filter(|(a, b)| a != b)
            .count();
        if n > 0 {
            bad.push(format!("{n} of 4096 pixels differ: {code}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}
