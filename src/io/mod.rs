//! Output files: atomic writes, the time series, ParaView snapshots, checkpoints and the run
//! summary. Every file of an output folder is written under a temporary name ending in
//! [`PARTIAL`] and renamed into place, so that after a crash (even `kill -9`) each file is
//! either complete or absent; a leftover `*.partial` file is a write that did not finish.
pub mod checkpoint;
pub mod plot;
pub mod summary;
pub mod timeseries;
pub mod units;
pub mod vtu;

use std::io::Write;
use std::path::{Path, PathBuf};

/// Suffix of a file being written.
pub const PARTIAL: &str = ".partial";

/// The temporary name `path` is written under before it is renamed into place.
pub fn partial_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(PARTIAL);
    path.with_file_name(name)
}

/// Writes a file under a temporary name and renames it into place, so that a reader (or a
/// crash) never sees it half-written.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = partial_path(path);
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}

/// Fails early, with the folder's name, if the output folder cannot be created or written, or
/// if its disk has less free space than the run is expected to write (`bytes_needed`). Removes
/// `*.partial` leftovers of an earlier run that was killed.
pub fn ensure_writable(dir: &Path, bytes_needed: u64) -> Result<(), String> {
    std::fs::create_dir_all(dir)
        .map_err(|e| format!("{}: cannot create output folder: {e}", dir.display()))?;
    let probe = dir.join(format!("write-probe{PARTIAL}"));
    std::fs::write(&probe, b"ok")
        .map_err(|e| format!("{}: output folder is not writable: {e}", dir.display()))?;
    let _ = std::fs::remove_file(probe);
    if let Ok(free) = fs4::available_space(dir) {
        if free < bytes_needed {
            return Err(format!(
                "{}: the run needs about {:.1} MB for its outputs, the disk has {:.1} MB free",
                dir.display(),
                bytes_needed as f64 / 1e6,
                free as f64 / 1e6
            ));
        }
    }
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            if e.file_name().to_string_lossy().ends_with(PARTIAL) {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    Ok(())
}
