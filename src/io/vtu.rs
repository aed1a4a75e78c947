//! ParaView output: one VTK XML UnstructuredGrid (`.vtu`, ASCII) per snapshot, particles as
//! vertices, written in creation order; and the `.pvd` collection that indexes them in time.

use crate::particles::Particles;
use std::fmt::Write as _;
use std::path::Path;

/// The `.vtu` text of the particles at one instant. Fields: velocity (m/s), density (kg/m³),
/// pressure (Pa), material (index, walls last), kind (0 medium, 1 wall, 2 body), id.
pub fn vtu_text(p: &Particles) -> String {
    let n = p.len();
    let order = p.slots_by_id();
    let mut s = String::with_capacity(n * 160);
    s.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n");
    let _ = writeln!(s, "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">");
    s.push_str(
        "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n",
    );
    for &k in &order {
        let x = p.pos[k];
        let _ = writeln!(s, "{} {} {}", x.x, x.y, x.z);
    }
    s.push_str("</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for k in 0..n {
        let _ = writeln!(s, "{k}");
    }
    s.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for k in 0..n {
        let _ = writeln!(s, "{}", k + 1);
    }
    s.push_str("</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for _ in 0..n {
        s.push_str("1\n");
    }
    s.push_str("</DataArray>\n</Cells>\n<PointData Scalars=\"pressure\" Vectors=\"velocity\">\n");
    s.push_str("<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for &k in &order {
        let v = p.vel[k];
        let _ = writeln!(s, "{} {} {}", v.x, v.y, v.z);
    }
    s.push_str("</DataArray>\n");
    scalar(
        &mut s,
        "density",
        "Float64",
        order.iter().map(|&k| p.rho[k].to_string()),
    );
    scalar(
        &mut s,
        "pressure",
        "Float64",
        order.iter().map(|&k| p.pressure[k].to_string()),
    );
    scalar(
        &mut s,
        "material",
        "Int32",
        order.iter().map(|&k| p.material[k].to_string()),
    );
    scalar(
        &mut s,
        "kind",
        "Int32",
        order.iter().map(|&k| (p.kind[k] as u8).to_string()),
    );
    scalar(
        &mut s,
        "id",
        "Int32",
        order.iter().map(|&k| p.id[k].to_string()),
    );
    s.push_str("</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    s
}

fn scalar(s: &mut String, name: &str, ty: &str, values: impl Iterator<Item = String>) {
    let _ = writeln!(
        s,
        "<DataArray type=\"{ty}\" Name=\"{name}\" format=\"ascii\">"
    );
    for v in values {
        s.push_str(&v);
        s.push('\n');
    }
    s.push_str("</DataArray>\n");
}

/// The `.pvd` index of `(time, file name)` snapshots.
pub fn pvd_text(entries: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
    );
    for (t, f) in entries {
        let _ = writeln!(s, "<DataSet timestep=\"{t}\" part=\"0\" file=\"{f}\"/>");
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    s
}

/// Writes one snapshot and refreshes the index (both atomically).
pub fn write_snapshot(
    dir: &Path,
    p: &Particles,
    time: f64,
    index: &mut Vec<(f64, String)>,
) -> std::io::Result<()> {
    let name = format!("particles_{:05}.vtu", index.len());
    super::atomic_write(&dir.join(&name), vtu_text(p).as_bytes())?;
    index.push((time, name));
    super::atomic_write(&dir.join("particles.pvd"), pvd_text(index).as_bytes())
}
