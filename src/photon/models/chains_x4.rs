//! The chains model four chains at a time, in AVX2 lanes: [`chains`](super::chains)'s legs,
//! operation for operation, on four chains side by side, the feedback PRNG's `Math.sin`
//! (fdlibm's, as V8 and Node 20 compute it) included.
//!
//! **Why.** A chain is one long dependency: each landing's step comes from the sine of the
//! landing's X, and the next flight from that step, with a branch at every turn that nothing
//! can predict. Traced one leg at a time, a core spends most of a photon waiting. Four chains
//! in the four f64 lanes of an AVX2 register have no branches between them: every lane's
//! choice is a mask and a blend.
//!
//! **How.** Each lane holds one chain's photon, either flying or landed, and every pass does
//! the same two things, masked:
//! 1. *Flights.* Every flying lane takes its flight in closed form
//!    ([`fast::first_landing`](super::fast::first_landing), the same rounding check, the same
//!    cap), and lands, or passes through (a rounding case) and flies again.
//! 2. *Landings.* Every landed lane writes its cell, turns its step (`a=b, b=z,
//!    z=S(X*1e3+t)*1e4%1`, the sine in lanes), and is absorbed (its second landing in a
//!    row), capped, or takes its rattle step and either lands again or flies.
//!
//! A lane whose photon ended takes its chain's next photon, starting from the step the last
//! one ended with, as the chain does, until the chain has traced its share.
//!
//! **What is the same.** Every value is computed by the IEEE operations of the scalar legs in
//! their order (no fused multiply-adds; `min` and `max` keep Rust's rule for a NaN operand).
//! The sine takes fdlibm's medium range reduction and both of its kernels in lanes, picking by
//! quadrant as fdlibm does; an argument outside that range (or below 32·π/2), or one whose
//! reduction needs fdlibm's third step, is computed by the scalar [`crate::jsmath::sin`]. So each
//! chain gets the same landings in the same order, the same carried step and the same tally
//! as [`chains::trace_interleaved`](super::chains::trace_interleaved), tested over thousands
//! of photons at two scales, with rattles and caps.

use super::chains::{Job, INTERLEAVE};
use super::fast_x4::{
    abs, advance, any, flight, pick, pick3, solid, splat, store, three, Boxes, Flight, F4,
};
use super::replay::FIRST_STEP;
use crate::jsmath::trig_constants::*;
use crate::photon::map::Landings;
use crate::photon::march::{cell_of, Limits};
use crate::photon::scene::Scene;
use std::arch::x86_64::*;

/// Whether this CPU can run [`trace`] (AVX2).
pub fn available() -> bool {
    super::fast_x4::available()
}

/// Traces every job's photons, as [`chains::trace_interleaved`](super::chains::trace_interleaved)
/// does, in the lanes. False (and nothing traced) when the CPU lacks AVX2 or there are more
/// than four jobs: the caller traces them the scalar way.
pub fn trace<L: Landings>(scene: &Scene, jobs: &mut [Job<L>], limits: Limits) -> bool {
    const _: () = assert!(INTERLEAVE == 4);
    if jobs.len() > 4 || !available() {
        return false;
    }
    // SAFETY: the CPU has AVX2, checked just above.
    unsafe { run(scene, jobs, limits) };
    true
}

#[inline]
#[target_feature(enable = "avx2")]
fn load(v: &F4) -> __m256d {
    // SAFETY: F4 is 32-byte aligned and four f64s.
    unsafe { _mm256_load_pd(v.0.as_ptr()) }
}

/// The high 32 bits of each lane, as a 64-bit integer.
#[inline]
#[target_feature(enable = "avx2")]
fn high(v: __m256d) -> __m256i {
    _mm256_srli_epi64::<32>(_mm256_castpd_si256(v))
}

/// 64-bit lanes `a > b`, as a mask.
#[inline]
#[target_feature(enable = "avx2")]
fn gt(a: __m256i, b: i64) -> __m256d {
    _mm256_castsi256_pd(_mm256_cmpgt_epi64(a, _mm256_set1_epi64x(b)))
}

/// 64-bit lanes `a < b`, as a mask.
#[inline]
#[target_feature(enable = "avx2")]
fn lt(a: __m256i, b: i64) -> __m256d {
    _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_set1_epi64x(b), a))
}

/// `Math.sin` per lane, bit for bit [`crate::jsmath::sin`] (fdlibm's `sin`, V8's).
#[inline]
#[target_feature(enable = "avx2")]
pub(super) fn sin(x: __m256d) -> __m256d {
    let sign = splat(-0.0);
    let hx = high(x);
    let ix = _mm256_and_si256(hx, _mm256_set1_epi64x(0x7FFF_FFFF));
    // __ieee754_rem_pio2's medium range, 3π/4 ≤ |x| ≤ 2^19·π: n = round(|x|·2/π), and its
    // first and second steps of reduction.
    let t = abs(x);
    let fnn = _mm256_round_pd::<{ _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC }>(_mm256_add_pd(
        _mm256_mul_pd(t, splat(INVPIO2)),
        splat(0.5),
    ));
    let r = _mm256_sub_pd(t, _mm256_mul_pd(fnn, splat(PIO2_1)));
    let w = _mm256_mul_pd(fnn, splat(PIO2_1T));
    let y = _mm256_sub_pd(r, w);
    let j = _mm256_srli_epi64::<20>(ix);
    let exponent =
        |v| _mm256_and_si256(_mm256_srli_epi64::<20>(high(v)), _mm256_set1_epi64x(0x7FF));
    // The second step, where the first lost more than 16 bits (every |x| past about 2^16).
    let second = gt(_mm256_sub_epi64(j, exponent(y)), 16);
    let r2 = _mm256_sub_pd(r, _mm256_mul_pd(fnn, splat(PIO2_2)));
    let w2 = _mm256_sub_pd(
        _mm256_mul_pd(fnn, splat(PIO2_2T)),
        _mm256_sub_pd(_mm256_sub_pd(r, r2), _mm256_mul_pd(fnn, splat(PIO2_2))),
    );
    let y2 = _mm256_sub_pd(r2, w2);
    let third = _mm256_and_pd(second, gt(_mm256_sub_epi64(j, exponent(y2)), 49));
    let (r, w, y0) = (
        pick(second, r2, r),
        pick(second, w2, w),
        pick(second, y2, y),
    );
    // Outside the medium range, below n = 32 (where fdlibm reads its table of n·π/2), or
    // with a third step: the scalar way.
    let scalar = _mm256_or_pd(
        _mm256_or_pd(lt(ix, 0x4002_D97C), gt(ix, 0x4139_21FB)),
        _mm256_or_pd(_mm256_cmp_pd(fnn, splat(32.0), _CMP_LT_OQ), third),
    );
    let y1 = _mm256_sub_pd(_mm256_sub_pd(r, y0), w);
    // A negative x: -n, -y0, -y1.
    let neg = _mm256_castsi256_pd(_mm256_cmpgt_epi64(
        _mm256_setzero_si256(),
        _mm256_castpd_si256(x),
    ));
    let flip = _mm256_and_pd(neg, sign);
    let (y0, y1) = (_mm256_xor_pd(y0, flip), _mm256_xor_pd(y1, flip));
    let n = _mm256_cvtepi32_epi64(_mm256_cvttpd_epi32(fnn));
    let n = _mm256_sub_epi64(
        _mm256_xor_si256(n, _mm256_castpd_si256(neg)),
        _mm256_castpd_si256(neg),
    );
    // Both kernels; the quadrant picks: sin, cos, -sin, -cos.
    let (ks, kc) = kernels(y0, y1);
    let odd = _mm256_castsi256_pd(_mm256_cmpeq_epi64(
        _mm256_and_si256(n, _mm256_set1_epi64x(1)),
        _mm256_set1_epi64x(1),
    ));
    let half = _mm256_castsi256_pd(_mm256_cmpeq_epi64(
        _mm256_and_si256(n, _mm256_set1_epi64x(2)),
        _mm256_set1_epi64x(2),
    ));
    let v = _mm256_xor_pd(pick(odd, kc, ks), _mm256_and_pd(half, sign));
    if !any(scalar) {
        return v;
    }
    let (mut xs, mut vs) = (F4::default(), F4::default());
    store(&mut xs, x);
    store(&mut vs, v);
    let bits = _mm256_movemask_pd(scalar);
    for i in (0..4).filter(|i| bits & (1 << i) != 0) {
        vs.0[i] = crate::jsmath::sin(xs.0[i]);
    }
    load(&vs)
}

/// fdlibm's `__kernel_sin(x, y, 1)` and `__kernel_cos(x, y)` per lane on [-π/4, π/4].
#[inline]
#[target_feature(enable = "avx2")]
fn kernels(x: __m256d, y: __m256d) -> (__m256d, __m256d) {
    let (add, sub, mul) = (_mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd);
    let ix = _mm256_and_si256(high(x), _mm256_set1_epi64x(0x7FFF_FFFF));
    let z = mul(x, x);
    // sin: x - ((z·(y/2 - v·r) - y) - v·S1)
    let v = mul(z, x);
    let r = add(
        splat(S2),
        mul(
            z,
            add(
                splat(S3),
                mul(z, add(splat(S4), mul(z, add(splat(S5), mul(z, splat(S6)))))),
            ),
        ),
    );
    let ks = sub(
        x,
        sub(
            sub(mul(z, sub(mul(splat(0.5), y), mul(v, r))), y),
            mul(v, splat(S1)),
        ),
    );
    // cos: below 0.3, 1 - (z/2 - (z·r - x·y)); above, (1 - qx) - ((z/2 - qx) - (z·r - x·y)).
    let rc = mul(
        z,
        add(
            splat(C1),
            mul(
                z,
                add(
                    splat(C2),
                    mul(
                        z,
                        add(
                            splat(C3),
                            mul(z, add(splat(C4), mul(z, add(splat(C5), mul(z, splat(C6)))))),
                        ),
                    ),
                ),
            ),
        ),
    );
    let zr = sub(mul(z, rc), mul(x, y));
    let near = sub(splat(1.0), sub(mul(splat(0.5), z), zr));
    let qx_bits = _mm256_slli_epi64::<32>(_mm256_and_si256(
        _mm256_sub_epi64(ix, _mm256_set1_epi64x(0x0020_0000)),
        _mm256_set1_epi64x(0xFFFF_FFFF),
    ));
    let qx = pick(
        gt(ix, 0x3FE9_0000),
        splat(0.28125),
        _mm256_castsi256_pd(qx_bits),
    );
    let far = sub(sub(splat(1.0), qx), sub(sub(mul(splat(0.5), z), qx), zr));
    let kc = pick(lt(ix, 0x3FD3_3333), near, far);
    // |x| < 2^-27: x and 1 (fdlibm's early returns).
    let tiny = lt(ix, 0x3E40_0000);
    (pick(tiny, x, ks), pick(tiny, splat(1.0), kc))
}

/// The feedback PRNG `S(x*1e3+t)*1e4%1` per lane ([`super::replay::prng`]).
#[inline]
#[target_feature(enable = "avx2")]
fn prng(x: __m256d, t: __m256d) -> __m256d {
    let v = _mm256_mul_pd(
        sin(_mm256_add_pd(_mm256_mul_pd(x, splat(1e3)), t)),
        splat(1e4),
    );
    // `v % 1` ([`super::replay::frac`]): |v| ≤ 1e4, so v - trunc(v), and a zero takes v's sign.
    let f = _mm256_sub_pd(
        v,
        _mm256_round_pd::<{ _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC }>(v),
    );
    let zero = _mm256_cmp_pd(f, splat(0.0), _CMP_EQ_OQ);
    pick(zero, _mm256_and_pd(v, splat(-0.0)), f)
}

/// The lane loop (see the module comment).
#[target_feature(enable = "avx2")]
fn run<L: Landings>(scene: &Scene, jobs: &mut [Job<L>], limits: Limits) {
    let bx = Boxes::of(scene);
    let light = three!(|a| splat(scene.light[a]));
    let (max_steps, rattles) = (splat(limits.max_steps as f64), splat(limits.rattles as f64));
    let (one, zero) = (splat(1.0), splat(0.0));
    let all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    let first = three!(|a| splat(FIRST_STEP[a]));
    // A photon leaving the light inside a wall takes one plain step first.
    let from_air = if scene.solid(scene.light) { zero } else { all };

    let n = jobs.len();
    let lane = |i: usize, f: &dyn Fn(&Job<L>) -> f64| if i < n { f(&jobs[i]) } else { 0.0 };
    let vec =
        |f: &dyn Fn(&Job<L>) -> f64| _mm256_set_pd(lane(3, f), lane(2, f), lane(1, f), lane(0, f));
    let t = vec(&|j| j.t);
    let mut left = vec(&|j| j.left as f64);
    let mut s = three!(|a| vec(&|j| j.carry[a]));
    let mut live = _mm256_cmp_pd(left, zero, _CMP_GT_OQ);
    let mut p = light;
    let mut q = light;
    let (mut steps, mut r) = (zero, zero);
    let mut in_air = from_air;
    let mut flying = live;
    let mut landed = zero;
    let (mut steps_sum, mut capped_sum) = (zero, zero);
    let mut at = [F4::default(), F4::default(), F4::default()];

    while any(live) {
        // 1. Flights.
        let Flight {
            capped: capped_f,
            through,
            land: landing,
            k: kf,
            q: qf,
        } = flight(&p, &s, steps, in_air, flying, max_steps, &bx);
        in_air = _mm256_or_pd(in_air, flying);
        steps = _mm256_add_pd(steps, _mm256_and_pd(_mm256_or_pd(through, landing), kf));
        steps = pick(capped_f, max_steps, steps);
        p = pick3(through, &qf, &p);
        q = pick3(landing, &qf, &q);
        r = pick(landing, one, r);
        flying = _mm256_andnot_pd(_mm256_or_pd(landing, capped_f), flying);
        landed = _mm256_or_pd(landed, landing);

        // 2. Landings: the cells, in each chain's order; the turned step; the ends.
        let hit_bits = _mm256_movemask_pd(landed);
        if hit_bits != 0 {
            for a in 0..3 {
                store(&mut at[a], q[a]);
            }
            for i in (0..4).filter(|i| hit_bits & (1 << i) != 0) {
                jobs[i]
                    .hits
                    .land(cell_of([at[0].0[i], at[1].0[i], at[2].0[i]]));
            }
        }
        let z = prng(q[0], t);
        s = pick3(landed, &[s[1], s[2], z], &s);
        let absorbed = _mm256_and_pd(landed, _mm256_cmp_pd(r, rattles, _CMP_GT_OQ));
        let worn = _mm256_andnot_pd(
            absorbed,
            _mm256_and_pd(landed, _mm256_cmp_pd(steps, max_steps, _CMP_GE_OQ)),
        );
        let cont = _mm256_andnot_pd(_mm256_or_pd(absorbed, worn), landed);
        let q2 = advance(&q, &s, one);
        steps = _mm256_add_pd(steps, _mm256_and_pd(cont, one));
        let again = _mm256_and_pd(cont, solid(&q2, &bx));
        let escaped = _mm256_andnot_pd(again, cont);
        q = pick3(cont, &q2, &q);
        p = pick3(escaped, &q2, &p);
        r = _mm256_add_pd(r, _mm256_and_pd(again, one));
        landed = again;
        flying = _mm256_or_pd(flying, escaped);

        // 3. Ends: the tallies, and the chain's next photon from the step this one ended with.
        let capped = _mm256_or_pd(capped_f, worn);
        let done = _mm256_or_pd(capped, absorbed);
        if any(done) {
            steps_sum = _mm256_add_pd(steps_sum, _mm256_and_pd(done, steps));
            capped_sum = _mm256_add_pd(capped_sum, _mm256_and_pd(capped, one));
            s = pick3(capped, &first, &s);
            left = _mm256_sub_pd(left, _mm256_and_pd(done, one));
            let more = _mm256_and_pd(done, _mm256_cmp_pd(left, zero, _CMP_GT_OQ));
            live = _mm256_andnot_pd(_mm256_andnot_pd(more, done), live);
            p = pick3(more, &light, &p);
            steps = pick(more, zero, steps);
            in_air = pick(more, from_air, in_air);
            flying = _mm256_or_pd(_mm256_andnot_pd(done, flying), more);
            landed = _mm256_andnot_pd(done, landed);
        }
    }
    let (mut st, mut ca) = (F4::default(), F4::default());
    store(&mut st, steps_sum);
    store(&mut ca, capped_sum);
    let mut carry = [F4::default(), F4::default(), F4::default()];
    for a in 0..3 {
        store(&mut carry[a], s[a]);
    }
    for (i, j) in jobs.iter_mut().enumerate() {
        j.tally.steps += st.0[i] as u64;
        j.tally.capped += ca.0[i] as u64;
        if j.left > 0 {
            j.carry = [carry[0].0[i], carry[1].0[i], carry[2].0[i]];
        }
        j.left = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::photon::march::Cell;
    use crate::photon::models::chains::trace_interleaved;

    /// The lanes' sine against the scalar one, bit for bit, over every range the reduction
    /// takes: small arguments, the medium range (the chains' own, near 1e3·X + t), near
    /// multiples of π/2 (the second step), negative ones, huge ones and non-finite ones.
    #[test]
    fn lanes_sine_is_fdlibms_bit_for_bit() {
        if !available() {
            eprintln!("no AVX2 on this CPU: the lanes never run here");
            return;
        }
        let mut s = 0x1234_5678u64;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut xs: Vec<f64> = Vec::new();
        for _ in 0..200_000 {
            let u = next();
            let scale = [1e-9, 0.5, 3.0, 40.0, 1e3, 1.3e5, 6.5e4, 1.6e6, 1e9, 1e300]
                [(next() * 10.0) as usize];
            xs.push((u * 2.0 - 1.0) * scale);
        }
        for k in 1..200_000i64 {
            // Next to k·π/2, where the first step cancels.
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            xs.extend([
                x,
                f64::from_bits(x.to_bits() + 1),
                f64::from_bits(x.to_bits() - 1),
            ]);
        }
        xs.extend([
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            2.0f64.powi(-30),
        ]);
        for c in xs.chunks(4) {
            let mut v = F4([0.0; 4]);
            v.0[..c.len()].copy_from_slice(c);
            // SAFETY: AVX2 is available (checked above).
            let got = unsafe {
                let mut out = F4::default();
                store(&mut out, sin(load(&v)));
                out
            };
            for i in 0..c.len() {
                let want = crate::jsmath::sin(c[i]);
                assert!(
                    got.0[i].to_bits() == want.to_bits() || (want.is_nan() && got.0[i].is_nan()),
                    "sin({:e}) = {:e} in lanes, {:e} scalar",
                    c[i],
                    got.0[i],
                    want
                );
            }
        }
    }

    /// The same chains through the lanes and through the scalar legs: each chain's landings
    /// in order, carry and tally, with uneven shares, more rattles and a cap that stops many.
    #[test]
    fn lanes_are_the_chains_exactly() {
        if !available() {
            return;
        }
        let cases = [
            (1, Limits::default(), [3000, 2999, 0, 17]),
            (3, Limits::default(), [800, 1, 799, 800]),
            (
                1,
                Limits {
                    rattles: 3,
                    ..Limits::default()
                },
                [1000, 1000, 1000, 1000],
            ),
            (
                1,
                Limits {
                    rattles: 1,
                    max_steps: 60,
                },
                [1500, 200, 1500, 3],
            ),
        ];
        for (scale, limits, photons) in cases {
            let scene = Scene::scaled(scale).unwrap();
            let starts = [
                FIRST_STEP,
                [0.3, -0.7, 0.11],
                [-0.9, 0.05, 0.4],
                [0.0, 0.25, -0.5],
            ];
            let jobs = || -> Vec<Job<Vec<Cell>>> {
                (0..4)
                    .map(|c| Job::new(starts[c], 3.25 + 1000.0 * c as f64, photons[c], Vec::new()))
                    .collect()
            };
            let (mut a, mut b) = (jobs(), jobs());
            trace_interleaved(&scene, &mut a, limits);
            assert!(trace(&scene, &mut b, limits));
            for c in 0..4 {
                assert_eq!(a[c].tally, b[c].tally, "scale {scale} {limits:?} chain {c}");
                assert_eq!(a[c].carry, b[c].carry, "scale {scale} {limits:?} chain {c}");
                assert!(
                    a[c].hits == b[c].hits,
                    "scale {scale} {limits:?} chain {c}: landings"
                );
                assert_eq!(b[c].left, 0);
            }
            let capped: u64 = a.iter().map(|j| j.tally.capped).sum();
            assert_eq!(capped > 100, limits.max_steps == 60, "{capped}");
        }
        // Fewer than four chains, and none.
        let scene = Scene::dweet();
        let mut a: Vec<Job<Vec<Cell>>> = vec![Job::new(FIRST_STEP, 0.5, 300, Vec::new())];
        let mut b = a.clone();
        trace_interleaved(&scene, &mut a, Limits::default());
        assert!(trace(&scene, &mut b, Limits::default()));
        assert!(a[0].hits == b[0].hits && a[0].carry == b[0].carry && a[0].tally == b[0].tally);
        assert!(trace::<Vec<Cell>>(&scene, &mut [], Limits::default()));
    }
}
