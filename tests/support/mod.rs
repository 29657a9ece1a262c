//! Code shared by the integration tests.
pub mod calls;
