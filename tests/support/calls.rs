//! A script of 2D-context calls with arbitrary numbers, for the property test
//! (`tests/canvas/context_props.rs`) and the fuzz target (`tests/fuzz/`): every call a dweet can make,
//! with any f64 arguments, NaN and infinities included.

#![allow(dead_code)]

use dweet::Context;

/// One context call.
#[derive(Debug, Clone)]
pub enum Call {
    FillRect(f64, f64, f64, f64),
    ClearRect(f64, f64, f64, f64),
    StrokeRect(f64, f64, f64, f64),
    BeginPath,
    MoveTo(f64, f64),
    LineTo(f64, f64),
    ClosePath,
    Rect(f64, f64, f64, f64),
    Arc(f64, f64, f64, f64, f64, bool),
    Ellipse(f64, f64, f64, f64, f64, f64, f64, bool),
    Fill(bool),
    Stroke,
    Save,
    Restore,
    Translate(f64, f64),
    Rotate(f64),
    Scale(f64, f64),
    Transform([f64; 6]),
    SetTransform([f64; 6]),
    ResetTransform,
    GlobalAlpha(f64),
    Composite(u8),
    LineWidth(f64),
    LineCap(u8),
    LineJoin(u8),
    MiterLimit(f64),
    FillR(f64, f64, f64, f64),
    StrokeCss(u8),
    DrawImage(f64, f64),
    DrawImageScaled(f64, f64, f64, f64),
    DrawImageSub([f64; 8]),
    Smoothing(bool),
    ImageRoundTrip(f64, f64, f64, f64, f64, f64),
    CanvasWidth(f64),
    CanvasHeight(f64),
    Style(u8),
}

const CSS: &[&str] = &[
    "red",
    "#0f08",
    "rgba(10,20,30,.5)",
    "hsl(120,50%,50%)",
    "hsla(0,100%,50%,NaN)",
    "rgb(1e9,-1e9,0)",
    "nonsense",
    "",
    "#12345",
    "transparent",
];
const STYLES: &[&str] = &[
    "filter:invert(1",
    "background:#ff0",
    "filter:hue-rotate(1e308deg) contrast(1e9)",
    "filter:blur(",
    "",
];
const CAPS: &[&str] = &["butt", "round", "square", "bogus"];
const JOINS: &[&str] = &["miter", "round", "bevel", ""];

impl Call {
    /// Makes the call on `x`.
    pub fn apply(&self, x: &mut Context) {
        use Call::*;
        match *self {
            FillRect(a, b, c, d) => x.fill_rect(a, b, c, d),
            ClearRect(a, b, c, d) => x.clear_rect(a, b, c, d),
            StrokeRect(a, b, c, d) => x.stroke_rect(a, b, c, d),
            BeginPath => x.begin_path(),
            MoveTo(a, b) => x.move_to(a, b),
            LineTo(a, b) => x.line_to(a, b),
            ClosePath => x.close_path(),
            Rect(a, b, c, d) => x.rect(a, b, c, d),
            Arc(a, b, r, s, e, ccw) => x.arc(a, b, r, s, e, ccw),
            Ellipse(a, b, rx, ry, rot, s, e, ccw) => x.ellipse(a, b, rx, ry, rot, s, e, ccw),
            Fill(evenodd) => {
                if evenodd {
                    x.fill_with(dweet::FillRule::EvenOdd)
                } else {
                    x.fill()
                }
            }
            Stroke => x.stroke(),
            Save => x.save(),
            Restore => x.restore(),
            Translate(a, b) => x.translate(a, b),
            Rotate(a) => x.rotate(a),
            Scale(a, b) => x.scale(a, b),
            Transform(m) => x.transform(m[0], m[1], m[2], m[3], m[4], m[5]),
            SetTransform(m) => x.set_transform(m[0], m[1], m[2], m[3], m[4], m[5]),
            ResetTransform => x.reset_transform(),
            GlobalAlpha(a) => x.set_global_alpha(a),
            Composite(i) => {
                let ops = dweet::CompositeOp::ALL;
                x.set_global_composite_operation(ops[i as usize % ops.len()].1)
            }
            LineWidth(w) => x.set_line_width(w),
            LineCap(i) => x.set_line_cap(CAPS[i as usize % CAPS.len()]),
            LineJoin(i) => x.set_line_join(JOINS[i as usize % JOINS.len()]),
            MiterLimit(m) => x.set_miter_limit(m),
            FillR(r, g, b, a) => x.set_fill_style(dweet::R(r, g, b, a)),
            StrokeCss(i) => x.set_stroke_style(CSS[i as usize % CSS.len()]),
            DrawImage(a, b) => x.draw_image(a, b),
            DrawImageScaled(a, b, c, d) => x.draw_image_scaled(a, b, c, d),
            DrawImageSub(m) => x.draw_image_sub(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7]),
            Smoothing(on) => x.set_image_smoothing_enabled(on),
            ImageRoundTrip(sx, sy, sw, sh, dx, dy) => {
                // Bounded so a huge request cannot allocate gigabytes in a test.
                if sw.abs() * sh.abs() <= 65536.0 {
                    if let Some(img) = x.get_image_data(sx, sy, sw, sh) {
                        x.put_image_data(&img, dx, dy);
                    }
                }
            }
            CanvasWidth(v) => x.set_canvas_width(bounded_side(v)),
            CanvasHeight(v) => x.set_canvas_height(bounded_side(v)),
            Style(i) => x.set_style(STYLES[i as usize % STYLES.len()]),
        }
    }
}

/// Canvas sides stay small in tests (a real 32767-wide canvas is legal but slow to fill);
/// NaN, infinities and negatives still go through the HTML conversion.
fn bounded_side(v: f64) -> f64 {
    if v.is_finite() && v.abs() > 200.0 {
        v % 200.0
    } else {
        v
    }
}

/// Reads a call script from raw bytes (the fuzz target's input).
pub fn decode(data: &[u8]) -> Vec<Call> {
    let mut r = Reader { data, pos: 0 };
    let mut calls = Vec::new();
    while r.pos < r.data.len() && calls.len() < 256 {
        let tag = r.byte();
        let c = match tag % 36 {
            0 => Call::FillRect(r.f(), r.f(), r.f(), r.f()),
            1 => Call::ClearRect(r.f(), r.f(), r.f(), r.f()),
            2 => Call::StrokeRect(r.f(), r.f(), r.f(), r.f()),
            3 => Call::BeginPath,
            4 => Call::MoveTo(r.f(), r.f()),
            5 => Call::LineTo(r.f(), r.f()),
            6 => Call::ClosePath,
            7 => Call::Rect(r.f(), r.f(), r.f(), r.f()),
            8 => Call::Arc(r.f(), r.f(), r.f(), r.f(), r.f(), r.byte() & 1 == 1),
            9 => Call::Ellipse(
                r.f(),
                r.f(),
                r.f(),
                r.f(),
                r.f(),
                r.f(),
                r.f(),
                r.byte() & 1 == 1,
            ),
            10 => Call::Fill(r.byte() & 1 == 1),
            11 => Call::Stroke,
            12 => Call::Save,
            13 => Call::Restore,
            14 => Call::Translate(r.f(), r.f()),
            15 => Call::Rotate(r.f()),
            16 => Call::Scale(r.f(), r.f()),
            17 => Call::Transform([r.f(), r.f(), r.f(), r.f(), r.f(), r.f()]),
            18 => Call::SetTransform([r.f(), r.f(), r.f(), r.f(), r.f(), r.f()]),
            19 => Call::ResetTransform,
            20 => Call::GlobalAlpha(r.f()),
            21 => Call::Composite(r.byte()),
            22 => Call::LineWidth(r.f()),
            23 => Call::LineCap(r.byte()),
            24 => Call::LineJoin(r.byte()),
            25 => Call::MiterLimit(r.f()),
            26 => Call::FillR(r.f(), r.f(), r.f(), r.f()),
            27 => Call::StrokeCss(r.byte()),
            28 => Call::DrawImage(r.f(), r.f()),
            29 => Call::DrawImageScaled(r.f(), r.f(), r.f(), r.f()),
            30 => Call::DrawImageSub([r.f(), r.f(), r.f(), r.f(), r.f(), r.f(), r.f(), r.f()]),
            31 => Call::Smoothing(r.byte() & 1 == 1),
            32 => Call::ImageRoundTrip(r.f(), r.f(), r.f(), r.f(), r.f(), r.f()),
            33 => Call::CanvasWidth(r.f()),
            34 => Call::CanvasHeight(r.f()),
            _ => Call::Style(r.byte()),
        };
        calls.push(c);
    }
    calls
}

struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    fn byte(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    /// One number: a special value, a small coordinate, or raw f64 bits.
    fn f(&mut self) -> f64 {
        let k = self.byte();
        match k % 8 {
            0 => [
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                0.0,
                -0.0,
                1e30,
                -1e30,
                1e-30,
            ][self.byte() as usize % 8],
            1 | 2 | 3 | 4 => (self.byte() as f64 - 64.0) + self.byte() as f64 / 256.0,
            _ => {
                let mut b = [0u8; 8];
                for v in &mut b {
                    *v = self.byte();
                }
                f64::from_le_bytes(b)
            }
        }
    }
}

/// Runs a script on a fresh 64x48 canvas and returns it.
pub fn run(calls: &[Call]) -> Context {
    let mut x = Context::with_size(64, 48);
    for c in calls {
        c.apply(&mut x);
    }
    x
}

/// Panics unless every pixel is valid premultiplied RGBA (each channel at most alpha) and the
/// bitmap matches the canvas size.
pub fn assert_valid(x: &Context) {
    match x.pixmap() {
        Some(p) => {
            assert_eq!(
                (p.width(), p.height()),
                (x.canvas_width(), x.canvas_height())
            );
            for (i, px) in p.pixels().iter().enumerate() {
                let a = px.alpha();
                assert!(
                    px.red() <= a && px.green() <= a && px.blue() <= a,
                    "pixel {i} is not premultiplied: {px:?}"
                );
            }
        }
        None => assert!(
            x.canvas_width() == 0 || x.canvas_height() == 0,
            "a small canvas lost its bitmap"
        ),
    }
}
