//! Plane (2D) scenes: `dimension = 2`. The file gives points and extents as `[x, y]`; before
//! the file is typed they become the one-spacing-thick slice `-Δd/2 ≤ z ≤ Δd/2`, so that every
//! lattice lays exactly one layer of particles at z = 0 and every 3D code path (kernel sums,
//! neighbour cells, walls, bodies) sees a plane. What is plane-specific lives in the kernels'
//! normalisation (`kernels`), the particle masses (ρ Δd², per metre of depth) and the units.

use toml::Value;

/// The scene's dimension as written (`dimension`, default 3); `None` if the key has a type
/// that the schema will reject with its own message.
pub fn dimension(root: &Value) -> Option<i64> {
    match root.get("dimension") {
        None => Some(3),
        Some(v) => v.as_integer(),
    }
}

/// How a two-component array of a plane scene is completed along z.
#[derive(Clone, Copy)]
enum Along {
    /// A point or a velocity: z = 0.
    Point,
    /// A box's lower corner: z = -Δd/2.
    Lower,
    /// A box's upper corner: z = +Δd/2.
    Upper,
    /// A body's extent: Δd.
    Size,
}

/// Rewrites the `[x, y]` arrays of a plane scene as the 3D arrays of its z slice. A key that
/// gives a z component, a z periodicity, a z face or a rotation about x or y is an error
/// naming it.
pub fn to_slice(root: &mut Value) -> Result<(), String> {
    let dx = root
        .get("numerics")
        .and_then(|n| n.get("spacing"))
        .and_then(|s| s.as_float().or(s.as_integer().map(|i| i as f64)))
        .filter(|d| d.is_finite() && *d > 0.0)
        .unwrap_or(1.0);
    let Some(t) = root.as_table_mut() else {
        return Ok(());
    };
    if let Some(g) = t.get_mut("gravity") {
        complete(g, "gravity", Along::Point, dx)?;
    }
    if let Some(d) = t.get_mut("domain").and_then(Value::as_table_mut) {
        for (k, along) in [("min", Along::Lower), ("max", Along::Upper)] {
            if let Some(v) = d.get_mut(k) {
                complete(v, &format!("domain.{k}"), along, dx)?;
            }
        }
        if let Some(v) = d.get_mut("periodic") {
            periodic(v)?;
        }
    }
    for (section, keys) in [
        (
            "blocks",
            &[("min", Along::Lower), ("max", Along::Upper)][..],
        ),
        ("walls", &[("min", Along::Lower), ("max", Along::Upper)][..]),
        (
            "bodies",
            &[
                ("center", Along::Point),
                ("size", Along::Size),
                ("velocity", Along::Point),
            ][..],
        ),
    ] {
        let Some(items) = t.get_mut(section).and_then(Value::as_array_mut) else {
            continue;
        };
        for (n, item) in items.iter_mut().enumerate() {
            let Some(item) = item.as_table_mut() else {
                continue;
            };
            for &(k, along) in keys {
                if let Some(v) = item.get_mut(k) {
                    complete(v, &format!("{section}.{n}.{k}"), along, dx)?;
                }
            }
            if section == "walls" {
                open_faces(item, n)?;
            }
            if section == "bodies" {
                if let Some(w) = item.get_mut("angular_velocity") {
                    rotation_about_z(w, n)?;
                }
            }
        }
    }
    Ok(())
}

fn complete(v: &mut Value, key: &str, along: Along, dx: f64) -> Result<(), String> {
    let Some(a) = v.as_array_mut() else {
        return Ok(()); // the schema names the wrong type
    };
    if a.len() != 2 {
        return Err(format!(
            "key `{key}` = {}: a plane scene (dimension = 2) gives [x, y], without z",
            Value::Array(a.clone())
        ));
    }
    let z = match along {
        Along::Point => 0.0,
        Along::Lower => -0.5 * dx,
        Along::Upper => 0.5 * dx,
        Along::Size => dx,
    };
    a.push(Value::Float(z));
    Ok(())
}

fn periodic(v: &mut Value) -> Result<(), String> {
    let Some(a) = v.as_array_mut() else {
        return Ok(());
    };
    if a.len() == 3 && a[2].as_bool() == Some(true) {
        return Err(format!(
            "key `domain.periodic` = {}: a plane scene (dimension = 2) has no z axis to be periodic along",
            Value::Array(a.clone())
        ));
    }
    if a.len() != 2 {
        return Err(format!(
            "key `domain.periodic` = {}: a plane scene (dimension = 2) gives [x, y]",
            Value::Array(a.clone())
        ));
    }
    a.push(Value::Boolean(false));
    Ok(())
}

fn open_faces(wall: &mut toml::Table, n: usize) -> Result<(), String> {
    let open = wall
        .entry("open")
        .or_insert_with(|| Value::Array(Vec::new()));
    let Some(faces) = open.as_array_mut() else {
        return Ok(());
    };
    if let Some(f) = faces
        .iter()
        .find(|f| matches!(f.as_str(), Some("-z") | Some("+z")))
    {
        return Err(format!(
            "key `walls.{n}.open` = {f}: a plane scene (dimension = 2) has no z faces"
        ));
    }
    faces.push(Value::String("-z".into()));
    faces.push(Value::String("+z".into()));
    Ok(())
}

/// A plane body rotates about z: `angular_velocity` is `[ω_z]` or `[0, 0, ω_z]`.
fn rotation_about_z(v: &mut Value, n: usize) -> Result<(), String> {
    let key = format!("bodies.{n}.angular_velocity");
    let Some(a) = v.as_array_mut() else {
        return Ok(());
    };
    let zero = |x: &Value| x.as_float().or(x.as_integer().map(|i| i as f64)) == Some(0.0);
    match a.len() {
        1 => {
            a.insert(0, Value::Float(0.0));
            a.insert(0, Value::Float(0.0));
            Ok(())
        }
        3 if zero(&a[0]) && zero(&a[1]) => Ok(()),
        _ => Err(format!(
            "key `{key}` = {}: a plane body (dimension = 2) rotates about z only; give [omega_z]",
            Value::Array(a.clone())
        )),
    }
}
