//! Making many saved runs at once: as many runs side by side as the pool has threads, each on a
//! pool of one thread. Most of the report's runs are plane scenes of a few hundred to a few
//! thousand particles, whose passes do not split across threads (`solver::parallel` hands a
//! thread at least 512 particles), so one run at a time leaves a core idle; side by side, two
//! such runs take the time of one. A run's results do not depend on its thread count, so the
//! saved runs are the same bytes (but their wall times are those of one thread sharing the
//! machine with another run).
//!
//! The runs start longest first (by [`estimated_cost`]), so that the long ones do not end up
//! alone at the end.

use super::runs::{self, RunSpec, SavedRun};
use crate::scenario;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// A relative estimate of a run's work: particles × steps × neighbours, with the steps from
/// the end time over the time step `cfl h / c` of the medium's signal speed `c` (sound speed
/// or P-wave speed) and a 3D particle counted as 2.5 plane ones (its neighbours). Zero if the
/// run cannot be built (its error then comes from the run itself).
pub fn estimated_cost(spec: &RunSpec) -> f64 {
    let built = scenario::find_scenario(&spec.scenario)
        .map_err(|e| e.to_string())
        .and_then(|path| scenario::load(&path, &spec.sets).map_err(|e| e.to_string()))
        .and_then(|loaded| {
            let scene = scenario::Scene::build(&loaded.scenario)?;
            Ok((loaded.scenario.numerics, scene))
        });
    let Ok((numerics, scene)) = built else {
        return 0.0;
    };
    let signal = match (scene.water, scene.soil) {
        (Some(w), _) => w.eos.c0,
        (_, Some(s)) => s.wave_speed,
        _ => 1.0,
    };
    let steps = numerics.end_time * signal / (numerics.cfl * scene.kernel.h);
    let per_particle = if scene.dimension == 3 { 2.5 } else { 1.0 };
    scene.particles.len() as f64 * steps * per_particle
}

/// Makes every run of `specs` (made afresh, or resumed from a checkpoint), `workers` at a time;
/// the results in the order of `specs`. `label` starts the progress lines. The first error
/// stops new runs from starting and is returned once the running ones have finished.
pub fn make_all(
    root: &Path,
    specs: &[RunSpec],
    rerun: bool,
    interrupt: Option<Arc<AtomicBool>>,
    workers: usize,
    label: &str,
) -> Result<Vec<SavedRun>, String> {
    let n = specs.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    let workers = workers.clamp(1, n);
    if workers == 1 {
        // One at a time on the caller's pool, with each run's progress bar.
        return specs
            .iter()
            .enumerate()
            .map(|(k, spec)| {
                crate::note!("{label}: run {} of {n}", k + 1);
                runs::ensure_with(root, spec, rerun, interrupt.clone(), true)
            })
            .collect();
    }
    let cost: Vec<f64> = specs.iter().map(estimated_cost).collect();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| cost[b].total_cmp(&cost[a]).then(a.cmp(&b)));
    let total: f64 = cost.iter().sum();
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let error: Mutex<Option<String>> = Mutex::new(None);
    let fail = |e: String| {
        failed.store(true, Ordering::SeqCst);
        error.lock().unwrap().get_or_insert(e);
    };
    let progress = Mutex::new((0usize, 0.0f64));
    let results: Vec<Mutex<Option<Result<SavedRun, String>>>> =
        (0..n).map(|_| Mutex::new(None)).collect();
    let start = Instant::now();
    crate::note!("{label}: {n} runs, {workers} at a time, each on one thread (longest first)");
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| {
                let pool = match rayon::ThreadPoolBuilder::new().num_threads(1).build() {
                    Ok(pool) => pool,
                    Err(e) => return fail(format!("a thread pool for the runs: {e}")),
                };
                loop {
                    if failed.load(Ordering::SeqCst) {
                        return;
                    }
                    let slot = next.fetch_add(1, Ordering::SeqCst);
                    let Some(&k) = order.get(slot) else {
                        return;
                    };
                    let t0 = Instant::now();
                    let r = pool.install(|| {
                        runs::ensure_with(root, &specs[k], rerun, interrupt.clone(), false)
                    });
                    if let Err(e) = &r {
                        fail(e.clone());
                    }
                    let mut p = progress.lock().unwrap();
                    p.0 += 1;
                    p.1 += cost[k];
                    let (done, done_cost) = *p;
                    let running = (next.load(Ordering::SeqCst).min(n) - done).min(workers);
                    let elapsed = start.elapsed().as_secs_f64();
                    let left = if done_cost > 0.0 && done < n {
                        format!(
                            ", about {:.0} min left",
                            elapsed * (total - done_cost) / done_cost / 60.0
                        )
                    } else {
                        String::new()
                    };
                    crate::note!(
                        "{label}: {done} of {n} done, {running} running, {} left{left} ({} {} took {:.0} s)",
                        n - done - running,
                        specs[k].scenario,
                        specs[k].tag,
                        t0.elapsed().as_secs_f64()
                    );
                    drop(p);
                    *results[k].lock().unwrap() = Some(r);
                }
            });
        }
    });
    if let Some(e) = error.into_inner().unwrap() {
        return Err(e);
    }
    results
        .into_iter()
        .map(|r| r.into_inner().unwrap().expect("every run was made"))
        .collect()
}
