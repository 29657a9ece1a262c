//! SVG path data (`new Path2D('M0 0h9v9z')`) read into the flat path encoding of
//! [`super::path2d::op`].
//!
//! The parsing is `svgtypes`' (the parser resvg uses): implicit repeated commands, relative
//! commands, `H`/`V`, the smooth `S`/`T` forms and elliptical arcs `A` (turned into cubics) all
//! come out as absolute move, line, quadratic, cubic and close segments. On an error the path
//! keeps the segments before it, as the SVG spec's error handling (and Chrome) does.

use super::path2d::op;
use svgtypes::{SimplePathSegment, SimplifyingPathParser};

/// The [`op`] list of SVG path data, up to its first error.
pub fn ops(data: &str) -> Vec<f64> {
    let mut out = Vec::new();
    for seg in SimplifyingPathParser::from(data) {
        let Ok(seg) = seg else { break };
        match seg {
            SimplePathSegment::MoveTo { x, y } => out.extend([op::MOVE_TO, x, y]),
            SimplePathSegment::LineTo { x, y } => out.extend([op::LINE_TO, x, y]),
            SimplePathSegment::Quadratic { x1, y1, x, y } => out.extend([op::QUAD, x1, y1, x, y]),
            SimplePathSegment::CurveTo {
                x1,
                y1,
                x2,
                y2,
                x,
                y,
            } => out.extend([op::CUBIC, x1, y1, x2, y2, x, y]),
            SimplePathSegment::ClosePath => out.push(op::CLOSE),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn implicit_repeats_become_lines() {
        // Corpus dweet style: after M, the following pairs are lines.
        assert_eq!(
            ops("M67 28 9-72-9-72 37 11"),
            vec![
                op::MOVE_TO,
                67.0,
                28.0,
                op::LINE_TO,
                9.0,
                -72.0,
                op::LINE_TO,
                -9.0,
                -72.0,
                op::LINE_TO,
                37.0,
                11.0
            ]
        );
    }

    #[test]
    fn relative_and_curve_commands_are_made_absolute() {
        let v = ops("m3-4c0-9 9-9 9 0M3 2c0 30 11 9 11 8q2-3 4-2");
        assert_eq!(
            v,
            vec![
                op::MOVE_TO,
                3.0,
                -4.0,
                op::CUBIC,
                3.0,
                -13.0,
                12.0,
                -13.0,
                12.0,
                -4.0,
                op::MOVE_TO,
                3.0,
                2.0,
                op::CUBIC,
                3.0,
                32.0,
                14.0,
                11.0,
                14.0,
                10.0,
                op::QUAD,
                16.0,
                7.0,
                18.0,
                8.0,
            ]
        );
        let v = ops("M1 8 3 3Q4 0 6 2L7 3L6 3 Q6 7 3 6");
        assert_eq!(
            v,
            vec![
                op::MOVE_TO,
                1.0,
                8.0,
                op::LINE_TO,
                3.0,
                3.0,
                op::QUAD,
                4.0,
                0.0,
                6.0,
                2.0,
                op::LINE_TO,
                7.0,
                3.0,
                op::LINE_TO,
                6.0,
                3.0,
                op::QUAD,
                6.0,
                7.0,
                3.0,
                6.0
            ]
        );
        assert_eq!(
            ops("M0 0H5V5h-5z"),
            vec![
                op::MOVE_TO,
                0.0,
                0.0,
                op::LINE_TO,
                5.0,
                0.0,
                op::LINE_TO,
                5.0,
                5.0,
                op::LINE_TO,
                0.0,
                5.0,
                op::CLOSE
            ]
        );
        // Smooth forms reflect the previous control point.
        assert_eq!(
            ops("M0 0Q1 1 2 0T4 0"),
            vec![
                op::MOVE_TO,
                0.0,
                0.0,
                op::QUAD,
                1.0,
                1.0,
                2.0,
                0.0,
                op::QUAD,
                3.0,
                -1.0,
                4.0,
                0.0
            ]
        );
    }

    #[test]
    fn arcs_become_cubics_ending_at_the_arc_end() {
        let v = ops("M0 0A5 5 0 0 1 10 0");
        assert_eq!(v[..3], [op::MOVE_TO, 0.0, 0.0]);
        assert!(v.len() > 3 && v[3] == op::CUBIC, "{v:?}");
        let n = v.len();
        assert!(
            (v[n - 2] - 10.0).abs() < 1e-9 && v[n - 1].abs() < 1e-9,
            "{v:?}"
        );
    }

    #[test]
    fn errors_keep_the_path_before_them() {
        assert_eq!(
            ops("M1 2L3 4L5"),
            vec![op::MOVE_TO, 1.0, 2.0, op::LINE_TO, 3.0, 4.0]
        );
        assert_eq!(ops("L1 2"), Vec::<f64>::new(), "must start with a move");
        assert_eq!(ops("M1 2 x 3 4"), vec![op::MOVE_TO, 1.0, 2.0]);
    }
}
