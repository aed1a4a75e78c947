//! Which code and which inputs produced a result: the crate version, a fingerprint of the
//! source (computed by `build.rs`), and a hash of a scenario's resolved parameters.

/// The crate version and the source fingerprint, e.g. `0.1.0+3f2a...`.
pub fn code_version() -> String {
    format!("{}+{}", env!("CARGO_PKG_VERSION"), env!("SPHPMS_CODE_HASH"))
}

/// FNV-1a, 64 bit: a stable hash (the same on every machine and Rust version).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Hash of a scenario's resolved parameters (after every `--set`), as 16 hex digits.
pub fn parameters_hash(resolved: &toml::Value) -> String {
    let text = serde_json::to_string(resolved).unwrap_or_default();
    format!("{:016x}", fnv1a(text.as_bytes()))
}
