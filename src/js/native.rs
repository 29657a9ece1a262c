//! The native table `N`: one Rust function per canvas operation, called by the JavaScript
//! bindings (context.js) after they have converted the arguments as WebIDL does. So every
//! argument here is already a number, a string or a boolean, and each function is a direct
//! call of the [`Context`](crate::Context) method of the same name.

use super::host::HostRef;
use super::profile::CallClass;
use crate::canvas::{FillRule, ImageData, LineCap, LineJoin, Path2D};
use crate::color::Color;
use rquickjs::function::Rest;
use rquickjs::{Ctx, Function, Object, Result, TypedArray, U8Clamped};

/// Builds the native table for `host`, with `math`'s functions for `Math`.
pub fn table<'js>(
    ctx: &Ctx<'js>,
    host: &HostRef,
    math: crate::jsmath::MathProfile,
) -> Result<Object<'js>> {
    let n = Object::new(ctx.clone())?;
    let probe = host.borrow().probe.clone();
    // Each native: the canvas borrowed for the call, and, when profiling, the call counted and
    // its time inside the canvas method added up (super::profile).
    macro_rules! f {
        ($name:literal, |$x:ident $(, $a:ident : $t:ty)*| $body:expr) => {{
            let h = host.clone();
            let p = probe.clone();
            let class = CallClass::of($name);
            n.set(
                $name,
                Function::new(ctx.clone(), move |$($a: $t),*| {
                    let started = p.start();
                    let r = {
                        let mut guard = h.borrow_mut();
                        let $x = &mut guard.x;
                        $body
                    };
                    p.end(class, started);
                    r
                })?,
            )?;
        }};
    }
    // The hot context methods as native functions the prototype holds directly (fast.rs).
    super::fast::install(ctx, &n, host, &probe)?;
    f!("fillRect", |x, a: f64, b: f64, w: f64, hh: f64| x
        .fill_rect(a, b, w, hh));
    f!("clearRect", |x, a: f64, b: f64, w: f64, hh: f64| x
        .clear_rect(a, b, w, hh));
    f!("strokeRect", |x, a: f64, b: f64, w: f64, hh: f64| x
        .stroke_rect(a, b, w, hh));
    f!("beginPath", |x| x.begin_path());
    f!("closePath", |x| x.close_path());
    f!("moveTo", |x, a: f64, b: f64| x.move_to(a, b));
    f!("lineTo", |x, a: f64, b: f64| x.line_to(a, b));
    f!("rect", |x, a: f64, b: f64, w: f64, hh: f64| x
        .rect(a, b, w, hh));
    f!("arc", |x,
               a: f64,
               b: f64,
               r: f64,
               a0: f64,
               a1: f64,
               ccw: bool| x.arc(a, b, r, a0, a1, ccw));
    // Eight arguments: passed as a list (the last is the anticlockwise flag, 0 or 1).
    f!(
        "ellipse",
        |x, v: Rest<f64>| if let [a, b, rx, ry, rot, a0, a1, ccw] = v.0[..] {
            x.ellipse(a, b, rx, ry, rot, a0, a1, ccw != 0.0)
        }
    );
    f!("fill", |x, rule: String| x.fill_with(
        if rule == "evenodd" {
            FillRule::EvenOdd
        } else {
            FillRule::NonZero
        }
    ));
    f!("stroke", |x| x.stroke());
    // Paths (src/canvas/{path2d,curves,clip}.rs): a Path2D arrives as its flat op list.
    f!("pathOps", |x, ops: Vec<f64>| x.apply_path_ops(&ops));
    f!("svgOps", |_x, s: String| crate::canvas::svg_path::ops(&s));
    f!("fillPath", |x, ops: Vec<f64>, rule: String| x.fill_path2d(
        &Path2D::from_ops(&ops),
        FillRule::from_name(&rule)
    ));
    f!("strokePath", |x, ops: Vec<f64>| x
        .stroke_path2d(&Path2D::from_ops(&ops)));
    f!("clip", |x, rule: String| x
        .clip_with(FillRule::from_name(&rule)));
    f!("clipPath", |x, ops: Vec<f64>, rule: String| x.clip_path2d(
        &Path2D::from_ops(&ops),
        FillRule::from_name(&rule)
    ));
    f!("isPointInPath", |x, a: f64, b: f64, rule: String| x
        .is_point_in_path(a, b, FillRule::from_name(&rule)));
    f!("isPointInPath2d", |x,
                           ops: Vec<f64>,
                           a: f64,
                           b: f64,
                           rule: String| {
        x.is_point_in_path2d(&Path2D::from_ops(&ops), a, b, FillRule::from_name(&rule))
    });
    f!("setLineDash", |x, v: Vec<f64>| x.set_line_dash(&v));
    f!("getLineDash", |x| x.line_dash().to_vec());
    f!("setLineDashOffset", |x, v: f64| x.set_line_dash_offset(v));
    f!("save", |x| x.save());
    f!("restore", |x| x.restore());
    f!("translate", |x, a: f64, b: f64| x.translate(a, b));
    f!("scale", |x, a: f64, b: f64| x.scale(a, b));
    f!("rotate", |x, a: f64| x.rotate(a));
    f!("transform", |x,
                     a: f64,
                     b: f64,
                     c: f64,
                     d: f64,
                     e: f64,
                     g: f64| x
        .transform(a, b, c, d, e, g));
    f!("setTransform", |x,
                        a: f64,
                        b: f64,
                        c: f64,
                        d: f64,
                        e: f64,
                        g: f64| x
        .set_transform(a, b, c, d, e, g));
    f!("resetTransform", |x| x.reset_transform());
    f!("drawImage3", |x, a: f64, b: f64| x.draw_image(a, b));
    f!("drawImage5", |x, a: f64, b: f64, w: f64, hh: f64| x
        .draw_image_scaled(a, b, w, hh));
    f!(
        "drawImage9",
        |x, v: Rest<f64>| if let [sx, sy, sw, sh, dx, dy, dw, dh] = v.0[..] {
            x.draw_image_sub(sx, sy, sw, sh, dx, dy, dw, dh)
        }
    );
    // A style string is parsed once and kept with its colour: dweets assign the same few
    // strings over and over (`R(...)` and `hsl(...)` in loops). Parsing is pure, so the cached
    // colour is the one parsing would give.
    {
        let cache = std::rc::Rc::new(std::cell::RefCell::new(StyleCache::default()));
        let c2 = cache.clone();
        f!(
            "setFillStyle",
            |x, v: String| if let Some(c) = cache.borrow_mut().parse(v) {
                x.set_fill_style(c)
            }
        );
        let cache = c2;
        f!(
            "setStrokeStyle",
            |x, v: String| if let Some(c) = cache.borrow_mut().parse(v) {
                x.set_stroke_style(c)
            }
        );
    }
    f!("setGlobalAlpha", |x, v: f64| x.set_global_alpha(v));
    f!("setComposite", |x, v: String| x
        .set_global_composite_operation(&v));
    f!("setLineWidth", |x, v: f64| x.set_line_width(v));
    f!("setLineCap", |x, v: String| x.set_line_cap(&v));
    f!("setLineJoin", |x, v: String| x.set_line_join(&v));
    f!("setMiterLimit", |x, v: f64| x.set_miter_limit(v));
    f!("setSmoothing", |x, v: bool| x
        .set_image_smoothing_enabled(v));
    // Shadows and filter (src/canvas/shadow.rs, filter.rs).
    f!("setShadowColor", |x, v: String| x
        .set_shadow_color(v.as_str()));
    f!("setShadowBlur", |x, v: f64| x.set_shadow_blur(v));
    f!("setShadowOffsetX", |x, v: f64| x.set_shadow_offset_x(v));
    f!("setShadowOffsetY", |x, v: f64| x.set_shadow_offset_y(v));
    f!("setFilter", |x, v: String| x.set_filter(&v));
    f!("getNum", |x, name: String| {
        let s = x.state();
        match name.as_str() {
            "globalAlpha" => s.global_alpha,
            "lineWidth" => s.line_width,
            "miterLimit" => s.miter_limit,
            "lineDashOffset" => s.line_dash_offset,
            "imageSmoothingEnabled" => s.image_smoothing as u8 as f64,
            "shadowBlur" => s.shadow.blur,
            "shadowOffsetX" => s.shadow.offset_x,
            "shadowOffsetY" => s.shadow.offset_y,
            _ => f64::NAN,
        }
    });
    f!("getStr", |x, name: String| {
        let s = x.state();
        match name.as_str() {
            "fillStyle" => css_of(s.fill.color()),
            "strokeStyle" => css_of(s.stroke.color()),
            "globalCompositeOperation" => s.composite.name().to_string(),
            "shadowColor" => css_of(s.shadow.color),
            "filter" => s.filter.as_str().to_string(),
            "font" => x.font(),
            "textAlign" => x.text_align().to_string(),
            "textBaseline" => x.text_baseline().to_string(),
            "lineCap" => match s.line_cap {
                LineCap::Butt => "butt",
                LineCap::Round => "round",
                LineCap::Square => "square",
            }
            .to_string(),
            "lineJoin" => match s.line_join {
                LineJoin::Miter => "miter",
                LineJoin::Round => "round",
                LineJoin::Bevel => "bevel",
            }
            .to_string(),
            _ => String::new(),
        }
    });
    // Text (src/canvas/text.rs). maxWidth arrives as NaN when it was not given.
    f!("setFont", |x, v: String| x.set_font(&v));
    f!("setTextAlign", |x, v: String| x.set_text_align(&v));
    f!("setTextBaseline", |x, v: String| x.set_text_baseline(&v));
    f!("fillText", |x, s: String, a: f64, b: f64, m: f64| x
        .fill_text(&s, a, b, (!m.is_nan()).then_some(m)));
    f!("strokeText", |x, s: String, a: f64, b: f64, m: f64| x
        .stroke_text(&s, a, b, (!m.is_nan()).then_some(m)));
    f!("measureText", |x, s: String| {
        let m = x.measure_text(&s);
        vec![
            m.width,
            m.actual_bounding_box_left,
            m.actual_bounding_box_right,
            m.actual_bounding_box_ascent,
            m.actual_bounding_box_descent,
            m.font_bounding_box_ascent,
            m.font_bounding_box_descent,
        ]
    });
    // The profile's Math (src/jsmath/profile.rs), so `S`, `C`, `T` and `Math.*` give that
    // browser's bits, not the C library's. Arguments arrive as numbers (driver.js applies `+`).
    for name in crate::jsmath::UNARY {
        if let Some(f) = math.unary(name) {
            let p = probe.clone();
            n.set(
                name,
                Function::new(ctx.clone(), move |v: f64| {
                    p.count_if_on(CallClass::Math);
                    f(v)
                })?,
            )?;
        }
    }
    let p = probe.clone();
    n.set(
        "pow",
        Function::new(ctx.clone(), move |a: f64, b: f64| {
            p.count_if_on(CallClass::Math);
            math.pow(a, b)
        })?,
    )?;
    let p = probe.clone();
    n.set(
        "atan2",
        Function::new(ctx.clone(), move |a: f64, b: f64| {
            p.count_if_on(CallClass::Math);
            math.atan2(a, b)
        })?,
    )?;
    let p = probe.clone();
    n.set(
        "hypot",
        Function::new(ctx.clone(), move |v: Vec<f64>| {
            p.count_if_on(CallClass::Math);
            math.hypot(&v)
        })?,
    )?;
    f!("width", |x| x.canvas_width() as f64);
    f!("height", |x| x.canvas_height() as f64);
    f!("setWidth", |x, v: f64| x.set_canvas_width(v));
    f!("setHeight", |x, v: f64| x.set_canvas_height(v));
    f!("setStyle", |x, css: String| x.set_style(&css));
    f!("styleSet", |x, k: String, v: String| x
        .style_mut()
        .set(&k, &v));
    {
        let h = host.clone();
        n.set(
            "missing",
            Function::new(ctx.clone(), move |name: String| {
                h.borrow_mut().record_missing(&name)
            })?,
        )?;
    }
    // Bytes left in the dweet's memory budget, so that an ImageData that would not fit
    // throws Chrome's RangeError before it is allocated (QuickJS's out-of-memory error cannot
    // be caught).
    f!("memoryLeft", |x| x.budget().map_or(
        f64::INFINITY,
        |b| b.limit().saturating_sub(b.used()) as f64
    ));
    {
        // The ImageData's buffer is allocated by the dweet's JavaScript (context.js), so that
        // it counts against the memory budget; this fills it.
        let h = host.clone();
        let p = probe.clone();
        n.set(
            "getImageData",
            Function::new(
                ctx.clone(),
                move |data: TypedArray<'js, U8Clamped>, sx: f64, sy: f64, sw: f64, sh: f64| {
                    let started = p.start();
                    if let Some(raw) = data.as_raw() {
                        // SAFETY: the buffer is live (we hold `data`) and no JavaScript runs
                        // while the slice exists.
                        let out = unsafe { &mut *raw.as_ptr() };
                        h.borrow().x.get_image_data_into(sx, sy, sw, sh, out);
                    }
                    p.end(CallClass::Method, started);
                },
            )?,
        )?;
    }
    {
        let h = host.clone();
        let p = probe.clone();
        n.set(
            "putImageData",
            Function::new(
                ctx.clone(),
                move |data: TypedArray<'js, U8Clamped>, w: f64, hh: f64, dx: f64, dy: f64| {
                    let started = p.start();
                    let (w, hh) = (w as u32, hh as u32);
                    // SAFETY: the bytes are copied out at once, before any JavaScript runs
                    // again, as `as_bytes` requires; a detached buffer gives `None`.
                    let bytes = unsafe { data.as_bytes() }.map(<[u8]>::to_vec);
                    if let Some(bytes) = bytes {
                        let img = ImageData {
                            width: w,
                            height: hh,
                            data: bytes,
                        };
                        h.borrow_mut().x.put_image_data(&img, dx, dy);
                    }
                    p.end(CallClass::Method, started);
                },
            )?,
        )?;
    }
    Ok(n)
}

/// The last few style strings and the colours they parse to (`None`: not a colour, ignored).
#[derive(Debug, Default)]
struct StyleCache {
    entries: Vec<(String, Option<Color>)>,
    next: usize,
}

impl StyleCache {
    const SIZE: usize = 8;

    /// The colour of `s`, parsed or remembered.
    fn parse(&mut self, s: String) -> Option<Color> {
        if let Some((_, c)) = self.entries.iter().find(|(k, _)| *k == s) {
            return *c;
        }
        let c = crate::color::parse_css_color(&s);
        if self.entries.len() < Self::SIZE {
            self.entries.push((s, c));
        } else {
            self.entries[self.next] = (s, c);
            self.next = (self.next + 1) % Self::SIZE;
        }
        c
    }
}

/// A colour as the canvas serialises a style: `#rrggbb` when opaque, else
/// `rgba(r, g, b, a)` with the fewest decimals of `a` that give back the same 8-bit alpha.
pub fn css_of(c: Color) -> String {
    if c.a == 255 {
        return format!("#{:02x}{:02x}{:02x}", c.r, c.g, c.b);
    }
    let mut alpha = String::from("0");
    if c.a > 0 {
        for d in 1..=6 {
            let s = format!("{:.*}", d, c.a as f64 / 255.0);
            let v: f64 = s.parse().unwrap_or(0.0);
            if (v * 255.0).round() as u8 == c.a {
                alpha = crate::jsnum::js_number_to_string(v);
                break;
            }
        }
    }
    format!("rgba({}, {}, {}, {alpha})", c.r, c.g, c.b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn styles_serialise_as_the_canvas_does() {
        assert_eq!(css_of(Color::rgba8(255, 0, 16, 255)), "#ff0010");
        assert_eq!(css_of(Color::rgba8(1, 2, 3, 128)), "rgba(1, 2, 3, 0.5)");
        assert_eq!(css_of(Color::rgba8(1, 2, 3, 77)), "rgba(1, 2, 3, 0.3)");
        assert_eq!(css_of(Color::rgba8(1, 2, 3, 0)), "rgba(1, 2, 3, 0)");
    }
}
