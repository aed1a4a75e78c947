//! One integration test binary (links faster on 2 cores), one module per subject.
mod bad_input;
mod baselines;
mod common;
mod conservation;
mod determinism;
mod fuzz_input;
mod gradient_correction;
mod kernel;
mod lattice;
mod neighbors;
mod plots;
mod rigid;
mod robustness;
mod scenarios;
mod soil;
mod verlet;
mod water_rates;
