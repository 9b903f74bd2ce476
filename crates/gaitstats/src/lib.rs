//! gaitstats

pub mod synth;
