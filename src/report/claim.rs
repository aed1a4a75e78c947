//! Claiming an entry of the run cache, so that processes sharing `reports/runs/` (a report, a
//! sweep, the lines of a plan under any scheduler) never run the same entry at once.
//!
//! The claim is the file `<dir>/run.lock`, created with `create_new` (atomic on a local file
//! system and on NFS v3 or later), holding the claimant's host, process id and start time.
//! A running run rewrites its `timeseries.csv` at every output row and its checkpoint every
//! few minutes, so a claim whose lock and run files are all older than [`STALE_AFTER`] belongs
//! to a process that died (killed, out of memory, node lost): the next claimant removes it and
//! takes the entry over, resuming from the checkpoint.

use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

/// The lock file's name inside a run folder.
pub const LOCK: &str = "run.lock";

/// A claim whose files are all older than this is stale (three times the default checkpoint
/// interval).
pub const STALE_AFTER: Duration = Duration::from_secs(1800);

/// How often a waiting claimant looks again.
const POLL: Duration = Duration::from_millis(200);

/// A held claim; dropping it releases the entry.
#[derive(Debug)]
pub struct Claim {
    path: PathBuf,
}

impl Drop for Claim {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// Whether the run folder `dir` holds a finished run (completed or stopped by a blow-up check;
/// an interrupted run is not finished).
pub fn finished(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<crate::io::summary::Summary>(&t).ok())
        .is_some_and(|s| !s.status.starts_with("interrupted"))
}

/// Whether the claim in `dir` is stale: its lock and the files a running run rewrites are all
/// older than `after`.
fn stale(dir: &Path, after: Duration) -> bool {
    let newest = [LOCK, "timeseries.csv", crate::io::checkpoint::FILE]
        .iter()
        .filter_map(|f| {
            std::fs::metadata(dir.join(f))
                .and_then(|m| m.modified())
                .ok()
        })
        .max();
    newest
        .and_then(|t| SystemTime::now().duration_since(t).ok())
        .is_some_and(|age| age > after)
}

/// Claims the run folder `dir`: `Ok(None)` when the run is already finished (by another
/// process, perhaps while this one waited), `Ok(Some(claim))` when this process is to run or
/// resume it. Waits while a live claim of another process holds it; takes over a stale one.
pub fn claim(dir: &Path) -> Result<Option<Claim>, String> {
    claim_with(dir, STALE_AFTER)
}

/// [`claim`] with the staleness rule given (for tests).
pub fn claim_with(dir: &Path, stale_after: Duration) -> Result<Option<Claim>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join(LOCK);
    let mut announced = false;
    loop {
        if finished(dir) {
            return Ok(None);
        }
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
        {
            Ok(mut f) => {
                use std::io::Write;
                let host = std::env::var("HOSTNAME").unwrap_or_default();
                let _ = writeln!(
                    f,
                    "host {host} pid {} since {:?}",
                    std::process::id(),
                    SystemTime::now()
                );
                // Finished between the check and the claim: nothing to do.
                if finished(dir) {
                    drop(f);
                    let _ = std::fs::remove_file(&path);
                    return Ok(None);
                }
                return Ok(Some(Claim { path }));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                if stale(dir, stale_after) {
                    crate::note!(
                        "{}: taking over a stale claim (nothing written for {} s)",
                        dir.display(),
                        stale_after.as_secs()
                    );
                    let _ = std::fs::remove_file(&path);
                    continue;
                }
                if !announced {
                    crate::note!("{}: another process is running it; waiting", dir.display());
                    announced = true;
                }
                std::thread::sleep(POLL);
            }
            Err(e) => return Err(format!("{}: {e}", path.display())),
        }
    }
}
