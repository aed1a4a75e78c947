//! Figures (plotters, with an embedded font so no system font library is needed).
pub mod plot;
