//! Physics as per-particle and per-pair functions. None of them touches threads: the solver's
//! runner decides the parallel loops and calls these for particle `i`.
pub mod eos;
pub mod fluid_rates;
pub mod soil;
pub mod viscosity;
pub mod walls_adami2012;
