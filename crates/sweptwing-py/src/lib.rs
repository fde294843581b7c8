//! Python bindings of sweptwing: a placeholder crate until the Python package is built on it.
pub use sweptwing_core as core;
