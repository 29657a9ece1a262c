//! Rendering tests of the 2D context, one module per feature: exact pixels where coverage is
//! exact, analytic coverage with tolerances at anti-aliased edges.

// Shared test code (tests/support/), mounted by path: an area binary lives in a folder of its
// own, and `mod support;` would look for it inside that folder.
#[path = "../support/mod.rs"]
mod support;

mod arcs;
mod composite;
mod context_props;
mod dweets;
mod images;
mod legacy_blend_node;
mod nonfinite;
mod paths;
mod rects;
mod strokes;
mod text;
mod transforms;
mod util;
