//! Runs the canvas text cases of `tests/harness/skia/text/cases.json` on the Rust [`Context`], for the
//! Skia comparison (`tests/harness/skia/text.mjs` runs the same calls in `@napi-rs/canvas`).
//!
//! `cargo run --example text_calls -- CASES.json OUTDIR` writes `OUTDIR/NAME.png` (the raw
//! bitmap, straight RGBA) per case and prints, as JSON, every `measure` call's metrics.

use anyhow::{bail, Context as _, Result};
use dweet::Context;
use serde_json::{json, Value};

fn num(v: &Value) -> Result<f64> {
    v.as_f64().with_context(|| format!("{v} is not a number"))
}

fn text(v: &Value) -> Result<&str> {
    v.as_str().with_context(|| format!("{v} is not a string"))
}

/// Runs one call on the context; `measure` appends to `out`.
fn call(x: &mut Context, c: &[Value], out: &mut Vec<Value>) -> Result<()> {
    let (name, a) = c.split_first().context("an empty call")?;
    let max_width = |k: usize| a.get(k).map(num).transpose();
    match text(name)? {
        "font" => x.set_font(text(&a[0])?),
        "textAlign" => x.set_text_align(text(&a[0])?),
        "textBaseline" => x.set_text_baseline(text(&a[0])?),
        "fillStyle" => x.set_fill_style(text(&a[0])?),
        "strokeStyle" => x.set_stroke_style(text(&a[0])?),
        "lineWidth" => x.set_line_width(num(&a[0])?),
        "globalAlpha" => x.set_global_alpha(num(&a[0])?),
        "fillText" => x.fill_text(text(&a[0])?, num(&a[1])?, num(&a[2])?, max_width(3)?),
        "strokeText" => x.stroke_text(text(&a[0])?, num(&a[1])?, num(&a[2])?, max_width(3)?),
        "fillRect" => x.fill_rect(num(&a[0])?, num(&a[1])?, num(&a[2])?, num(&a[3])?),
        "translate" => x.translate(num(&a[0])?, num(&a[1])?),
        "rotate" => x.rotate(num(&a[0])?),
        "scale" => x.scale(num(&a[0])?, num(&a[1])?),
        "save" => x.save(),
        "restore" => x.restore(),
        "measure" => {
            let s = text(&a[0])?;
            let m = x.measure_text(s);
            out.push(json!({
                "font": x.font(), "text": s,
                "width": m.width,
                "actualBoundingBoxLeft": m.actual_bounding_box_left,
                "actualBoundingBoxRight": m.actual_bounding_box_right,
                "actualBoundingBoxAscent": m.actual_bounding_box_ascent,
                "actualBoundingBoxDescent": m.actual_bounding_box_descent,
                "fontBoundingBoxAscent": m.font_bounding_box_ascent,
                "fontBoundingBoxDescent": m.font_bounding_box_descent,
            }));
        }
        other => bail!("unknown call {other}"),
    }
    Ok(())
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [cases, out] = args.as_slice() else {
        bail!("usage: text_calls CASES.json OUTDIR");
    };
    let spec: Value = serde_json::from_str(&std::fs::read_to_string(cases)?)?;
    std::fs::create_dir_all(out)?;
    let mut report = Vec::new();
    for case in spec["cases"].as_array().context("no cases")? {
        let name = text(&case["name"])?;
        let (w, h) = (num(&case["width"])? as u32, num(&case["height"])? as u32);
        let mut x = Context::with_size(w, h);
        let mut measures = Vec::new();
        for c in case["calls"].as_array().context("no calls")? {
            let c = c.as_array().context("a call is a list")?;
            call(&mut x, c, &mut measures).with_context(|| format!("case {name}"))?;
        }
        let png = dweet::frame_png(&x, true)?;
        std::fs::write(format!("{out}/{name}.png"), png)?;
        report.push(json!({ "name": name, "measures": measures }));
    }
    println!("{}", serde_json::to_string(&report)?);
    Ok(())
}
