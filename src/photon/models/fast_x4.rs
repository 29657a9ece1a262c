//! The fast model four photons at a time, in AVX2 lanes: [`fast`](super::fast)'s arithmetic,
//! operation for operation, on four photons side by side.
//!
//! **Why.** One photon of [`fast`](super::fast) is a chain of dependent operations with a
//! branch at every turn that nothing can predict (block or wall, rattle or escape, the sphere's
//! rejection). On one core it ran at about 250 ns a photon, mostly waiting. Four independent
//! photons in the four f64 lanes of an AVX2 register have no branches between them: every
//! lane's choice becomes a mask and a blend.
//!
//! **How.** Each lane holds one photon in one of three phases, and every pass over the lanes
//! does the same two things, masked:
//! 1. *Directions.* A lane that was just refilled with a new photon (`fresh`) or that has
//!    just landed inside a surface (`landed`) draws a unit vector from its own xoshiro256++
//!    stream (the rejection loop runs until every such lane has accepted; a lane draws only
//!    while it has not). A fresh lane then draws its emission depth and starts at
//!    `light + d·u`; a landed lane takes its rattle step `q + s`, and either lands again (one
//!    more rattle) or is in the air.
//! 2. *Flights.* Every lane in the air takes its flight in closed form
//!    ([`fast::first_landing`](super::fast::first_landing), with the same rounding checks).
//!
//! Between passes, plain Rust does the bookkeeping: it writes the landing cells, retires the
//! photons that were absorbed or capped, and refills their lanes with the next photon index.
//!
//! **What is the same.** Each photon draws exactly its own numbers in its own order, and every
//! value is computed by the same IEEE operations as in `fast` (no fused multiply-adds; `min`
//! and `max` keep Rust's rule that a NaN operand gives the other one; the 53-bit conversion of
//! a random word is exact), so every photon lands in the same cells and takes the same steps.
//! Only the order of the landings in the output differs, which the map does not see. Tested
//! against `fast` over 60 000 photons at two scales: the same sorted landings, steps and caps.
//!
//! Used for `--model fast` when the CPU has AVX2 (checked at run time); otherwise `fast`'s own
//! photon-by-photon loop runs.

use super::fast::Tally;
use super::PhotonRng;
use crate::photon::map::{Batch, GridIndex};
use crate::photon::march::{cell_of, Cell, Limits};
use crate::photon::scene::Scene;
use std::arch::x86_64::*;

/// Photons per call of the lane loop.
const CHUNK: u64 = 4096;

/// Whether this CPU can run [`trace_range`] (AVX2).
pub fn available() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

/// Traces photons `from..to` of the fast model four at a time, pushing the cell of every
/// landing onto `hits` (in lane order, not photon order). `None` when the CPU lacks AVX2: the
/// caller runs [`fast::trace_range`](super::fast::trace_range) instead.
pub fn trace_range(
    scene: &Scene,
    seed: u64,
    from: u64,
    to: u64,
    limits: Limits,
    hits: &mut Vec<Cell>,
) -> Option<Tally> {
    chunked(scene, seed, from, to, limits, &mut Out::Cells(hits))
}

/// [`trace_range`] for a dense grid: the landings go straight into `out` as the grid's indices
/// (what [`CellMap::prepare`](crate::photon::map::CellMap::prepare) would make of their cells),
/// with the cells outside the grid, if any, in `out.cells`.
pub fn trace_range_indexed(
    scene: &Scene,
    seed: u64,
    from: u64,
    to: u64,
    limits: Limits,
    grid: GridIndex,
    out: &mut Batch,
) -> Option<Tally> {
    chunked(scene, seed, from, to, limits, &mut Out::Grid(grid, out))
}

/// Where the landings go.
enum Out<'a> {
    Cells(&'a mut Vec<Cell>),
    Grid(GridIndex, &'a mut Batch),
}

impl Out<'_> {
    /// One landing, the plain way.
    fn push(&mut self, c: Cell) {
        match self {
            Out::Cells(v) => v.push(c),
            Out::Grid(g, b) => match g.index(c) {
                Some(i) => b.indices.push(i),
                None => b.cells.push(c),
            },
        }
    }
}

fn chunked(
    scene: &Scene,
    seed: u64,
    from: u64,
    to: u64,
    limits: Limits,
    out: &mut Out,
) -> Option<Tally> {
    if !available() {
        return None;
    }
    let mut tally = Tally::default();
    // In chunks, so the table of seeds stays small (and in cache) whatever the range.
    for start in (from..to).step_by(CHUNK as usize) {
        // SAFETY: the CPU has AVX2, checked just above.
        let t = unsafe { run(scene, seed, start, to.min(start + CHUNK), limits, out) };
        tally.steps += t.steps;
        tally.capped += t.capped;
    }
    Some(tally)
}

/// Appends the lanes of `bits` of four values to `v`, in lane order, without a branch per lane.
#[inline]
fn compress<T: Copy>(v: &mut Vec<T>, vals: [T; 4], bits: i32) {
    v.reserve(4);
    let len = v.len();
    let spare = v.spare_capacity_mut();
    let mut j = 0;
    for (i, x) in vals.into_iter().enumerate() {
        spare[j].write(x);
        j += (bits >> i) as usize & 1;
    }
    // SAFETY: the first `j` spare slots were written just above.
    unsafe { v.set_len(len + j) };
}

/// `[f(0), f(1), f(2)]`, written out (a closure here would not be inlined into the AVX2 code).
macro_rules! three {
    (|$a:ident| $e:expr) => {
        [
            {
                let $a = 0;
                $e
            },
            {
                let $a = 1;
                $e
            },
            {
                let $a = 2;
                $e
            },
        ]
    };
}

pub(super) use three;

/// Four f64 lanes in memory, aligned for AVX loads.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(32))]
pub(super) struct F4(pub(super) [f64; 4]);

/// Four u64 lanes in memory.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C, align(32))]
struct U4([u64; 4]);

#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn store(v: &mut F4, x: __m256d) {
    // SAFETY: as in `load`.
    unsafe { _mm256_store_pd(v.0.as_mut_ptr(), x) }
}

#[inline]
#[target_feature(enable = "avx2")]
fn store_u(v: &mut U4, x: __m256i) {
    // SAFETY: as in `load_u`.
    unsafe { _mm256_store_si256(v.0.as_mut_ptr() as *mut __m256i, x) }
}

/// `m ? a : b` per lane.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn pick(m: __m256d, a: __m256d, b: __m256d) -> __m256d {
    _mm256_blendv_pd(b, a, m)
}

/// Rust's `f64::min` per lane: a NaN operand gives the other one.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn min(a: __m256d, b: __m256d) -> __m256d {
    // minpd gives its second operand when either is NaN: right for a NaN `a`, and fixed up
    // here for a NaN `b`.
    pick(_mm256_cmp_pd(b, b, _CMP_UNORD_Q), a, _mm256_min_pd(a, b))
}

/// Rust's `f64::max` per lane.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn max(a: __m256d, b: __m256d) -> __m256d {
    pick(_mm256_cmp_pd(b, b, _CMP_UNORD_Q), a, _mm256_max_pd(a, b))
}

#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn splat(v: f64) -> __m256d {
    _mm256_set1_pd(v)
}

#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn any(m: __m256d) -> bool {
    _mm256_movemask_pd(m) != 0
}

/// The next word of each lane's xoshiro256++ ([`PhotonRng::next_u64`]); the state moves on
/// only in the lanes of `m`.
#[inline]
#[target_feature(enable = "avx2")]
fn next_u64(s: &mut [__m256i; 4], m: __m256d) -> __m256i {
    let [s0, s1, s2, s3] = *s;
    let out = _mm256_add_epi64(
        _mm256_or_si256(
            _mm256_slli_epi64::<23>(_mm256_add_epi64(s0, s3)),
            _mm256_srli_epi64::<41>(_mm256_add_epi64(s0, s3)),
        ),
        s0,
    );
    let t = _mm256_slli_epi64::<17>(s1);
    let n2 = _mm256_xor_si256(s2, s0);
    let n3 = _mm256_xor_si256(s3, s1);
    let n1 = _mm256_xor_si256(s1, n2);
    let n0 = _mm256_xor_si256(s0, n3);
    let n2 = _mm256_xor_si256(n2, t);
    let n3 = _mm256_or_si256(_mm256_slli_epi64::<45>(n3), _mm256_srli_epi64::<19>(n3));
    let mi = _mm256_castpd_si256(m);
    *s = [
        _mm256_blendv_epi8(s0, n0, mi),
        _mm256_blendv_epi8(s1, n1, mi),
        _mm256_blendv_epi8(s2, n2, mi),
        _mm256_blendv_epi8(s3, n3, mi),
    ];
    out
}

/// [`PhotonRng::unit`] per lane: `(w >> 11)` as f64, exactly (in two exact halves, since AVX2
/// has no 64-bit integer conversion), times 2⁻⁵³.
#[inline]
#[target_feature(enable = "avx2")]
fn unit(s: &mut [__m256i; 4], m: __m256d) -> __m256d {
    let v = _mm256_srli_epi64::<11>(next_u64(s, m));
    let magic = _mm256_set1_epi64x(0x4330_0000_0000_0000); // 2^52 as f64 bits
    let two52 = splat(4503599627370496.0);
    let lo = _mm256_and_si256(v, _mm256_set1_epi64x(0xFFFF_FFFF));
    let lo = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(lo, magic)), two52);
    let hi = _mm256_srli_epi64::<32>(v);
    let hi = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(hi, magic)), two52);
    let whole = _mm256_add_pd(_mm256_mul_pd(hi, splat(4294967296.0)), lo);
    _mm256_mul_pd(whole, splat(1.0 / (1u64 << 53) as f64))
}

/// [`PhotonRng::signed`] per lane.
#[inline]
#[target_feature(enable = "avx2")]
fn signed(s: &mut [__m256i; 4], m: __m256d) -> __m256d {
    _mm256_sub_pd(_mm256_mul_pd(unit(s, m), splat(2.0)), splat(1.0))
}

/// [`PhotonRng::sphere`] for the lanes of `need` (Marsaglia's method, the same 64-draw cap and
/// rim fallback); the other lanes draw nothing and get a meaningless vector.
#[inline]
#[target_feature(enable = "avx2")]
fn sphere(s: &mut [__m256i; 4], need: __m256d) -> [__m256d; 3] {
    let one = splat(1.0);
    let (mut x, mut y, mut ss) = (splat(0.0), splat(0.0), one);
    let mut pending = need;
    // The first round without asking whether any lane needs it (nearly always one does).
    for round in 0..64 {
        if round >= 1 && !any(pending) {
            break;
        }
        let (a, b) = (signed(s, pending), signed(s, pending));
        let t = _mm256_add_pd(_mm256_mul_pd(a, a), _mm256_mul_pd(b, b));
        x = pick(pending, a, x);
        y = pick(pending, b, y);
        ss = pick(pending, t, ss);
        pending = _mm256_andnot_pd(_mm256_cmp_pd(t, one, _CMP_LT_OQ), pending);
    }
    if any(pending) {
        let r = _mm256_sqrt_pd(ss);
        x = pick(pending, _mm256_div_pd(x, r), x);
        y = pick(pending, _mm256_div_pd(y, r), y);
        ss = pick(pending, one, ss);
    }
    let k = _mm256_mul_pd(splat(2.0), _mm256_sqrt_pd(_mm256_sub_pd(one, ss)));
    [
        _mm256_mul_pd(x, k),
        _mm256_mul_pd(y, k),
        _mm256_sub_pd(one, _mm256_mul_pd(splat(2.0), ss)),
    ]
}

/// The scene's boxes as lane constants.
#[derive(Clone, Copy)]
pub(super) struct Boxes {
    room: [[__m256d; 3]; 2],
    block: [[__m256d; 3]; 2],
}

impl Boxes {
    /// The boxes of `scene`.
    #[inline]
    #[target_feature(enable = "avx2")]
    pub(super) fn of(scene: &Scene) -> Boxes {
        Boxes {
            room: [
                three!(|a| splat(scene.room.lo[a])),
                three!(|a| splat(scene.room.hi[a])),
            ],
            block: [
                three!(|a| splat(scene.block.lo[a])),
                three!(|a| splat(scene.block.hi[a])),
            ],
        }
    }
}

/// Strictly inside a box on every axis (a NaN coordinate is not).
#[inline]
#[target_feature(enable = "avx2")]
fn inside(p: &[__m256d; 3], b: &[[__m256d; 3]; 2]) -> __m256d {
    let mut m = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    for a in 0..3 {
        m = _mm256_and_pd(m, _mm256_cmp_pd(p[a], b[0][a], _CMP_GT_OQ));
        m = _mm256_and_pd(m, _mm256_cmp_pd(p[a], b[1][a], _CMP_LT_OQ));
    }
    m
}

/// [`Scene::solid`] per lane.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn solid(p: &[__m256d; 3], bx: &Boxes) -> __m256d {
    _mm256_or_pd(
        _mm256_andnot_pd(
            inside(p, &bx.room),
            _mm256_castsi256_pd(_mm256_set1_epi64x(-1)),
        ),
        inside(p, &bx.block),
    )
}

/// [`fast::first_landing`](super::fast::first_landing) per lane.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn first_landing(p: &[__m256d; 3], inv: &[__m256d; 3], bx: &Boxes) -> __m256d {
    let mut exit = splat(f64::INFINITY);
    let (mut near, mut far) = (splat(f64::NEG_INFINITY), splat(f64::INFINITY));
    for a in 0..3 {
        let r0 = _mm256_mul_pd(_mm256_sub_pd(bx.room[0][a], p[a]), inv[a]);
        let r1 = _mm256_mul_pd(_mm256_sub_pd(bx.room[1][a], p[a]), inv[a]);
        exit = min(exit, max(r0, r1));
        let b0 = _mm256_mul_pd(_mm256_sub_pd(bx.block[0][a], p[a]), inv[a]);
        let b1 = _mm256_mul_pd(_mm256_sub_pd(bx.block[1][a], p[a]), inv[a]);
        near = max(near, min(b0, b1));
        far = min(far, max(b0, b1));
    }
    let one = splat(1.0);
    let leave = max(
        _mm256_round_pd::<{ _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC }>(exit),
        one,
    );
    let fl = _mm256_round_pd::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(near);
    let enter = max(_mm256_add_pd(fl, one), one);
    let first = _mm256_and_pd(
        _mm256_cmp_pd(enter, far, _CMP_LT_OQ),
        _mm256_cmp_pd(enter, leave, _CMP_LT_OQ),
    );
    pick(first, enter, leave)
}

/// One flight per lane of `air`, as [`fast::fly`](super::fast::fly) takes it: the whole steps
/// `k` to the first landing in closed form for a lane `in_air` (else one step), the cap, and
/// the rounding check that steps back when `p + (k−1)·s` is already solid. Shared by the fast
/// and chains lanes.
#[derive(Clone, Copy)]
pub(super) struct Flight {
    /// Lanes whose flight would pass the step cap (they do not move).
    pub capped: __m256d,
    /// Lanes whose flight ends in the air (a rounding case): they fly on from `q`.
    pub through: __m256d,
    /// Lanes that land, at `q`.
    pub land: __m256d,
    /// The steps taken, for the lanes that move.
    pub k: __m256d,
    /// Where they are after them.
    pub q: [__m256d; 3],
}

#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn flight(
    p: &[__m256d; 3],
    s: &[__m256d; 3],
    steps: __m256d,
    in_air: __m256d,
    air: __m256d,
    max_steps: __m256d,
    bx: &Boxes,
) -> Flight {
    let one = splat(1.0);
    let inv = three!(|a| _mm256_div_pd(one, s[a]));
    let k = pick(in_air, first_landing(p, &inv, bx), one);
    let fits = _mm256_cmp_pd(k, _mm256_sub_pd(max_steps, steps), _CMP_LE_OQ);
    let go = _mm256_and_pd(air, fits);
    let q = advance(p, s, k);
    let lands = solid(&q, bx);
    let land = _mm256_and_pd(go, lands);
    let k1 = _mm256_sub_pd(k, one);
    let before = advance(p, s, k1);
    let back = _mm256_and_pd(
        _mm256_and_pd(land, _mm256_cmp_pd(k, one, _CMP_GT_OQ)),
        solid(&before, bx),
    );
    Flight {
        capped: _mm256_andnot_pd(fits, air),
        through: _mm256_andnot_pd(lands, go),
        land,
        k: pick(back, k1, k),
        q: pick3(back, &before, &q),
    }
}

/// `p + k·s` per lane and axis.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn advance(p: &[__m256d; 3], s: &[__m256d; 3], k: __m256d) -> [__m256d; 3] {
    three!(|a| _mm256_add_pd(p[a], _mm256_mul_pd(k, s[a])))
}

#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn pick3(m: __m256d, a: &[__m256d; 3], b: &[__m256d; 3]) -> [__m256d; 3] {
    three!(|i| pick(m, a[i], b[i]))
}

/// Each mask `m` of four lanes, as the rank of every lane among the lanes of `m` (how many
/// lanes of `m` come before it): where a refilled lane finds its new photon.
#[repr(C, align(32))]
struct Ranks([[i64; 4]; 16]);

static RANKS: Ranks = {
    let mut t = [[0i64; 4]; 16];
    let mut m = 0;
    while m < 16 {
        let mut i = 0;
        while i < 4 {
            t[m][i] = (m & ((1 << i) - 1)).count_ones() as i64;
            i += 1;
        }
        m += 1;
    }
    Ranks(t)
};

/// The lane loop (see the module comment).
#[target_feature(enable = "avx2")]
fn run(scene: &Scene, seed: u64, from: u64, to: u64, limits: Limits, out: &mut Out) -> Tally {
    if from >= to {
        return Tally::default();
    }
    let bx = Boxes::of(scene);
    let light = three!(|a| splat(scene.light[a]));
    let (max_steps, rattles) = (splat(limits.max_steps as f64), splat(limits.rattles as f64));
    let all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    let (one, zero) = (splat(1.0), splat(0.0));

    // Every photon's seeded stream first: independent work the CPU overlaps, and the lane loop
    // then takes a new photon's state with one gather per word.
    let n = (to - from) as usize;
    let seeds: Vec<[u64; 4]> = (from..to).map(|i| PhotonRng::new(seed, i).0).collect();

    // Lanes 0..min(n, 4) start with photons 0..; the rest are empty from the start.
    let first = _mm256_set_epi64x(3, 2, 1, 0);
    let total = _mm256_set1_epi64x(n as i64);
    let mut fresh = _mm256_castsi256_pd(_mm256_cmpgt_epi64(total, first));
    let mut live = fresh;
    let mut next = 4usize.min(n) as i64;
    let mut rng = [_mm256_setzero_si256(); 4];
    gather(&mut rng, &seeds, first, fresh);
    let (mut landed, mut flying, mut in_air) = (zero, zero, zero);
    let mut p = [zero; 3];
    let mut s = [zero; 3];
    let (mut steps, mut rattle) = (zero, zero);
    let (mut steps_sum, mut capped_sum) = (zero, _mm256_setzero_si256());
    let mut cells = [[0i32; 4]; 3];

    while any(live) {
        // 1. Directions: emission for fresh lanes, a rattle step for landed ones.
        let need = _mm256_or_pd(fresh, landed);
        let d = sphere(&mut rng, need);
        let u = unit(&mut rng, fresh);
        let start = three!(|a| _mm256_add_pd(light[a], _mm256_mul_pd(d[a], u)));
        let step = three!(|a| _mm256_add_pd(p[a], d[a]));
        p = pick3(fresh, &start, &pick3(landed, &step, &p));
        s = pick3(need, &d, &s);
        steps = pick(
            fresh,
            zero,
            _mm256_add_pd(steps, _mm256_and_pd(landed, one)),
        );
        let inside_now = solid(&p, &bx);
        // A fresh photon starting inside a surface takes one plain step first (fast's rule).
        in_air = pick(fresh, _mm256_andnot_pd(inside_now, all), in_air);
        let rattled = _mm256_and_pd(landed, inside_now);
        rattle = _mm256_add_pd(rattle, _mm256_and_pd(rattled, one));
        let escaped = _mm256_andnot_pd(inside_now, landed);
        in_air = _mm256_or_pd(in_air, escaped);
        let air = _mm256_or_pd(_mm256_or_pd(fresh, escaped), flying);

        // 2. Flights for every lane in the air.
        let Flight {
            capped,
            through,
            land,
            k: kf,
            q: qf,
        } = flight(&p, &s, steps, in_air, air, max_steps, &bx);
        in_air = _mm256_or_pd(in_air, air);
        let moved = _mm256_or_pd(through, land);
        steps = _mm256_add_pd(steps, _mm256_and_pd(moved, kf));
        p = pick3(moved, &qf, &p);
        rattle = pick(land, one, rattle);

        // 3. Landings: their cells, in lane order, with no branch per lane.
        let hit = _mm256_or_pd(rattled, land);
        let hit_bits = _mm256_movemask_pd(hit);
        let far = _mm256_cmp_pd(
            _mm256_max_pd(_mm256_max_pd(abs(p[0]), abs(p[1])), abs(p[2])),
            splat(2147483648.0),
            _CMP_NLT_UQ,
        );
        if hit_bits != 0 {
            if any(_mm256_and_pd(hit, far)) {
                // Past i32 (or NaN): ToInt32's wrapping, the scalar way.
                let mut at = [F4::default(), F4::default(), F4::default()];
                for a in 0..3 {
                    store(&mut at[a], p[a]);
                }
                for i in (0..4).filter(|i| hit_bits & (1 << i) != 0) {
                    out.push(cell_of([at[0].0[i], at[1].0[i], at[2].0[i]]));
                }
            } else {
                let key = three!(|a| _mm_xor_si128(_mm256_cvttpd_epi32(p[a]), _mm_set1_epi32(-1)));
                match out {
                    Out::Cells(v) => {
                        for a in 0..3 {
                            // SAFETY: `cells[a]` is four i32s.
                            unsafe {
                                _mm_storeu_si128(cells[a].as_mut_ptr() as *mut __m128i, key[a])
                            };
                        }
                        let c = |i: usize| [cells[0][i], cells[1][i], cells[2][i]];
                        compress(v, [c(0), c(1), c(2), c(3)], hit_bits);
                    }
                    Out::Grid(g, b) => {
                        // The grid's index, as GridIndex::index computes it, when every
                        // landing is inside the grid; the plain way otherwise.
                        let flip = _mm_set1_epi32(i32::MIN);
                        let mut inside = _mm_set1_epi32(-1);
                        let off = three!(|a| _mm_sub_epi32(key[a], _mm_set1_epi32(g.lo[a])));
                        for a in 0..3 {
                            let lt = _mm_cmplt_epi32(
                                _mm_xor_si128(off[a], flip),
                                _mm_xor_si128(_mm_set1_epi32(g.dims[a] as i32), flip),
                            );
                            inside = _mm_and_si128(inside, lt);
                        }
                        let all_in = _mm_movemask_ps(_mm_castsi128_ps(inside)) & hit_bits;
                        if all_in == hit_bits {
                            let dx = _mm_set1_epi32(g.dims[0] as i32);
                            let dy = _mm_set1_epi32(g.dims[1] as i32);
                            let zy = _mm_add_epi32(_mm_mullo_epi32(off[2], dy), off[1]);
                            let idx = _mm_add_epi32(_mm_mullo_epi32(zy, dx), off[0]);
                            let mut v = [0u32; 4];
                            // SAFETY: `v` is four u32s.
                            unsafe { _mm_storeu_si128(v.as_mut_ptr() as *mut __m128i, idx) };
                            compress(&mut b.indices, v, hit_bits);
                        } else {
                            for a in 0..3 {
                                // SAFETY: `cells[a]` is four i32s.
                                unsafe {
                                    _mm_storeu_si128(cells[a].as_mut_ptr() as *mut __m128i, key[a])
                                };
                            }
                            for i in (0..4).filter(|i| hit_bits & (1 << i) != 0) {
                                out.push([cells[0][i], cells[1][i], cells[2][i]]);
                            }
                        }
                    }
                }
            }
        }

        // 4. Ends: absorbed after too many rattles, or capped; the tallies.
        let absorbed = _mm256_and_pd(hit, _mm256_cmp_pd(rattle, rattles, _CMP_GT_OQ));
        let worn = _mm256_andnot_pd(
            absorbed,
            _mm256_and_pd(hit, _mm256_cmp_pd(steps, max_steps, _CMP_GE_OQ)),
        );
        let done = _mm256_or_pd(_mm256_or_pd(capped, absorbed), worn);
        steps_sum = _mm256_add_pd(
            steps_sum,
            _mm256_and_pd(done, pick(capped, max_steps, steps)),
        );
        capped_sum = _mm256_sub_epi64(capped_sum, _mm256_castpd_si256(_mm256_or_pd(capped, worn)));
        landed = _mm256_andnot_pd(done, hit);
        flying = through;

        // 5. Refills: each finished lane takes the next photon, in lane order.
        let done_bits = _mm256_movemask_pd(done);
        // SAFETY: RANKS is aligned and `done_bits` < 16.
        let rank =
            unsafe { _mm256_load_si256(RANKS.0[done_bits as usize].as_ptr() as *const __m256i) };
        let at = _mm256_add_epi64(_mm256_set1_epi64x(next), rank);
        let more = _mm256_castsi256_pd(_mm256_cmpgt_epi64(total, at));
        fresh = _mm256_and_pd(done, more);
        live = _mm256_andnot_pd(_mm256_andnot_pd(more, done), live);
        next += done_bits.count_ones() as i64;
        if any(fresh) {
            gather(&mut rng, &seeds, at, fresh);
        }
    }
    let (mut st, mut ca) = (F4::default(), U4::default());
    store(&mut st, steps_sum);
    store_u(&mut ca, capped_sum);
    Tally {
        steps: st.0.iter().map(|&v| v as u64).sum(),
        capped: ca.0.iter().sum(),
    }
}

/// Loads the seeded states of photons `at` (indices into `seeds`) into the lanes of `m`.
#[inline]
#[target_feature(enable = "avx2")]
fn gather(rng: &mut [__m256i; 4], seeds: &[[u64; 4]], at: __m256i, m: __m256d) {
    let base = seeds.as_ptr() as *const i64;
    let at = _mm256_slli_epi64::<2>(at);
    let m = _mm256_castpd_si256(m);
    // SAFETY: lanes of `m` index photons below `seeds.len()`, so `at·4 + w` is inside it.
    unsafe {
        rng[0] = _mm256_mask_i64gather_epi64::<8>(rng[0], base, at, m);
        rng[1] = _mm256_mask_i64gather_epi64::<8>(rng[1], base.add(1), at, m);
        rng[2] = _mm256_mask_i64gather_epi64::<8>(rng[2], base.add(2), at, m);
        rng[3] = _mm256_mask_i64gather_epi64::<8>(rng[3], base.add(3), at, m);
    }
}

/// `|v|` per lane.
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn abs(v: __m256d) -> __m256d {
    _mm256_andnot_pd(splat(-0.0), v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photon::models::fast;

    /// Same photons through `fast` and through the lanes: the same landings (sorted), steps
    /// and caps, at the dweet's scale and a larger room, and with more rattles.
    #[test]
    fn lanes_are_fast_exactly() {
        if !available() {
            eprintln!("no AVX2 on this CPU: the lanes never run here");
            return;
        }
        for (scale, rattles, n) in [(1, 1, 40_000), (3, 1, 20_000), (1, 4, 10_000)] {
            let s = Scene::scaled(scale).unwrap();
            let lim = Limits {
                rattles,
                ..Limits::default()
            };
            let (mut a, mut b) = (Vec::new(), Vec::new());
            let ta = fast::trace_range(&s, 7, 100, 100 + n, lim, &mut a);
            let tb = trace_range(&s, 7, 100, 100 + n, lim, &mut b).unwrap();
            assert_eq!(ta, tb, "scale {scale}, rattles {rattles}");
            assert!(a.len() as u64 > n);
            a.sort_unstable();
            b.sort_unstable();
            assert!(
                a == b,
                "landings differ at scale {scale}, rattles {rattles}"
            );
        }
    }

    /// Straight into a grid's indices: what the grid's own `prepare` makes of the cells, also
    /// for a grid too small for some landings (those stay cells).
    #[test]
    fn indices_are_the_grids() {
        use crate::photon::map::{CellMap, DenseGrid};
        if !available() {
            return;
        }
        let s = Scene::dweet();
        let (lo, hi) = s.key_bounds(2.0);
        let small = DenseGrid::new([lo[0] + 40, lo[1], lo[2] + 3], [hi[0], hi[1] - 20, hi[2]]);
        for (grid, outside) in [
            (DenseGrid::new(lo, hi).unwrap(), false),
            (small.unwrap(), true),
        ] {
            let mut cells = Vec::new();
            let ta = fast::trace_range(&s, 4, 0, 20_000, Limits::default(), &mut cells);
            let mut want = grid.prepare(cells);
            let mut got = Batch::default();
            let g = grid.grid_index().unwrap();
            let tb = trace_range_indexed(&s, 4, 0, 20_000, Limits::default(), g, &mut got);
            assert_eq!(Some(ta), tb);
            for b in [&mut want, &mut got] {
                b.indices.sort_unstable();
                b.cells.sort_unstable();
            }
            assert!(want.indices.len() > 10_000, "{}", want.indices.len());
            assert!(got.indices == want.indices);
            assert_eq!(got.cells, want.cells);
            assert_eq!(!want.cells.is_empty(), outside);
        }
    }

    /// Caps: a step cap small enough to stop many photons mid-flight and mid-rattle.
    #[test]
    fn caps_are_fasts() {
        if !available() {
            return;
        }
        let s = Scene::dweet();
        let lim = Limits {
            rattles: 3,
            max_steps: 60,
        };
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let ta = fast::trace_range(&s, 1, 0, 5000, lim, &mut a);
        let tb = trace_range(&s, 1, 0, 5000, lim, &mut b).unwrap();
        assert!(ta.capped > 500, "{ta:?}");
        assert_eq!(ta, tb);
        a.sort_unstable();
        b.sort_unstable();
        assert!(a == b);
    }

    /// A range that is not a multiple of four, and an empty one.
    #[test]
    fn odd_and_empty_ranges() {
        if !available() {
            return;
        }
        let s = Scene::dweet();
        for (from, to) in [(5, 5), (5, 6), (5, 12)] {
            let (mut a, mut b) = (Vec::new(), Vec::new());
            let ta = fast::trace_range(&s, 2, from, to, Limits::default(), &mut a);
            let tb = trace_range(&s, 2, from, to, Limits::default(), &mut b).unwrap();
            assert_eq!(ta, tb);
            a.sort_unstable();
            b.sort_unstable();
            assert_eq!(a, b);
        }
    }
}
