//! `--set dotted.key=value` overrides applied to the parsed TOML before it is typed, so that any
//! parameter of a file can be varied from the command line. Numeric segments index arrays of
//! tables (`blocks.0.max=[0.1, 0.2, 0.05]`).

/// Applies one `key=value` override. The value is read as a TOML value (number, boolean,
/// array, inline table), or as a bare string if it does not parse as one.
pub fn apply(root: &mut toml::Value, assignment: &str) -> Result<(), String> {
    let (key, raw) = assignment.split_once('=').ok_or("expected key=value")?;
    let key = key.trim();
    if key.is_empty() {
        return Err("empty key".into());
    }
    let value = parse_value(raw.trim());
    let segments: Vec<&str> = key.split('.').collect();
    let mut node = root;
    for (k, seg) in segments.iter().enumerate() {
        let last = k + 1 == segments.len();
        node = match node {
            toml::Value::Table(t) => {
                if last {
                    t.insert(seg.to_string(), value);
                    return Ok(());
                }
                t.entry(seg.to_string())
                    .or_insert_with(|| toml::Value::Table(Default::default()))
            }
            toml::Value::Array(a) => {
                let idx: usize = seg
                    .parse()
                    .map_err(|_| format!("`{seg}` must be an index into an array"))?;
                let len = a.len();
                let slot = a
                    .get_mut(idx)
                    .ok_or_else(|| format!("index {idx} out of range (array has {len} items)"))?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                slot
            }
            _ => return Err(format!("`{}` is not a table", segments[..k].join("."))),
        };
    }
    Ok(())
}

fn parse_value(raw: &str) -> toml::Value {
    match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or(toml::Value::String(raw.to_string())),
        Err(_) => toml::Value::String(raw.to_string()),
    }
}

/// `--variant NAME`: sets `variant` on every body of the scene.
pub fn set_variant(root: &mut toml::Value, name: &str) {
    if let Some(toml::Value::Array(bodies)) = root.get_mut("bodies") {
        for b in bodies.iter_mut() {
            if let toml::Value::Table(t) = b {
                t.insert("variant".into(), toml::Value::String(name.into()));
            }
        }
    }
}
