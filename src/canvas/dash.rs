//! Line dashes: `setLineDash`, `getLineDash`, `lineDashOffset`, and stroking with them.
//!
//! The dash list follows the canvas spec: a list with a negative or non-finite entry is
//! ignored, an odd-length list is repeated to make it even, and `getLineDash` returns a copy.
//! Every stroke (`stroke()`, `stroke(path)`, `strokeRect`, `strokeText`) goes through
//! [`Context::stroke_local`], which dashes the path in user space (so dash lengths scale with the
//! transform, as the line width does) with tiny-skia's `StrokeDash` (Skia's dash path effect,
//! which Chrome uses) before stroking it. An empty or all-zero list strokes a solid line, as in
//! Chrome. A path that would make more than a million dashes is not drawn (tiny-skia gives up
//! on it; Skia draws it undashed there).

use super::composite::Shape;
use super::Context;
use tiny_skia::{Path, PathStroker, Stroke, StrokeDash, Transform};

impl Context {
    /// `x.setLineDash(segments)`. A negative or non-finite entry makes the call ignored; an
    /// odd-length list is repeated once to make it even.
    pub fn set_line_dash(&mut self, segments: &[f64]) {
        if segments.iter().any(|v| !v.is_finite() || *v < 0.0) {
            return;
        }
        let mut list = segments.to_vec();
        if list.len() % 2 == 1 {
            list.extend_from_slice(segments);
        }
        self.state.line_dash = list;
    }

    /// `x.getLineDash()`: the dash list (even length).
    pub fn line_dash(&self) -> &[f64] {
        &self.state.line_dash
    }

    /// `x.lineDashOffset = v`. Non-finite values are ignored.
    pub fn set_line_dash_offset(&mut self, v: f64) {
        if v.is_finite() {
            self.state.line_dash_offset = v;
        }
    }

    /// `x.lineDashOffset`.
    pub fn line_dash_offset(&self) -> f64 {
        self.state.line_dash_offset
    }

    /// The dash pattern for tiny-skia, or `None` for a solid line (an empty or all-zero list).
    fn stroke_dash(&self) -> Option<StrokeDash> {
        let list = self.state.line_dash.iter().map(|v| *v as f32).collect();
        StrokeDash::new(list, self.state.line_dash_offset as f32)
    }

    /// Strokes `path` (in the coordinates `ts` maps to the canvas) with the current line style,
    /// dashes and stroke style.
    pub(crate) fn stroke_local(&mut self, path: &Path, ts: Transform) {
        let stroke = self.state.to_stroke();
        self.stroke_local_with(path, ts, &stroke);
    }

    /// [`stroke_local`](Self::stroke_local) with a given line style (its own dash ignored).
    pub(crate) fn stroke_local_with(&mut self, path: &Path, ts: Transform, stroke: &Stroke) {
        let color = self.state.stroke.color();
        let stroke = Stroke {
            dash: None,
            ..stroke.clone()
        };
        match self.stroke_dash() {
            None => self.paint_shape_solid(path, Shape::Stroke(&stroke), color, ts),
            Some(dash) => {
                let res = PathStroker::compute_resolution_scale(&ts);
                if let Some(dashed) = path.dash(&dash, res) {
                    self.paint_shape_solid(&dashed, Shape::Stroke(&stroke), color, ts);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(x: &Context, y: u32) -> Vec<u8> {
        (0..x.canvas_width())
            .map(|i| x.pixmap().unwrap().pixel(i, y).unwrap().alpha())
            .collect()
    }

    #[test]
    fn the_dash_list_follows_the_spec() {
        let mut x = Context::with_size(4, 4);
        x.set_line_dash(&[1.0, 2.0, 3.0]);
        assert_eq!(x.line_dash(), [1.0, 2.0, 3.0, 1.0, 2.0, 3.0]);
        x.set_line_dash(&[4.0, -1.0]);
        x.set_line_dash(&[4.0, f64::NAN]);
        x.set_line_dash(&[f64::INFINITY]);
        assert_eq!(x.line_dash().len(), 6, "rejected lists leave the old one");
        x.set_line_dash_offset(2.5);
        x.set_line_dash_offset(f64::NAN);
        assert_eq!(x.line_dash_offset(), 2.5);
        x.save();
        x.set_line_dash(&[]);
        assert!(x.line_dash().is_empty());
        x.restore();
        assert_eq!(x.line_dash().len(), 6, "save/restore keep the list");
    }

    #[test]
    fn dashes_leave_gaps_where_the_spec_says() {
        let mut x = Context::with_size(40, 4);
        x.set_line_width(2.0);
        x.set_line_dash(&[5.0, 5.0]);
        x.move_to(0.0, 2.0);
        x.line_to(40.0, 2.0);
        x.stroke();
        let r = row(&x, 2);
        // On for x in 0..5, 10..15, ...; off for 5..10, 15..20, ...
        for (i, a) in r.iter().enumerate() {
            let on = (i / 5) % 2 == 0;
            assert_eq!(*a, if on { 255 } else { 0 }, "x={i}: {r:?}");
        }
        // The offset moves the pattern back: offset 2 makes x in 0..3 on, 3..8 off.
        let mut x = Context::with_size(40, 4);
        x.set_line_width(2.0);
        x.set_line_dash(&[5.0, 5.0]);
        x.set_line_dash_offset(2.0);
        x.stroke_rect(0.0, 2.0, 40.0, 0.0);
        let r = row(&x, 2);
        assert_eq!(&r[..9], &[255, 255, 255, 0, 0, 0, 0, 0, 255], "{r:?}");
    }

    #[test]
    fn dashes_scale_with_the_transform() {
        let mut x = Context::with_size(40, 8);
        x.scale(2.0, 2.0);
        x.set_line_dash(&[5.0]);
        x.move_to(0.0, 2.0);
        x.line_to(20.0, 2.0);
        x.stroke();
        let r = row(&x, 4);
        assert_eq!((r[9], r[10], r[19], r[20]), (255, 0, 0, 255), "{r:?}");
    }

    #[test]
    fn an_all_zero_list_is_a_solid_line() {
        let mut x = Context::with_size(20, 4);
        x.set_line_width(2.0);
        x.set_line_dash(&[0.0, 0.0]);
        x.move_to(0.0, 2.0);
        x.line_to(20.0, 2.0);
        x.stroke();
        assert!(row(&x, 2).iter().all(|a| *a == 255));
    }
}
