//! The clipping region: `clip()`, `clip(rule)` and `clip(path, rule)`, and how every drawing
//! operation respects it.
//!
//! The region is an anti-aliased coverage mask the size of the canvas (tiny-skia's [`Mask`]),
//! as Chrome's clip is anti-aliased. It belongs to the drawing state, so `save()`/`restore()`
//! keep it and a canvas resize resets it; it is shared between saved states ([`Arc`]) and
//! copied only when a clip narrows it. `None` means no clip.
//!
//! Every painting operation goes through [`Context::composite_paint`], which hands the mask to
//! tiny-skia for the operations it blends directly. The operations drawn through a layer
//! (those that clear outside the shape, and the non-separable blends) are drawn unclipped and
//! then blended back with the canvas as it was by the mask's coverage: outside the clip the
//! canvas stays as it was, as the spec says ("clear outside" only clears inside the clip).
//! A shape's shadow and filter (`effects.rs`) are clipped with it in both cases, as Chrome
//! clips the shadow too. `fillRect`'s fast path and the legacy blend (`legacy_blend.rs`) step
//! aside when a clip is set, `clearRect` passes the mask itself, and `putImageData` ignores the
//! clip, as the spec says.

use super::composite::Shape;
use super::path::FillRule;
use super::path2d::Path2D;
use super::{blend, guard, Context};
use std::sync::Arc;
use tiny_skia::{Mask, Path, Pixmap, Transform};

/// A clipping region: the coverage of each canvas pixel, 0 (clipped away) to 255.
#[derive(Clone)]
pub struct Clip(pub(crate) Arc<Mask>);

impl Clip {
    /// The coverage mask.
    pub fn mask(&self) -> &Mask {
        &self.0
    }
}

impl PartialEq for Clip {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0) || *self.0 == *other.0
    }
}

impl std::fmt::Debug for Clip {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Clip({}x{})", self.0.width(), self.0.height())
    }
}

impl Context {
    /// `x.clip()`: intersects the clipping region with the current path (non-zero rule).
    pub fn clip(&mut self) {
        self.clip_with(FillRule::NonZero);
    }

    /// `x.clip(rule)`: intersects the clipping region with the current path, filled with
    /// `rule`. An empty path clips everything away, as in Chrome. The path is kept.
    pub fn clip_with(&mut self, rule: FillRule) {
        let path = self.path.finish();
        self.clip_shape(path.as_ref(), rule, Transform::identity());
    }

    /// `x.clip(path, rule)`: intersects the clipping region with a [`Path2D`] under the
    /// current transform. A transform that cannot be inverted clips everything away.
    pub fn clip_path2d(&mut self, path: &Path2D, rule: FillRule) {
        let ts = self.state.transform;
        let p = path.to_path().filter(|_| ts.is_invertible());
        self.clip_shape(p.as_ref(), rule, ts.to_skia());
    }

    /// Intersects the clip with `path` under `ts`; `None` is the empty path.
    fn clip_shape(&mut self, path: Option<&Path>, rule: FillRule, ts: Transform) {
        let Some(pixmap) = self.pixmap.as_ref() else {
            return;
        };
        let (w, h) = (pixmap.width(), pixmap.height());
        let mut paint = tiny_skia::Paint::default();
        let fill = Shape::Fill(rule.to_skia());
        let safe = path.and_then(|p| guard::make_safe(p, &fill, ts, &mut paint, w, h));
        let old = self.state.clip.take();
        let narrowing = old.is_some();
        let mut mask = match old {
            Some(c) => Arc::try_unwrap(c.0).unwrap_or_else(|a| (*a).clone()),
            None => match Mask::new(w, h) {
                Some(m) => m,
                None => return, // a canvas with a bitmap is never empty
            },
        };
        match safe {
            // Nothing of the path near the canvas: nothing is left.
            None => mask.clear(),
            Some(safe) => {
                let rule = match safe.shape(&fill) {
                    Shape::Fill(r) => r,
                    Shape::Stroke(_) => rule.to_skia(),
                };
                let (p, t) = (safe.path(), safe.transform());
                if narrowing {
                    mask.intersect_path(p, rule, true, t);
                } else {
                    mask.fill_path(p, rule, true, t);
                }
            }
        }
        self.state.clip = Some(Clip(Arc::new(mask)));
    }

    /// Paints `path` with a ready-made tiny-skia paint (colour or image shader, with
    /// `globalAlpha` already folded in) under the current composite operation, inside the
    /// clipping region.
    pub(crate) fn composite_paint(
        &mut self,
        path: &Path,
        shape: Shape<'_>,
        paint: tiny_skia::Paint<'_>,
        transform: Transform,
    ) {
        let Some(clip) = self.state.clip.clone() else {
            return self.composite_unclipped(path, shape, paint, transform, None);
        };
        let op = self.state.composite;
        if !op.clears_outside() && !blend::is_non_separable(op) {
            return self.composite_unclipped(path, shape, paint, transform, Some(clip.mask()));
        }
        let Some(before) = self.pixmap.clone() else {
            return;
        };
        self.composite_unclipped(path, shape, paint, transform, None);
        if let Some(after) = self.pixmap.as_mut() {
            keep_outside(after, &before, clip.mask());
        }
    }
}

/// Blends `after` back towards `before` where the mask is below full coverage:
/// `before + (after - before) * m`, per premultiplied channel (which keeps each channel at
/// most its alpha).
fn keep_outside(after: &mut Pixmap, before: &Pixmap, mask: &Mask) {
    let dst = after.data_mut();
    for ((d, s), m) in dst
        .chunks_exact_mut(4)
        .zip(before.data().chunks_exact(4))
        .zip(mask.data())
    {
        let m = *m as u32;
        if m == 255 {
            continue;
        }
        for k in 0..4 {
            let v = s[k] as u32 * (255 - m) + d[k] as u32 * m;
            d[k] = ((v + 127) / 255) as u8;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::canvas::CompositeOp;

    fn px(x: &Context, i: u32, j: u32) -> [u8; 4] {
        let p = x.pixmap().unwrap().pixel(i, j).unwrap();
        [p.red(), p.green(), p.blue(), p.alpha()]
    }

    #[test]
    fn a_clipped_fill_rect_leaves_the_outside_untouched() {
        let mut x = Context::with_size(20, 20);
        x.set_fill_style("blue");
        x.fill_rect(0.0, 0.0, 20.0, 20.0);
        x.rect(5.0, 5.0, 10.0, 10.0);
        x.clip();
        x.set_fill_style("red");
        x.fill_rect(0.0, 0.0, 20.0, 20.0); // a fast-path rect
        assert_eq!(px(&x, 10, 10), [255, 0, 0, 255]);
        assert_eq!(px(&x, 2, 2), [0, 0, 255, 255]);
        assert_eq!(px(&x, 15, 10), [0, 0, 255, 255]);
        x.clear_rect(0.0, 0.0, 20.0, 20.0);
        assert_eq!(px(&x, 10, 10), [0, 0, 0, 0], "clearRect clears inside");
        assert_eq!(px(&x, 2, 2), [0, 0, 255, 255], "and only inside");
    }

    #[test]
    fn clips_intersect_and_restore_undoes_them() {
        let mut x = Context::with_size(20, 20);
        x.save();
        x.rect(0.0, 0.0, 10.0, 20.0);
        x.clip();
        x.begin_path();
        x.rect(5.0, 0.0, 10.0, 20.0);
        x.clip();
        x.fill_rect(0.0, 0.0, 20.0, 20.0);
        assert_eq!(px(&x, 7, 5)[3], 255);
        assert_eq!(px(&x, 2, 5)[3], 0);
        assert_eq!(px(&x, 12, 5)[3], 0);
        x.restore();
        x.fill_rect(0.0, 0.0, 20.0, 20.0);
        assert_eq!(px(&x, 2, 5)[3], 255);
        // A resize resets it too.
        x.rect(0.0, 0.0, 1.0, 1.0);
        x.clip();
        x.set_canvas_width(20.0);
        assert!(x.state().clip.is_none());
    }

    #[test]
    fn an_empty_path_clips_everything() {
        let mut x = Context::with_size(8, 8);
        x.clip();
        x.fill_rect(0.0, 0.0, 8.0, 8.0);
        x.arc(4.0, 4.0, 3.0, 0.0, 7.0, false);
        x.fill();
        assert!(x.pixmap().unwrap().pixels().iter().all(|p| p.alpha() == 0));
    }

    #[test]
    fn clear_outside_operations_clear_only_inside_the_clip() {
        let mut x = Context::with_size(20, 20);
        x.fill_rect(0.0, 0.0, 20.0, 20.0);
        x.rect(0.0, 0.0, 10.0, 20.0);
        x.clip();
        x.set_global_composite_operation("copy");
        x.set_fill_style("red");
        x.fill_rect(0.0, 0.0, 4.0, 4.0);
        assert_eq!(px(&x, 1, 1), [255, 0, 0, 255]);
        assert_eq!(px(&x, 6, 6), [0, 0, 0, 0], "copy clears inside the clip");
        assert_eq!(px(&x, 15, 15), [0, 0, 0, 255], "but not outside");
        assert_eq!(x.state().composite, CompositeOp::Copy);
    }

    #[test]
    fn a_path2d_clip_uses_the_transform_and_antialiases() {
        let mut p = Path2D::new();
        p.rect(0.0, 0.0, 4.5, 4.0);
        let mut x = Context::with_size(20, 20);
        x.translate(10.0, 10.0);
        x.clip_path2d(&p, FillRule::NonZero);
        x.reset_transform();
        x.fill_rect(0.0, 0.0, 20.0, 20.0);
        assert_eq!(px(&x, 12, 12)[3], 255);
        assert_eq!(px(&x, 5, 5)[3], 0);
        let edge = px(&x, 14, 12)[3];
        assert!((100..160).contains(&edge), "half-covered column: {edge}");
    }

    #[test]
    fn put_image_data_ignores_the_clip() {
        let mut x = Context::with_size(4, 4);
        x.clip();
        let img = crate::canvas::ImageData {
            width: 1,
            height: 1,
            data: vec![9, 8, 7, 255],
        };
        x.put_image_data(&img, 1.0, 1.0);
        assert_eq!(px(&x, 1, 1), [9, 8, 7, 255]);
    }
}
