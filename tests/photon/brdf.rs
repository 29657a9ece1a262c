//! The write-up's claims about the surface model, held to numbers by `dweet brdf`'s instrument
//! ([`dweet::photon::brdf`]). Every run has a fixed seed, so the figures are reproducible; the
//! tolerances are what the sample size justifies (about 4 standard errors), and the pinned
//! figures for `cube` and `dweet` (also in docs/photon.md) fail the test if the models drift.

use dweet::photon::brdf::{direct_light, measure, BrdfConfig, BrdfResult, LAMBERT_CORNER_FRACTION};
use dweet::photon::models::ModelKind;

const N: u64 = 400_000;

fn run(model: ModelKind, incidence_deg: f64, rattles: u32, normal: usize) -> BrdfResult {
    measure(&BrdfConfig {
        model,
        incidence_deg,
        rattles,
        photons: N,
        normal,
        seed: 0,
    })
    .unwrap()
}

/// About four standard errors of a fraction p estimated from n samples.
fn tol(p: f64, n: u64) -> f64 {
    4.0 * (p * (1.0 - p) / n as f64).sqrt()
}

#[test]
fn ideal_one_rattle_normal_incidence_is_lambertian() {
    let r = run(ModelKind::Ideal, 0.0, 1, 1);
    // Half the new steps point into the surface (absorbed); the other half escape with
    // probability cos ωr: total reflectance E[cos]/2 = 1/4.
    assert!(
        (r.reflectance - 0.25).abs() < tol(0.25, N),
        "{}",
        r.reflectance
    );
    assert!(
        (r.p_below_30 - 0.25).abs() < tol(0.25, r.reflected),
        "{}",
        r.p_below_30
    );
    assert!(
        (r.p_below_60 - 0.75).abs() < tol(0.75, r.reflected),
        "{}",
        r.p_below_60
    );
    assert!(r.ks_lambert < 0.01, "{}", r.ks_lambert);
    assert!(
        (r.corner_fraction - LAMBERT_CORNER_FRACTION).abs() < tol(0.58, r.reflected),
        "{}",
        r.corner_fraction
    );
    assert_eq!(r.capped, 0);
}

#[test]
fn lambert_corner_fraction_constant() {
    // Cosine-weighted hemisphere, midpoint rule in (θ, φ): the share within 30° of a diagonal.
    let (nt, np) = (600, 1200);
    let (mut inside, mut all) = (0.0, 0.0);
    for i in 0..nt {
        let th = (i as f64 + 0.5) / nt as f64 * std::f64::consts::FRAC_PI_2;
        let w = th.cos() * th.sin();
        for j in 0..np {
            let ph = (j as f64 + 0.5) / np as f64 * std::f64::consts::TAU;
            let u = [th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin()];
            all += w;
            if dweet::photon::brdf::near_diagonal(u) {
                inside += w;
            }
        }
    }
    assert!(
        (inside / all - LAMBERT_CORNER_FRACTION).abs() < 1e-3,
        "{}",
        inside / all
    );
}

/// The mean of min(1, cos θ / cos ωi) over a bin of θ, for directions uniform on the sphere.
fn predicted(from_deg: f64, to_deg: f64, wi: f64) -> f64 {
    let (mut s, mut w) = (0.0, 0.0);
    for k in 0..1000 {
        let th = (from_deg + (to_deg - from_deg) * (k as f64 + 0.5) / 1000.0).to_radians();
        s += (th.cos() / wi.cos()).min(1.0) * th.sin();
        w += th.sin();
    }
    s / w
}

#[test]
fn ideal_escape_probability_is_min_1_cos_ratio() {
    for wi_deg in [30.0, 60.0, 85.0] {
        let r = run(ModelKind::Ideal, wi_deg, 1, 1);
        let width = 90.0 / r.escape.len() as f64;
        for (b, e) in r.escape.iter().enumerate() {
            let p = predicted(
                b as f64 * width,
                (b + 1) as f64 * width,
                f64::to_radians(wi_deg),
            );
            assert!(
                e.attempts > 500,
                "{wi_deg}° bin {b}: {} attempts",
                e.attempts
            );
            assert!(
                (e.probability - p).abs() < tol(p.clamp(0.05, 0.95), e.attempts) + 1e-3,
                "ωi {wi_deg}°, ωr bin {b}: measured {} predicted {p}",
                e.probability
            );
        }
        // Below ωi escape is certain.
        let below = (wi_deg / width) as usize;
        assert!(
            r.escape[..below].iter().all(|e| e.probability == 1.0),
            "{wi_deg}"
        );
    }
}

#[test]
fn more_rattles_raise_reflectance() {
    // ideal at ωi = 0: reflectance 0.251, 0.375, 0.508, 0.628 for 1, 2, 4, 8 rattles.
    let rs: Vec<BrdfResult> = [1, 2, 4, 8]
        .map(|k| run(ModelKind::Ideal, 0.0, k, 1))
        .into();
    let pinned = [0.2509, 0.3753, 0.5077, 0.6284];
    for (r, p) in rs.iter().zip(pinned) {
        assert!(
            (r.reflectance - p).abs() < tol(p, N),
            "{} vs {p}",
            r.reflectance
        );
    }
    assert!(rs
        .windows(2)
        .all(|w| w[1].reflectance > w[0].reflectance + 0.1));
    assert!(rs.windows(2).all(|w| w[1].mean_rattles > w[0].mean_rattles));
    // The write-up says more rattles also widen the distribution. Measured, it does not: at
    // normal incidence it moves slightly toward the normal (P(ωr<30°) 0.251 -> 0.259 at 8
    // rattles), while staying close to Lambert (KS 0.003 -> 0.014).
    assert!(
        rs[3].p_below_30 > rs[0].p_below_30 + 0.004,
        "{}",
        rs[3].p_below_30
    );
    assert!(rs[3].ks_lambert < 0.02 && rs[3].ks_lambert > rs[0].ks_lambert);
}

#[test]
fn cube_and_dweet_against_lambert_pinned() {
    // (model, ωi, normal axis, reflectance, P(<30°), P(<60°), corner fraction)
    let pins = [
        (ModelKind::Cube, 0.0, 1, 0.3128, 0.1215, 0.7482, 0.7301),
        (ModelKind::Cube, 60.0, 1, 0.3789, 0.1108, 0.7015, 0.7291),
        (ModelKind::Dweet, 0.0, 1, 0.0, 0.0, 0.0, 0.0),
        (ModelKind::Dweet, 60.0, 1, 0.4054, 0.0, 0.7746, 0.8568),
        (ModelKind::Dweet, 0.0, 2, 0.3133, 0.0772, 0.8016, 0.0),
        (ModelKind::Dweet, 30.0, 2, 0.3121, 0.0635, 0.7688, 0.7447),
    ];
    for (m, wi, axis, refl, p30, p60, corner) in pins {
        let r = run(m, wi, 1, axis);
        let n = r.reflected.max(1);
        let ctx = format!("{m} ωi {wi} normal {axis}: {r:?}");
        assert!(
            (r.reflectance - refl).abs() < tol(refl.max(0.01), N),
            "{ctx}"
        );
        assert!((r.p_below_30 - p30).abs() < tol(p30.max(0.01), n), "{ctx}");
        assert!((r.p_below_60 - p60).abs() < tol(p60.max(0.01), n), "{ctx}");
        assert!(
            (r.corner_fraction - corner).abs() < tol(corner.max(0.01), n),
            "{ctx}"
        );
    }
}

#[test]
fn cube_steps_propagate_unevenly_direct_light() {
    let ideal = direct_light(ModelKind::Ideal, N, 32.0, 0);
    let cube = direct_light(ModelKind::Cube, N, 32.0, 0);
    for r in &ideal {
        // Uniform propagation: the inverse-square cosine law, ring by ring.
        assert!((r.ratio - 1.0).abs() < 0.05, "ideal {r:?}");
    }
    // The cube sends less light straight down than the law (its axis is its shortest
    // direction: ℓ³ = 1 against a mean of 6/π), and more at 40-70°, toward its corners: far
    // parts of the floor get relatively too much light, and the shading looks flat.
    // Straight down the cube's density is π/6 of the sphere's (ℓ = 1 on its axis), a little
    // more over the first ring (ℓ = 1/cos θ) and from landing a step past the plane.
    assert!((0.5..0.62).contains(&cube[0].ratio), "{:?}", cube[0]);
    assert!(cube[4].ratio > 2.0 * cube[0].ratio, "{cube:?}");
    assert!(cube[4].ratio > 1.3 && cube[1].ratio < 0.7, "{cube:?}");
    eprintln!("ideal {ideal:?}\ncube {cube:?}");
}
