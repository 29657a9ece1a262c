//! The four non-separable blend modes (`hue`, `saturation`, `color`, `luminosity`), computed
//! here rather than by tiny-skia.
//!
//! tiny-skia 0.12's `clip_color` (pipeline/highp.rs) tests the largest channel where the
//! Compositing and Blending spec (and Skia) test the smallest, so a colour that `SetLum` pushes
//! below 0 is clamped channel by channel instead of being pulled toward its luminosity: those
//! modes came out wrong by up to 8 levels in our tests. The shape is drawn alone on a layer
//! (source-over) and the layer is blended onto the canvas here, pixel by pixel, with the spec's
//! formulas in the premultiplied form Skia uses. That equals blending the shape directly, since
//! these formulas are linear in the source's coverage.

use super::CompositeOp;
use tiny_skia::{Pixmap, PremultipliedColorU8};

/// True for the modes this module computes.
pub(crate) fn is_non_separable(op: CompositeOp) -> bool {
    matches!(
        op,
        CompositeOp::Hue | CompositeOp::Saturation | CompositeOp::Color | CompositeOp::Luminosity
    )
}

/// Blends `layer` onto `canvas` with its top left at `(x0, y0)` (the layer must fit).
pub(crate) fn blend_layer(canvas: &mut Pixmap, layer: &Pixmap, x0: u32, y0: u32, op: CompositeOp) {
    let stride = canvas.width() as usize;
    let lw = layer.width() as usize;
    let dst = canvas.pixels_mut();
    for (j, row) in layer.pixels().chunks(lw).enumerate() {
        let base = (y0 as usize + j) * stride + x0 as usize;
        for (i, s) in row.iter().enumerate() {
            if s.alpha() == 0 {
                continue; // a transparent source leaves the destination exactly as it is
            }
            let d = &mut dst[base + i];
            *d = to_u8(blend(op, to_f32(*s), to_f32(*d)));
        }
    }
}

type Rgba = [f32; 4];

fn to_f32(p: PremultipliedColorU8) -> Rgba {
    [p.red(), p.green(), p.blue(), p.alpha()].map(|v| v as f32 / 255.0)
}

fn to_u8(c: Rgba) -> PremultipliedColorU8 {
    let [r, g, b, a] = c.map(|v| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8);
    // Keep the pixel valid premultiplied RGBA whatever the rounding did.
    PremultipliedColorU8::from_rgba(r.min(a), g.min(a), b.min(a), a).expect("channels <= alpha")
}

/// One pixel: premultiplied source `s` onto premultiplied destination `d`.
fn blend(op: CompositeOp, s: Rgba, d: Rgba) -> Rgba {
    let (sa, da) = (s[3], d[3]);
    let sc = [s[0], s[1], s[2]];
    let dc = [d[0], d[1], d[2]];
    // The blend term sa*da*B(Cb, Cs), computed on premultiplied values as Skia does.
    let mut c = match op {
        CompositeOp::Hue => {
            let c = set_sat(sc.map(|v| v * da), sat(dc) * sa);
            set_lum(c, lum(dc) * sa)
        }
        CompositeOp::Saturation => {
            let c = set_sat(dc.map(|v| v * sa), sat(sc) * da);
            set_lum(c, lum(dc) * sa)
        }
        CompositeOp::Color => set_lum(sc.map(|v| v * da), lum(dc) * sa),
        _ => set_lum(dc.map(|v| v * sa), lum(sc) * da),
    };
    c = clip_color(c, sa * da);
    let mut out = [0.0; 4];
    for i in 0..3 {
        out[i] = s[i] * (1.0 - da) + d[i] * (1.0 - sa) + c[i];
    }
    out[3] = sa + da - sa * da;
    out
}

fn lum(c: [f32; 3]) -> f32 {
    0.30 * c[0] + 0.59 * c[1] + 0.11 * c[2]
}

fn sat(c: [f32; 3]) -> f32 {
    c[0].max(c[1]).max(c[2]) - c[0].min(c[1]).min(c[2])
}

fn set_sat(c: [f32; 3], s: f32) -> [f32; 3] {
    let (mn, mx) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
    let range = mx - mn;
    if range == 0.0 {
        return [0.0; 3];
    }
    c.map(|v| (v - mn) * s / range)
}

fn set_lum(c: [f32; 3], l: f32) -> [f32; 3] {
    let diff = l - lum(c);
    c.map(|v| v + diff)
}

/// Pulls a colour back into `0..=a` toward its luminosity, as the spec's ClipColor.
fn clip_color(c: [f32; 3], a: f32) -> [f32; 3] {
    let (mn, mx) = (c[0].min(c[1]).min(c[2]), c[0].max(c[1]).max(c[2]));
    let l = lum(c);
    c.map(|mut v| {
        if mn < 0.0 && l - mn != 0.0 {
            v = l + (v - l) * l / (l - mn);
        }
        if mx > a && mx - l != 0.0 {
            v = l + (v - l) * (a - l) / (mx - l);
        }
        v.max(0.0)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn luminosity_clips_negative_channels_toward_the_luminosity() {
        // Dark blue luminosity onto opaque yellow: SetLum pushes blue below 0, and ClipColor
        // must pull all three channels toward the luminosity 0.1657, not clamp blue alone.
        let s = [10.0 / 255.0, 20.0 / 255.0, 250.0 / 255.0, 1.0];
        let d = [250.0 / 255.0, 250.0 / 255.0, 10.0 / 255.0, 1.0];
        let out = blend(CompositeOp::Luminosity, s, d);
        assert!((lum([out[0], out[1], out[2]]) - lum([s[0], s[1], s[2]])).abs() < 1e-4);
        assert!(out[2] >= 0.0 && out[0] < 0.25, "{out:?}");
        // Opaque colour onto grey: the grey's luminosity with the source's hue and saturation.
        let grey = [0.5, 0.5, 0.5, 1.0];
        let out = blend(CompositeOp::Color, [1.0, 0.0, 0.0, 1.0], grey);
        assert!(
            (lum([out[0], out[1], out[2]]) - 0.5).abs() < 1e-4,
            "{out:?}"
        );
        assert!(out[0] > out[1] && (out[1] - out[2]).abs() < 1e-6);
    }
}
