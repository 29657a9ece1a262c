//! The photon renderer: its BRDF, convergence, the JavaScript against the port, edge cases,
//! f32 against f64, rendering, and speed-related invariants (threads, chunks, kernels), the
//! visible-cell map and the chains model, and the one list of models.

mod brdf;
mod converge;
mod js;
mod limits;
mod models;
mod precision;
mod render;
mod speed;
mod visible;
