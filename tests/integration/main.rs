//! Rendering tests of the 2D context, one module per feature: exact pixels where coverage is
//! exact, analytic coverage with tolerances at anti-aliased edges.

mod arcs;
mod composite;
mod dweets;
mod images;
mod nonfinite;
mod paths;
mod rects;
mod strokes;
mod text;
mod transforms;
mod util;
