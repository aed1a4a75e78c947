//! Units of a plane (2D) scene: its masses, forces and energies are per metre of depth, and its
//! `timeseries.csv` columns and `summary.json` units say so (`energy_J` is `energy_J_per_m`,
//! a force in `N` is in `N/m`).

/// The name of a `timeseries.csv` column in a scene of dimension `dim`.
pub fn column(name: &str, dim: u8) -> String {
    if dim == 2 && ["_N", "_J", "_kg"].iter().any(|s| name.ends_with(s)) {
        format!("{name}_per_m")
    } else {
        name.to_string()
    }
}

/// A metric's unit in a scene of dimension `dim`.
pub fn unit(unit: &str, dim: u8) -> String {
    match unit {
        "N" | "J" | "kg" if dim == 2 => format!("{unit}/m"),
        _ => unit.to_string(),
    }
}
