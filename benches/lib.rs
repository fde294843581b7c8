//! Shared setup of the criterion benchmarks.
