//! The `bench` command's runs: the plan of measurements, each in a fresh `bench-one` process,
//! rounds over the plan, the table and its checks written out; and `bench-digest`, the state of
//! a bench scene after a number of steps as one hash.

use super::{best_of, build, checks, csv_row, parse_row, table, Row, SceneType, CSV_HEADER};

/// The state of the bench scene `scene` (an id of [`SceneType`]) of about `size` particles
/// after `steps` steps, as one FNV-1a hash of every particle's id, position, velocity,
/// density, pressure and stress in id order, with the particle count and the step count:
/// the bench's scenes compared before and after a change of structure.
pub fn digest(scene: &str, size: usize, steps: u64) -> Result<String, String> {
    let kind = SceneType::by_name(scene).ok_or_else(|| format!("unknown bench scene `{scene}`"))?;
    let mut s = build(kind, size)?;
    for _ in 0..steps {
        s.step(1.0).map_err(|e| e.to_string())?;
    }
    let p = &s.scene.particles;
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by_key(|&i| p.id[i]);
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: f64| {
        for b in x.to_bits().to_le_bytes() {
            hash = (hash ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for i in order {
        eat(p.id[i] as f64);
        p.pos[i].iter().chain(p.vel[i].iter()).for_each(|&x| eat(x));
        eat(p.rho[i]);
        eat(p.pressure[i]);
        if !p.stress.is_empty() {
            p.stress[i].iter().for_each(|&x| eat(x));
        }
    }
    Ok(format!(
        "{} {} particles {} steps {hash:016x}",
        kind.id(),
        p.len(),
        s.clock.steps
    ))
}

/// One measurement of the `bench` command's plan: scene, size, timed steps, threads, runs per
/// round.
type Planned = (SceneType, usize, u64, usize, usize);

/// The `bench` command: every scene type at every size on `threads` threads (and on 1 at the
/// middle and smallest sizes), `rounds` rounds of `bench-one` processes, the fastest run of
/// each kept; prints the table and its checks and writes them to `out` (bench.csv, bench.md).
/// An error carries its exit code (2: bad input or output, 3: a failed measurement).
pub fn run(
    sizes: &[usize],
    steps: u64,
    (warmup, rounds): (u64, usize),
    threads: usize,
    out: &std::path::Path,
) -> Result<(), (u8, String)> {
    if rounds == 0 {
        return Err((
            2,
            "option `--rounds`: 0 (at least one round is needed)".into(),
        ));
    }
    crate::io::ensure_writable(out, 0).map_err(|e| (2, e))?;
    let exe = std::env::current_exe().map_err(|e| {
        (
            2,
            format!("cannot find this program to run the measurements: {e}"),
        )
    })?;
    let plan = plan(sizes, steps, threads);
    // Rounds over the whole plan rather than repeats in a row, so that a busy minute of the
    // machine slows one round of many measurements, not every round of one.
    let mut runs = vec![Vec::new(); plan.len()];
    for round in 1..=rounds {
        for (m, planned) in plan.iter().enumerate() {
            runs[m].extend(measure_in_processes(
                &exe,
                planned,
                warmup,
                (round, rounds),
            )?);
        }
    }
    let rows: Vec<_> = runs.iter().map(|r| best_of(r)).collect();
    crate::say!("{}", table(&rows).trim_end());
    let checks = checks(&rows, threads);
    crate::say!("\n{}", checks.trim_end());
    let md = out.join("bench.md");
    let page = table(&rows) + "\n" + &checks;
    crate::io::atomic_write(&md, page.as_bytes())
        .map_err(|e| (2, format!("{}: {e}", md.display())))?;
    let csv = out.join("bench.csv");
    let text: Vec<String> = std::iter::once(CSV_HEADER.to_string())
        .chain(rows.iter().map(csv_row))
        .collect();
    crate::io::atomic_write(&csv, (text.join("\n") + "\n").as_bytes())
        .map_err(|e| (2, format!("{}: {e}", csv.display())))?;
    crate::say!("written to {} and {}", csv.display(), md.display());
    Ok(())
}

/// The measurements of a `bench` run.
fn plan(sizes: &[usize], steps: u64, threads: usize) -> Vec<Planned> {
    let mut plan = Vec::new();
    for kind in SceneType::ALL {
        let sizes = super::sizes_of(kind, sizes);
        for &n in &sizes {
            // The same timed steps at every size (at least 10, so that a water scene's include
            // a build of its Verlet lists, about every 7 steps in the bench's flows, and rows
            // of every size have the same share of builds).
            let k = steps.max(10);
            // Runs per round: small scenes time well under a second, where one busy moment of
            // a shared machine weighs most, and a 2-thread run is slowed by a busy moment on
            // either vCPU: the scenes up to the speed targets' size run more often (4 runs up
            // to 50k particles, 2 up to 300k; they cost little next to the 1M rows).
            let repeats = match n {
                0..=50_000 => 4,
                50_001..=300_000 => 2,
                _ => 1,
            };
            plan.push((kind, n, k, threads, repeats));
            // 1-thread rows at the middle size (the speed-up) and at the smallest (small scenes).
            if threads > 1 && (n == sizes[sizes.len() / 2] || n == sizes[0]) {
                plan.push((kind, n, k, 1, repeats));
            }
        }
    }
    plan
}

/// The runs of one planned measurement in one round, each in a fresh `bench-one` process (its
/// peak resident set is the scene's).
fn measure_in_processes(
    exe: &std::path::Path,
    &(kind, n, k, t, repeats): &Planned,
    warmup: u64,
    (round, rounds): (usize, usize),
) -> Result<Vec<Row>, (u8, String)> {
    crate::note!(
        "round {round}/{rounds}: {} at about {n} particles, {t} thread(s), {k} steps after {warmup}{} ...",
        kind.name(),
        if repeats > 1 {
            format!(", {repeats} runs")
        } else {
            String::new()
        }
    );
    (0..repeats)
        .map(|_| {
            let args = [
                "bench-one".to_string(),
                kind.id().to_string(),
                n.to_string(),
                k.to_string(),
                t.to_string(),
                warmup.to_string(),
            ];
            let run = std::process::Command::new(exe).args(args).output();
            run.ok()
                .filter(|o| o.status.success())
                .and_then(|o| {
                    parse_row(
                        String::from_utf8_lossy(&o.stdout)
                            .lines()
                            .last()
                            .unwrap_or(""),
                    )
                })
                .ok_or_else(|| {
                    (
                        3,
                        format!("{} at {n} particles: the measurement failed", kind.name()),
                    )
                })
        })
        .collect()
}
