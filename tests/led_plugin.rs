//! The example plug-in's own tests (the LED strip through the conformance suite), compiled
//! from `examples/custom_backend.rs` itself.

#[path = "../examples/custom_backend.rs"]
#[allow(dead_code)]
mod custom_backend;
