//! Scenarios: the TOML schema, `--set` overrides, validation and the scene builder.
pub mod build;
pub mod overrides;
pub mod plane;
pub mod registry;
pub mod schema;
mod validate;

pub use build::Scene;
pub use registry::{find_scenario, list_scenarios};
pub use schema::Scenario;

use std::path::{Path, PathBuf};

/// A user-facing error about the input: printed as one line, exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {message}")]
pub struct InputError {
    pub file: String,
    pub message: String,
}

impl InputError {
    pub fn new(file: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            file: file.into(),
            message: message.into(),
        }
    }
}

/// A scenario as loaded: the typed parameters, the resolved TOML (after overrides) and its origin.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub scenario: Scenario,
    pub resolved: toml::Value,
    pub path: PathBuf,
}

/// Reads, overrides, parses and validates a scenario file.
pub fn load(path: &Path, sets: &[String]) -> Result<Loaded, InputError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| InputError::new(&file, format!("cannot read: {e}")))?;
    load_str(&text, &file, sets).map(|(scenario, resolved)| Loaded {
        scenario,
        resolved,
        path: path.to_path_buf(),
    })
}

/// Parses scenario text (`file` names it in errors).
pub fn load_str(
    text: &str,
    file: &str,
    sets: &[String],
) -> Result<(Scenario, toml::Value), InputError> {
    let mut value: toml::Value =
        toml::from_str(text).map_err(|e| InputError::new(file, one_line_toml_error(text, &e)))?;
    for s in sets {
        // `variant=NAME` is what `--variant NAME` becomes: the variant of every body.
        if let Some(v) = s.strip_prefix("variant=") {
            // An unknown name is bad input whatever the scene, with or without bodies.
            if crate::rigid::Variant::by_name(v).is_none() {
                return Err(InputError::new(
                    file,
                    format!(
                        "--variant {v}: unknown PMS variant (known: {})",
                        crate::rigid::Variant::names().join(", ")
                    ),
                ));
            }
            overrides::set_variant(&mut value, v);
            continue;
        }
        overrides::apply(&mut value, s)
            .map_err(|m| InputError::new(file, format!("--set {s}: {m}")))?;
    }
    // A plane file's [x, y] arrays become those of its z slice (`plane`).
    let mut typed = value.clone();
    match plane::dimension(&typed) {
        Some(2) => plane::to_slice(&mut typed).map_err(|m| InputError::new(file, m))?,
        Some(3) | None => {}
        Some(d) => {
            return Err(InputError::new(
                file,
                format!("key `dimension` = {d}: must be 2 (a plane scene) or 3"),
            ))
        }
    }
    // Through serde_path_to_error, so that a wrong type or an unknown name names its key.
    let scenario: Scenario = serde_path_to_error::deserialize(typed).map_err(
        |e: serde_path_to_error::Error<toml::de::Error>| {
            let message = e.inner().message().trim().replace('\n', " ");
            match e.path().to_string().as_str() {
                "." | "" => InputError::new(file, message),
                key => InputError::new(file, format!("key `{key}`: {message}")),
            }
        },
    )?;
    scenario.validate().map_err(|m| InputError::new(file, m))?;
    Ok((scenario, value))
}

fn one_line_toml_error(text: &str, e: &toml::de::Error) -> String {
    let msg = e.message().trim().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            format!("line {line}: {msg}")
        }
        None => msg,
    }
}
