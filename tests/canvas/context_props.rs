//! Property test: random sequences of context calls with random f64 arguments (NaN, infinities,
//! 1e30, negative and zero included) never panic, always leave valid premultiplied pixels, and
//! give identical pixels on two runs. The case count is fixed (`PROPTEST_CASES` overrides it).

use crate::support::calls::{assert_valid, run, Call};
use proptest::prelude::*;

fn num() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -20.0..90.0f64,
        1 => prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, 1e30, -1e30, 1e-30, 0.5, 1e15]),
        // The band between the canvas and f32's end, where tiny-skia's own clipping gives out.
        1 => prop::sample::select(vec![2500.0, -4100.0, 1e5, -3e6, 1e10, -1e20, 3.4e38, -3.5e38, 1e300, 2147483648.0, 4294967296.0]),
        1 => any::<f64>(),
    ]
}

fn call() -> impl Strategy<Value = Call> {
    let n = num;
    prop_oneof![
        (n(), n(), n(), n()).prop_map(|(a, b, c, d)| Call::FillRect(a, b, c, d)),
        (n(), n(), n(), n()).prop_map(|(a, b, c, d)| Call::ClearRect(a, b, c, d)),
        (n(), n(), n(), n()).prop_map(|(a, b, c, d)| Call::StrokeRect(a, b, c, d)),
        Just(Call::BeginPath),
        (n(), n()).prop_map(|(a, b)| Call::MoveTo(a, b)),
        (n(), n()).prop_map(|(a, b)| Call::LineTo(a, b)),
        Just(Call::ClosePath),
        (n(), n(), n(), n()).prop_map(|(a, b, c, d)| Call::Rect(a, b, c, d)),
        (n(), n(), n(), n(), n(), any::<bool>())
            .prop_map(|(a, b, r, s, e, ccw)| Call::Arc(a, b, r, s, e, ccw)),
        (n(), n(), n(), n(), n(), n(), n(), any::<bool>())
            .prop_map(|(a, b, rx, ry, rot, s, e, ccw)| Call::Ellipse(a, b, rx, ry, rot, s, e, ccw)),
        any::<bool>().prop_map(Call::Fill),
        Just(Call::Stroke),
        Just(Call::Save),
        Just(Call::Restore),
        (n(), n()).prop_map(|(a, b)| Call::Translate(a, b)),
        n().prop_map(Call::Rotate),
        (n(), n()).prop_map(|(a, b)| Call::Scale(a, b)),
        prop::array::uniform6(n()).prop_map(Call::Transform),
        prop::array::uniform6(n()).prop_map(Call::SetTransform),
        Just(Call::ResetTransform),
        n().prop_map(Call::GlobalAlpha),
        any::<u8>().prop_map(Call::Composite),
        n().prop_map(Call::LineWidth),
        any::<u8>().prop_map(Call::LineCap),
        any::<u8>().prop_map(Call::LineJoin),
        n().prop_map(Call::MiterLimit),
        (n(), n(), n(), n()).prop_map(|(r, g, b, a)| Call::FillR(r, g, b, a)),
        any::<u8>().prop_map(Call::StrokeCss),
        (n(), n()).prop_map(|(a, b)| Call::DrawImage(a, b)),
        (n(), n(), n(), n()).prop_map(|(a, b, c, d)| Call::DrawImageScaled(a, b, c, d)),
        prop::array::uniform8(n()).prop_map(Call::DrawImageSub),
        any::<bool>().prop_map(Call::Smoothing),
        (n(), n(), n(), n(), n(), n())
            .prop_map(|(a, b, c, d, e, f)| Call::ImageRoundTrip(a, b, c, d, e, f)),
        n().prop_map(Call::CanvasWidth),
        n().prop_map(Call::CanvasHeight),
        any::<u8>().prop_map(Call::Style),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(300),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_calls_never_panic_and_leave_valid_repeatable_pixels(calls in prop::collection::vec(call(), 1..40)) {
        let a = run(&calls);
        assert_valid(&a);
        let b = run(&calls);
        prop_assert_eq!(a.pixmap().map(|p| p.data().to_vec()), b.pixmap().map(|p| p.data().to_vec()));
        // The display of any canvas state is valid too.
        let f = dweet::display::render_frame(&a, 64, 36).unwrap();
        prop_assert!(f.pixels().iter().all(|p| p.alpha() == 255));
    }
}

#[test]
fn decoded_byte_scripts_run_too() {
    // The fuzz target's decoder over a few fixed inputs, so it is exercised on every test run.
    let mut seed = 0x243F6A8885A308D3u64;
    for len in [0usize, 1, 7, 64, 500, 3000] {
        let bytes: Vec<u8> = (0..len)
            .map(|_| {
                seed ^= seed << 13;
                seed ^= seed >> 7;
                seed ^= seed << 17;
                seed as u8
            })
            .collect();
        let calls = crate::support::calls::decode(&bytes);
        assert_valid(&run(&calls));
    }
}
