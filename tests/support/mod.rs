//! Code shared by the integration test binaries (one per area: canvas, cli, js, photon,
//! window). Each area's `main.rs` mounts this folder as `support`, and takes what it needs.
#![allow(dead_code)]

pub mod calls;
pub mod node;
