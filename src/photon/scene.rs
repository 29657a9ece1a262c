//! The photon dweet's scene: a closed room, one block on its floor, a point light and a camera.
//!
//! The dweet's JavaScript decides what is solid with one expression,
//! `(X-1|Z-1)>>7|Y-1>>6||!((X-40|Z-56)>>5|Y-40>>5)`, where `|` and `>>` convert each side with
//! ToInt32 (truncation toward zero). Read as boxes, that is:
//!
//! | what | X | Y (down) | Z (away from the camera) |
//! |---|---|---|---|
//! | room interior (air) | (0, 129) | (0, 65) | (0, 129) |
//! | block (solid) | (39, 72) | (39, 72), cut by the floor at 65 | (55, 88) |
//!
//! Everything outside the room is solid: the walls are infinitely thick, so nothing leaks out.
//! The light is the point (88, 12, 64) under the ceiling; the camera's eye is (64, 32, 0.5) by
//! the front wall, looking down +Z.
//!
//! **Coordinates stay positive.** A map key is `[~X,~Y,~Z]`, and `~` truncates toward zero, so
//! the key of -0.5 and of 0.5 is the same -1: the cells on either side of 0 merge into one cell
//! two units wide. A surface that spans 0 would show that doubled cell as a bright stripe.
//! With the room's interior in the positive octant, the only surface cells near 0 lie on the
//! solid side of the low walls (X in (-1, 0) and so on), whose other half (0, 1) is air and never
//! counted: every cell a camera ray can stop in is one unit wide. The bitwise room test has its
//! boundary at 0 rather than -1 (`X-1>>7` rather than `X>>7`) for the same reason: `X>>7` would
//! make the floor span X in (-1, 128), with a two-unit strip of floor cells along the left wall.
//!
//! [`Scene::scaled`] grows the same scene by a whole factor `k` in cells per unit: every
//! coordinate is multiplied by `k`, while cells stay one unit and steps stay at most one cell,
//! so the surfaces get `k²` times more cells and the camera `k` times the resolution.

/// A point or a vector: `[X, Y, Z]`, Y pointing down, Z away from the camera.
pub type Vec3 = [f64; 3];

/// The dweet's canvas width in pixels (`c.width&=8320` gives 128).
pub const DWEET_WIDTH: u32 = 128;
/// Rows the dweet draws: `i` runs from 8319 down to 0 and `Y=i>>7`, so 65 rows of 128.
pub const DWEET_ROWS: u32 = 65;
/// The largest scale: 1920 pixels wide, the site's full canvas.
pub const MAX_SCALE: u32 = 15;

/// An axis-aligned open box `(lo, hi)` on each axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Low corner (exclusive).
    pub lo: Vec3,
    /// High corner (exclusive).
    pub hi: Vec3,
}

impl Aabb {
    /// True when `p` is strictly inside on every axis.
    #[inline]
    pub fn contains(&self, p: Vec3) -> bool {
        // `&`, not `&&`: six comparisons and no branch (a photon's position is random, so
        // each branch of a short-circuit would be guessed wrong half the time).
        (p[0] > self.lo[0])
            & (p[0] < self.hi[0])
            & (p[1] > self.lo[1])
            & (p[1] < self.hi[1])
            & (p[2] > self.lo[2])
            & (p[2] < self.hi[2])
    }

    fn scaled(&self, k: f64) -> Aabb {
        Aabb {
            lo: self.lo.map(|v| v * k),
            hi: self.hi.map(|v| v * k),
        }
    }
}

/// The room, its block, its light and its camera, at some scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scene {
    /// Cells per dweet unit (1 for the dweet itself).
    pub scale: u32,
    /// The air inside the room; everything outside it is solid.
    pub room: Aabb,
    /// The solid block standing on the floor.
    pub block: Aabb,
    /// Where every photon starts.
    pub light: Vec3,
    /// The camera's eye.
    pub eye: Vec3,
    /// Image width in pixels (128 × scale).
    pub width: u32,
    /// Image rows drawn (65 × scale).
    pub rows: u32,
}

impl Scene {
    /// The dweet's own scene, at one cell per unit.
    pub fn dweet() -> Scene {
        Scene {
            scale: 1,
            room: Aabb {
                lo: [0.0, 0.0, 0.0],
                hi: [129.0, 65.0, 129.0],
            },
            block: Aabb {
                lo: [39.0, 39.0, 55.0],
                hi: [72.0, 72.0, 88.0],
            },
            light: [88.0, 12.0, 64.0],
            eye: [64.0, 32.0, 0.5],
            width: DWEET_WIDTH,
            rows: DWEET_ROWS,
        }
    }

    /// The dweet's scene grown `k` times (1..=[`MAX_SCALE`]); `None` outside that range.
    pub fn scaled(k: u32) -> Option<Scene> {
        if !(1..=MAX_SCALE).contains(&k) {
            return None;
        }
        let d = Scene::dweet();
        let kf = k as f64;
        Some(Scene {
            scale: k,
            room: d.room.scaled(kf),
            block: d.block.scaled(kf),
            light: d.light.map(|v| v * kf),
            eye: [d.eye[0] * kf, d.eye[1] * kf, d.eye[2]],
            width: DWEET_WIDTH * k,
            rows: DWEET_ROWS * k,
        })
    }

    /// The largest side of a [`Scene::boxed`] room, in cells.
    pub const MAX_BOX: u32 = 1 << 16;

    /// An empty cubic room of `n` cells per side (1..=[`Scene::MAX_BOX`]), for the edge cases:
    /// air (0, n)³, no block, the light at its centre and the eye at the middle of its front
    /// wall, seen by the dweet's 128 × 65 camera. Not the dweet's scene, so the solid test is the
    /// float one ([`Scene::solid`]). `None` outside that range.
    pub fn boxed(n: u32) -> Option<Scene> {
        if !(1..=Self::MAX_BOX).contains(&n) {
            return None;
        }
        let h = n as f64 / 2.0;
        Some(Scene {
            scale: 1,
            room: Aabb {
                lo: [0.0; 3],
                hi: [n as f64; 3],
            },
            // An empty box: nothing is strictly inside (0, 0).
            block: Aabb {
                lo: [0.0; 3],
                hi: [0.0; 3],
            },
            light: [h; 3],
            eye: [h, h, 0.5f64.min(h)],
            width: DWEET_WIDTH,
            rows: DWEET_ROWS,
        })
    }

    /// True for the dweet's own scene (scale 1), the one [`solid_js`] describes.
    pub fn is_dweet(&self) -> bool {
        *self == Scene::dweet()
    }

    /// Inside a surface: outside the room's air, or inside the block (float comparisons).
    #[inline]
    pub fn solid(&self, p: Vec3) -> bool {
        !self.room.contains(p) | self.block.contains(p)
    }

    /// The bounds of the cells photons can reach with at most `depth` units of penetration,
    /// as inclusive key ranges `[~X, ~Y, ~Z]` (keys run the other way: ~X = -trunc(X)-1).
    pub fn key_bounds(&self, depth: f64) -> ([i32; 3], [i32; 3]) {
        let lo = self.room.lo.map(|v| v - depth - 1.0);
        let hi = self.room.hi.map(|v| v + depth + 1.0);
        let mut klo = [0; 3];
        let mut khi = [0; 3];
        for a in 0..3 {
            // ~ is decreasing: the high coordinate gives the low key.
            klo[a] = !(hi[a] as i32);
            khi[a] = !(lo[a] as i32);
        }
        (klo, khi)
    }
}

/// The dweet's own solid test, `(X-1|Z-1)>>7|Y-1>>6||!((X-40|Z-56)>>5|Y-40>>5)`, with
/// ToInt32 on every operand as JavaScript does it.
#[inline]
pub fn solid_js(p: Vec3) -> bool {
    let i = super::march::to_int32;
    let [x, y, z] = p;
    let room = ((i(x - 1.0) | i(z - 1.0)) >> 7) | (i(y - 1.0) >> 6);
    room != 0 || ((i(x - 40.0) | i(z - 56.0)) >> 5 | (i(y - 40.0) >> 5)) == 0
}

/// [`solid_js`] by float comparisons: the same answer for every point, faster.
///
/// For |v| < 2^31, ToInt32 is truncation, and `trunc(v) >> k == 0` exactly when
/// `-1 < v < 2^k`; `(a | b) >> k` is `(a >> k) | (b >> k)`. So the room's air is
/// `-1 < X-1 < 128`, `-1 < Y-1 < 64`, `-1 < Z-1 < 128` and the block is `-1 < X-40 < 32`,
/// `-1 < Y-40 < 32`, `-1 < Z-56 < 32`, each difference computed in f64 as the JavaScript does.
/// A point that is not in the air by that test and has a coordinate that is NaN or 2^31 or
/// more away (where ToInt32 wraps) goes to [`solid_js`] itself.
#[inline(always)]
pub fn solid_js_fast(p: Vec3) -> bool {
    let [x, y, z] = p;
    let within = |v: f64, k: f64| (v > -1.0) & (v < k);
    let room = within(x - 1.0, 128.0) & within(y - 1.0, 64.0) & within(z - 1.0, 128.0);
    if room {
        within(x - 40.0, 32.0) & within(y - 40.0, 32.0) & within(z - 56.0, 32.0)
    } else if p.iter().all(|v| v.abs() < 2147483000.0) {
        true
    } else {
        solid_js(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn js_test_matches_the_boxes() {
        let s = Scene::dweet();
        // A deterministic sweep over the room and beyond, on a grid that hits every boundary.
        let mut checked = 0;
        for xi in -40..560 {
            for yi in -20..300 {
                let x = xi as f64 * 0.25 - 3.1;
                let y = yi as f64 * 0.25 - 2.05;
                for z in [
                    -1.5, -0.5, 0.0, 0.5, 54.9, 55.0, 55.1, 60.0, 88.0, 128.9, 129.0,
                ] {
                    let p = [x, y, z];
                    assert_eq!(solid_js(p), s.solid(p), "{p:?}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 1_000_000);
        // Exact boundaries, as the camera's dyadic steps land on them.
        assert!(solid_js([0.0, 10.0, 10.0]) && !solid_js([0.0001, 10.0, 10.0]));
        assert!(solid_js([39.5, 39.5, 55.5]) && !solid_js([39.0, 39.5, 55.5]));
        assert!(solid_js([10.0, 65.0, 10.0]) && !solid_js([10.0, 64.99, 10.0]));
        assert!(!s.solid(s.light) && !s.solid(s.eye));
    }

    #[test]
    fn fast_js_test_is_the_js_test() {
        let mut s = 0x1234_5678_9abc_def0u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let specials = [
            -1.0,
            -0.5,
            0.0,
            1.0,
            39.0,
            40.0,
            55.0,
            56.0,
            64.0,
            65.0,
            71.0,
            72.0,
            87.0,
            88.0,
            128.0,
            129.0,
            2147483647.0,
            2147483648.0,
            4294967297.5,
            -2147483649.0,
            1e300,
            f64::NAN,
            f64::INFINITY,
        ];
        for _ in 0..2_000_000 {
            let r = next();
            let coord = |k: u32| -> f64 {
                let bits = (r >> (k * 16)) & 0xFFFF;
                match bits % 8 {
                    0 => specials[(bits >> 3) as usize % specials.len()],
                    1 => {
                        let b = specials[(bits >> 3) as usize % 20];
                        // The floats right next to a boundary.
                        f64::from_bits(b.to_bits().wrapping_add((bits >> 8) % 3).wrapping_sub(1))
                    }
                    _ => (bits as f64 / 65536.0) * 150.0 - 10.0,
                }
            };
            let p = [coord(0), coord(1), coord(2)];
            assert_eq!(solid_js_fast(p), solid_js(p), "{p:?}");
        }
    }

    #[test]
    fn scaled_scene() {
        let s = Scene::scaled(15).unwrap();
        assert_eq!((s.width, s.rows), (1920, 975));
        assert_eq!(s.light, [88.0 * 15.0, 180.0, 960.0]);
        assert!(Scene::scaled(0).is_none() && Scene::scaled(16).is_none());
        assert_eq!(Scene::scaled(1).unwrap(), Scene::dweet());
        assert!(Scene::dweet().is_dweet() && !Scene::scaled(2).unwrap().is_dweet());
        let b = Scene::boxed(1).unwrap();
        assert!(!b.is_dweet() && !b.solid(b.light) && !b.solid(b.eye));
        assert!(b.solid([0.5, 0.5, 1.0]) && b.solid([0.5, -0.01, 0.5]));
        assert!(Scene::boxed(0).is_none() && Scene::boxed(Scene::MAX_BOX + 1).is_none());
        let (lo, hi) = Scene::dweet().key_bounds(2.0);
        assert_eq!(lo[0], !(132));
        assert_eq!(hi[0], !(-3));
    }
}
