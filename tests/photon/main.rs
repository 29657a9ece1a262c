//! The photon renderer: its BRDF, convergence, the JavaScript against the port, edge cases,
//! f32 against f64, rendering, and speed-related invariants (threads, chunks, kernels).

mod brdf;
mod converge;
mod js;
mod limits;
mod precision;
mod render;
mod speed;
