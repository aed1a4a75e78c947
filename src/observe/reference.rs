//! Published data, embedded from `scenarios/reference-data/` (the comment lines there name the
//! sources), so a run never depends on files outside the repository.

/// Martin & Moyce (1952): surge front `Z = x/a` against `T = t sqrt(2g/a)`.
pub const MARTIN_MOYCE_FRONT: &str =
    include_str!("../../scenarios/reference-data/martin_moyce_1952_front.csv");
/// Martin & Moyce (1952): residual height `η = h/(2a)` against `τ = t sqrt(g/a)`.
pub const MARTIN_MOYCE_RESIDUAL: &str =
    include_str!("../../scenarios/reference-data/martin_moyce_1952_residual_height.csv");
/// Bui et al. (2008): final free surface of the aluminium-bar collapse, `(x, y)` in m.
pub const BUI2008_SURFACE: &str =
    include_str!("../../scenarios/reference-data/bui2008_collapse_final_surface.csv");

/// The two numeric columns of a reference CSV (comment lines `#` and the header skipped).
pub fn pairs(text: &str) -> Vec<(f64, f64)> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| {
            let mut it = l.split(',').map(|v| v.trim().parse::<f64>());
            match (it.next(), it.next()) {
                (Some(Ok(a)), Some(Ok(b))) => Some((a, b)),
                _ => None,
            }
        })
        .collect()
}
