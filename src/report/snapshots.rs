//! Reads back the particle snapshots a run wrote (`particles.pvd` and its `.vtu` files, in the
//! ASCII layout of `io::vtu`): positions and kinds, for the deformation pictures.

use std::path::Path;

/// The snapshots of a run: (time, file name), in time order.
pub fn index(dir: &Path) -> Vec<(f64, String)> {
    let text = std::fs::read_to_string(dir.join("particles.pvd")).unwrap_or_default();
    text.lines()
        .filter_map(|l| {
            let t = l
                .split("timestep=\"")
                .nth(1)?
                .split('"')
                .next()?
                .parse()
                .ok()?;
            let f = l.split("file=\"").nth(1)?.split('"').next()?.to_string();
            Some((t, f))
        })
        .collect()
}

/// Positions and kinds (0 medium, 1 wall, 2 body) of one snapshot.
pub fn read(path: &Path) -> Result<(Vec<[f64; 3]>, Vec<u8>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let (mut pos, mut kind) = (Vec::new(), Vec::new());
    let mut section = "";
    for l in &mut lines {
        if l.starts_with("<DataArray") {
            section = if l.contains("NumberOfComponents=\"3\"")
                && pos.is_empty()
                && !l.contains("velocity")
            {
                "pos"
            } else if l.contains("Name=\"kind\"") {
                "kind"
            } else {
                ""
            };
            continue;
        }
        if l.starts_with('<') {
            section = "";
            continue;
        }
        match section {
            "pos" => {
                let v: Vec<f64> = l
                    .split_whitespace()
                    .filter_map(|x| x.parse().ok())
                    .collect();
                if v.len() == 3 {
                    pos.push([v[0], v[1], v[2]]);
                }
            }
            "kind" => kind.push(l.trim().parse().unwrap_or(0)),
            _ => {}
        }
    }
    if pos.len() != kind.len() || pos.is_empty() {
        return Err(format!(
            "{}: not a snapshot of this program",
            path.display()
        ));
    }
    Ok((pos, kind))
}
