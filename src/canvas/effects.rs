//! Drawing a shape with a shadow or a filter: the layers, where they lie, and compositing them.
//!
//! [`Context::composite_unclipped`] sends a shape here when the shadow is visible or the filter is
//! not `none`. Without a filter, the shadow's alpha is the shape drawn again, moved by the
//! offset (sub-pixel offsets are exact, the shape being rasterised there), onto a layer that
//! covers the part of the shadow that can reach the canvas plus the blur's reach; then the
//! shape is drawn as usual. With a filter, the shape is drawn on a layer covering what is needed
//! of it (the canvas, and where the shadow comes from) plus the filter's reach, the filter runs
//! on the layer, the shadow is cast from the filtered layer (its offset rounded to whole pixels
//! there: a named approximation) and the filtered layer is composited as the shape.
//!
//! The clipping region limits the shadow as it limits the shape (Chrome clips the shadow too:
//! a shadow cast outside the clip is not drawn). For the modes blended directly, `clip.rs` hands
//! the clip's mask down and every composite here (shadow layer, rect fast path, shape, filtered
//! layer) passes it to tiny-skia; for the modes that clear outside the source and the
//! non-separable blends, `clip.rs` draws shadow and shape unclipped and blends the result back
//! towards the canvas as it was by the mask's coverage.
//!
//! Each layer is clipped so that every pixel that lands on the canvas gets exactly the value an
//! unbounded layer would give it: a shape far larger than the canvas costs a canvas-sized blur.

use super::composite::{clear_outside, draw, shape_extent, Shape};
use super::{blend, guard, Context};
use tiny_skia::{Mask, Path, Pixmap, PixmapPaint, Transform};

/// A box of device pixels, `x0..x1` by `y0..y1`, in i64 so that far-away shapes do not overflow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Box {
    /// Left, inclusive.
    pub x0: i64,
    /// Top, inclusive.
    pub y0: i64,
    /// Right, exclusive.
    pub x1: i64,
    /// Bottom, exclusive.
    pub y1: i64,
}

/// Coordinates are clamped to this, far past any canvas plus any blur reach.
const FAR: f64 = 1e9;

/// The largest layer a shadow or filter draws on, in pixels: Chrome's largest canvas (2^28).
/// A filter whose blurs reach farther (`'blur(20px) '.repeat(400)` needs a 50000-pixel-wide
/// layer) draws nothing.
pub const MAX_LAYER_PIXELS: u64 = super::MAX_AREA;
/// Bytes a filter layer costs a pixel at its peak: the layer and the blur's two transposed
/// copies.
const FILTER_BYTES: u64 = 12;
/// Bytes a shadow layer costs a pixel: the shape's layer, its mask and the blur's copies.
const SHADOW_BYTES: u64 = 8;

impl Box {
    /// The pixels a float box `[l, t, r, b]` touches; `None` for NaN.
    fn around([l, t, r, b]: [f32; 4]) -> Option<Box> {
        if [l, t, r, b].iter().any(|v| v.is_nan()) {
            return None;
        }
        let c = |v: f64| v.clamp(-FAR, FAR) as i64;
        Box {
            x0: c((l as f64).floor()),
            y0: c((t as f64).floor()),
            x1: c((r as f64).ceil()),
            y1: c((b as f64).ceil()),
        }
        .nonempty()
    }

    fn nonempty(self) -> Option<Box> {
        (self.x0 < self.x1 && self.y0 < self.y1).then_some(self)
    }

    /// Width in pixels.
    pub fn width(&self) -> usize {
        (self.x1 - self.x0) as usize
    }

    /// Height in pixels.
    pub fn height(&self) -> usize {
        (self.y1 - self.y0) as usize
    }

    /// The box grown by `m` pixels on every side.
    pub fn grow(&self, m: i64) -> Box {
        Box {
            x0: self.x0 - m,
            y0: self.y0 - m,
            x1: self.x1 + m,
            y1: self.y1 + m,
        }
    }

    /// The box moved by whole pixels.
    pub fn shift(&self, dx: i64, dy: i64) -> Box {
        Box {
            x0: self.x0 + dx,
            y0: self.y0 + dy,
            x1: self.x1 + dx,
            y1: self.y1 + dy,
        }
    }

    /// The common part, or `None`.
    pub fn intersect(&self, o: &Box) -> Option<Box> {
        Box {
            x0: self.x0.max(o.x0),
            y0: self.y0.max(o.y0),
            x1: self.x1.min(o.x1),
            y1: self.y1.min(o.y1),
        }
        .nonempty()
    }

    /// The smallest box holding both.
    pub fn hull(&self, o: &Box) -> Box {
        Box {
            x0: self.x0.min(o.x0),
            y0: self.y0.min(o.y0),
            x1: self.x1.max(o.x1),
            y1: self.y1.max(o.y1),
        }
    }
}

impl Context {
    /// True when drawing goes through a shadow or a filter.
    pub(crate) fn effects_active(&self) -> bool {
        self.state.shadow.is_visible() || !self.state.filter.is_none()
    }

    /// The canvas as a box, `None` for an empty canvas.
    pub(super) fn canvas_box(&self) -> Option<Box> {
        let p = self.pixmap.as_ref()?;
        Some(Box {
            x0: 0,
            y0: 0,
            x1: p.width() as i64,
            y1: p.height() as i64,
        })
    }

    /// Clears the whole canvas (what the modes that clear outside do with an empty source).
    pub(super) fn clear_all(&mut self) {
        if let Some(p) = self.pixmap.as_mut() {
            p.fill(tiny_skia::Color::TRANSPARENT);
        }
    }

    /// Composites a premultiplied layer whose top left is at canvas pixel `(x0, y0)` (inside
    /// the canvas) with the current composite operation, clearing outside it for the modes that
    /// clear outside the source. `clip` (the clipping region's mask, canvas-sized) limits the
    /// coverage; `clip.rs` passes it only for the modes blended directly, and handles the others
    /// by blending the result back by the mask.
    pub(super) fn composite_layer(
        &mut self,
        layer: &Pixmap,
        x0: u32,
        y0: u32,
        clip: Option<&Mask>,
    ) {
        let op = self.state.composite;
        let Some(pixmap) = self.pixmap.as_mut() else {
            return;
        };
        if blend::is_non_separable(op) {
            debug_assert!(
                clip.is_none(),
                "clip.rs blends these back by the mask itself"
            );
            blend::blend_layer(pixmap, layer, x0, y0, op);
            return;
        }
        let pp = PixmapPaint {
            blend_mode: op.blend_mode(),
            ..PixmapPaint::default()
        };
        pixmap.draw_pixmap(
            x0 as i32,
            y0 as i32,
            layer.as_ref(),
            &pp,
            Transform::identity(),
            clip,
        );
        if op.clears_outside() {
            let (x1, y1) = (x0 + layer.width(), y0 + layer.height());
            clear_outside(pixmap, (x0, y0, x1, y1));
        }
    }

    /// Paints a shape with its shadow and through the filter (see the module comment); `clip`
    /// limits both the shadow and the shape, as Chrome clips the shadow too.
    pub(crate) fn composite_effects(
        &mut self,
        path: &Path,
        shape: Shape<'_>,
        paint: tiny_skia::Paint<'_>,
        ts: Transform,
        clip: Option<&Mask>,
    ) {
        let Some(canvas) = self.canvas_box() else {
            return;
        };
        let Some(extent) = Box::around(shape_extent(path, &shape, ts)) else {
            return;
        };
        let shadow = self
            .state
            .shadow
            .is_visible()
            .then(|| self.state.shadow.clone());
        if self.state.filter.is_none() {
            let solid = match &paint.shader {
                tiny_skia::Shader::SolidColor(c) => Some(c.alpha()),
                _ => None,
            };
            let fast = shadow.is_some() && self.rect_shadow_fast(path, &shape, solid, ts, clip);
            if let Some(s) = shadow.filter(|_| !fast) {
                let (ox, oy) = (s.offset_x, s.offset_y);
                let ext = shape_extent(path, &shape, ts.post_translate(ox as f32, oy as f32));
                match Box::around(ext) {
                    Some(moved) => {
                        let r = s.reach();
                        match moved.grow(r).intersect(&canvas) {
                            Some(out) => {
                                let buf = out.grow(r).intersect(&moved.grow(r));
                                let buf = buf.expect("out lies within moved grown by r");
                                let Some(_held) = self.admit_layer(&buf, SHADOW_BYTES, "shadow")
                                else {
                                    return;
                                };
                                let at = ts.post_translate(
                                    (ox - buf.x0 as f64) as f32,
                                    (oy - buf.y0 as f64) as f32,
                                );
                                let mask = self.mask_of(path, &shape, &paint, at, &buf);
                                self.composite_shadow(mask, buf, clip);
                            }
                            None if self.state.composite.clears_outside() => self.clear_all(),
                            None => {}
                        }
                    }
                    None if self.state.composite.clears_outside() => self.clear_all(),
                    None => {}
                }
            }
            self.composite_plain(path, shape, paint, ts, clip);
            return;
        }
        // With a filter: what of the filtered shape is needed, then the layer that gives it.
        let rf = self.state.filter.reach();
        let (shift, rs) = shadow.as_ref().map_or(((0, 0), 0), |s| {
            let o = (s.offset_x.round() as i64, s.offset_y.round() as i64);
            (o, s.reach())
        });
        let mut need = canvas;
        if shadow.is_some() {
            need = need.hull(&canvas.shift(-shift.0, -shift.1).grow(rs));
        }
        let Some(n) = need.intersect(&extent.grow(rf)) else {
            if self.state.composite.clears_outside() {
                self.clear_all();
            }
            return;
        };
        let buf = n.grow(rf).intersect(&extent.grow(rf)).expect("n within it");
        let Some(_held) = self.admit_layer(&buf, FILTER_BYTES, "x.filter") else {
            return;
        };
        let Some(mut layer) = self.layer_of(path, &shape, &paint, ts, &buf) else {
            return;
        };
        let filter = self.state.filter.clone();
        if !filter.apply_until(&mut layer, &|| self.past_deadline()) {
            self.stopped_at_deadline(&format!(
                "x.filter = {:?}",
                crate::output::shorten(filter.as_str(), 80)
            ));
            return;
        }
        if shadow.is_some() {
            let moved = buf.shift(shift.0, shift.1);
            if let Some(out) = moved.grow(rs).intersect(&canvas) {
                let sbuf = out.grow(rs).intersect(&moved.grow(rs)).expect("out within");
                let mut mask = vec![0u8; sbuf.width() * sbuf.height()];
                let (lw, px) = (layer.width() as usize, layer.pixels());
                for y in sbuf.y0.max(moved.y0)..sbuf.y1.min(moved.y1) {
                    for x in sbuf.x0.max(moved.x0)..sbuf.x1.min(moved.x1) {
                        let src = (y - moved.y0) as usize * lw + (x - moved.x0) as usize;
                        let dst = (y - sbuf.y0) as usize * sbuf.width() + (x - sbuf.x0) as usize;
                        mask[dst] = px[src].alpha();
                    }
                }
                self.composite_shadow(mask, sbuf, clip);
            } else if self.state.composite.clears_outside() {
                self.clear_all();
            }
        }
        let Some(vis) = buf.intersect(&canvas) else {
            if self.state.composite.clears_outside() {
                self.clear_all();
            }
            return;
        };
        let crop = tiny_skia::IntRect::from_xywh(
            (vis.x0 - buf.x0) as i32,
            (vis.y0 - buf.y0) as i32,
            vis.width() as u32,
            vis.height() as u32,
        );
        if let Some(part) = crop.and_then(|r| layer.clone_rect(r)) {
            self.composite_layer(&part, vis.x0 as u32, vis.y0 as u32, clip);
        }
    }

    /// Admits a layer over `buf` costing `per_px` bytes a pixel, or records the refusal: a
    /// layer past [`MAX_LAYER_PIXELS`] or over the memory budget draws nothing.
    fn admit_layer(&self, buf: &Box, per_px: u64, what: &str) -> Option<crate::budget::Charge> {
        let px = buf.width() as u64 * buf.height() as u64;
        let (w, h) = (buf.width(), buf.height());
        if px > MAX_LAYER_PIXELS {
            if let Some(b) = self.budget() {
                b.refuse(|| {
                    format!(
                        "a {what} layer of {w}x{h} pixels is past the largest layer \
                         ({MAX_LAYER_PIXELS} pixels, a canvas's); nothing drawn"
                    )
                });
            }
            return None;
        }
        self.admit(px * per_px, || format!("a {what} layer of {w}x{h} pixels"))
    }

    /// The shape drawn alone (source-over on transparent) on a layer covering `buf`; `ts` maps
    /// the path to canvas pixels.
    fn layer_of(
        &self,
        path: &Path,
        shape: &Shape<'_>,
        paint: &tiny_skia::Paint<'_>,
        ts: Transform,
        buf: &Box,
    ) -> Option<Pixmap> {
        let at = ts.post_translate(-(buf.x0 as f32), -(buf.y0 as f32));
        self.layer_at(path, shape, paint, at, buf)
    }

    /// The shape's alpha on a layer covering `buf`, `at` mapping the path to layer pixels.
    fn mask_of(
        &self,
        path: &Path,
        shape: &Shape<'_>,
        paint: &tiny_skia::Paint<'_>,
        at: Transform,
        buf: &Box,
    ) -> Vec<u8> {
        match self.layer_at(path, shape, paint, at, buf) {
            Some(l) => l.pixels().iter().map(|p| p.alpha()).collect(),
            None => vec![0; buf.width() * buf.height()],
        }
    }

    fn layer_at(
        &self,
        path: &Path,
        shape: &Shape<'_>,
        paint: &tiny_skia::Paint<'_>,
        at: Transform,
        buf: &Box,
    ) -> Option<Pixmap> {
        let (w, h) = (buf.width() as u32, buf.height() as u32);
        let mut layer = Pixmap::new(w, h)?;
        let mut paint = paint.clone();
        paint.blend_mode = tiny_skia::BlendMode::SourceOver;
        if let Some(safe) = guard::make_safe(path, shape, at, &mut paint, w, h) {
            let s = safe.shape(shape);
            draw(&mut layer, safe.path(), &s, &paint, safe.transform(), None);
        }
        Some(layer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rgba(x: &Context, i: u32, j: u32) -> [u8; 4] {
        let p = x.pixmap().unwrap().pixel(i, j).unwrap();
        [p.red(), p.green(), p.blue(), p.alpha()]
    }

    /// A blue 100x40 canvas clipped to its left half, a red shadow offset by `ox`, a green
    /// shape drawn by `draw` at x = 10..30.
    fn clipped(ox: f64, blur: f64, filter: &str, op: &str, draw: fn(&mut Context)) -> Context {
        let mut x = Context::with_size(100, 40);
        x.set_fill_style("#00f");
        x.fill_rect(0.0, 0.0, 100.0, 40.0);
        x.rect(0.0, 0.0, 50.0, 40.0);
        x.clip();
        x.begin_path();
        x.set_shadow_color("#f00");
        x.set_shadow_offset_x(ox);
        x.set_shadow_blur(blur);
        x.set_filter(filter);
        x.set_global_composite_operation(op);
        x.set_fill_style("#0f0");
        draw(&mut x);
        x
    }

    #[test]
    fn the_clip_limits_the_shadow_too() {
        let rect: fn(&mut Context) = |x| x.fill_rect(10.0, 10.0, 20.0, 20.0);
        let disc: fn(&mut Context) = |x| {
            x.arc(20.0, 20.0, 10.0, 0.0, 7.0, false);
            x.fill();
        };
        // Plain shadow, the rect fast path (blur), the general path, a filter, a mode that
        // clears outside the source (drawn unclipped, blended back by the mask).
        for (blur, filter, op, draw) in [
            (0.0, "none", "source-over", rect),
            (2.0, "none", "source-over", rect),
            (0.0, "none", "source-over", disc),
            (2.0, "none", "source-over", disc),
            (0.0, "blur(1px)", "source-over", rect),
            (0.0, "none", "source-atop", disc),
            (0.0, "none", "copy", rect),
        ] {
            let case = format!("blur {blur} filter {filter} op {op}");
            // A shadow cast wholly outside the clip leaves the outside as it was.
            let x = clipped(50.0, blur, filter, op, draw);
            for i in [55, 60, 70, 79, 90] {
                assert_eq!(rgba(&x, i, 20), [0, 0, 255, 255], "{case}: x {i}");
            }
            if op != "copy" {
                assert_eq!(rgba(&x, 20, 20)[1], 255, "{case}: the shape is drawn");
            }
            // One straddling the clip's edge is drawn inside it only.
            let x = clipped(25.0, blur, filter, op, draw);
            if op == "source-over" {
                let p = rgba(&x, 45, 20);
                assert!(
                    p[0] > 200 && p[2] < 60,
                    "{case}: shadow inside the clip {p:?}"
                );
            }
            for i in [51, 53, 55] {
                assert_eq!(rgba(&x, i, 20), [0, 0, 255, 255], "{case}: x {i}");
            }
        }
    }

    /// Unclipped shapes that would take Skia's legacy blend (a translucent or fractional
    /// `fillRect`, a path fill, a wide stroke) still cast their shadow and take the filter.
    #[test]
    fn shapes_off_the_fast_paths_keep_their_shadow_and_filter() {
        let draws: [(&str, fn(&mut Context)); 4] = [
            ("translucent rect", |x| {
                x.set_fill_style("rgba(0,255,0,0.5)");
                x.fill_rect(10.0, 10.0, 20.0, 20.0);
            }),
            ("fractional rect", |x| x.fill_rect(10.5, 10.25, 20.0, 20.0)),
            ("rotated rect", |x| {
                x.translate(20.0, 20.0);
                x.rotate(0.1);
                x.fill_rect(-10.0, -10.0, 20.0, 20.0);
            }),
            ("disc", |x| {
                x.arc(20.0, 20.0, 10.0, 0.0, 7.0, false);
                x.fill();
            }),
        ];
        for (what, draw) in draws {
            let mut x = Context::with_size(100, 40);
            x.set_shadow_color("#f00");
            x.set_shadow_offset_x(50.0);
            x.set_fill_style("#0f0");
            draw(&mut x);
            let p = rgba(&x, 70, 20);
            assert!(p[0] > 100 && p[3] > 100, "{what}: its shadow at x 70 {p:?}");
            assert!(rgba(&x, 20, 20)[1] > 100, "{what}: the shape is drawn");
            let mut x = Context::with_size(100, 40);
            x.set_filter("invert(1)");
            x.set_fill_style("#0f0");
            draw(&mut x);
            let p = rgba(&x, 20, 20);
            assert!(p[0] > 100 && p[2] > 100, "{what}: inverted, magenta {p:?}");
        }
    }
}
