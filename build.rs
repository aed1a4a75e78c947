//! Embeds a fingerprint of the simulation code (FNV-1a over the files under `src/` that can
//! change a run's outputs, `Cargo.toml` and `Cargo.lock`), so that checkpoints and saved runs
//! from other code are recognised. Left out: the report, sweep and bench code and the command
//! line (`src/report/`, `src/sweep/`, `src/bench/`, `src/compare.rs`, `src/main.rs`,
//! `src/cli.rs`, `src/commands.rs`), which render and drive runs but do not change them; and the plotting
//! library (`src/io/plot.rs`, `src/io/plot/`), so that restyling a figure does not invalidate saved runs (a
//! saved run keeps the figures its observers drew);
//! and the comment lines of the sources (`//`, `///`, `//!`), so that documenting the code
//! does not either.

use std::path::{Path, PathBuf};

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                files(&p, out);
            } else {
                out.push(p);
            }
        }
    }
}

fn main() {
    let mut all = vec![PathBuf::from("Cargo.toml"), PathBuf::from("Cargo.lock")];
    files(Path::new("src"), &mut all);
    let excluded = |p: &PathBuf| {
        let s = p.to_string_lossy().replace('\\', "/");
        s.starts_with("src/report/")
            || s.starts_with("src/sweep/")
            || s.starts_with("src/bench/")
            || s.starts_with("src/io/plot")
            || [
                "src/compare.rs",
                "src/main.rs",
                "src/cli.rs",
                "src/commands.rs",
            ]
            .contains(&s.as_str())
    };
    all.retain(|p| !excluded(p));
    all.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in &all {
        let mut bytes = std::fs::read(p).unwrap_or_default();
        if p.extension().is_some_and(|e| e == "rs") {
            let text = String::from_utf8_lossy(&bytes);
            bytes = text
                .lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .flat_map(|l| l.bytes().chain(std::iter::once(b'\n')))
                .collect();
        }
        for b in p.to_string_lossy().bytes().chain(bytes) {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    println!("cargo:rustc-env=SPHPMS_CODE_HASH={h:016x}");
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=Cargo.toml");
    println!("cargo:rerun-if-changed=Cargo.lock");
}
