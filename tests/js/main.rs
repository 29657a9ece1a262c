//! Dwitter JavaScript in the embedded engine: the bindings, the site's semantics and errors, paths,
//! effects against real Skia, `Math` against Node, the corpus, the command line's `--js`, and
//! `dweet verify`. Behind the `js` feature.
#![cfg(feature = "js")]

// Shared test code (tests/support/), mounted by path: an area binary lives in a folder of its
// own, and `mod support;` would look for it inside that folder.
#[path = "../support/mod.rs"]
mod support;

mod bench;
mod bindings;
mod cli;
mod corpus;
mod corpus_node;
mod effects;
mod errors;
mod fast;
mod jsmath_node;
mod paths;
mod props;
mod semantics;
mod site;
mod verify;
