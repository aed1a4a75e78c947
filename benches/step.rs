//! Criterion benches (`cargo bench --bench step`): the neighbour build (counting sort, reorder
//! and the Verlet lists), each pass of the step (walls, force, continuity; for soil also in the
//! reference form of `physics::soil::rates`), the neighbour search of a pass without its pair
//! physics, and one whole step, for the `bench` command's water dam break, soil block and
//! periodic soil box (src/bench.rs) at about 20k, 200k and 1M particles.
//! `SPHPMS_BENCH_SIZES=20000,200000` limits the sizes (the 1M scenes take a few minutes).
use criterion::{criterion_group, criterion_main, Criterion};
use sphpms::bench::{build, SceneType};
use sphpms::particles::Kind;
use sphpms::solver::{pipeline::Stage, Solver};

/// The neighbour search of a pass (the Verlet lists) for every
/// medium and body particle with no pair physics: what a pass costs before its physics (the
/// sum of the distances `r` it hands to the pair closure, so that the in-support branch and the
/// square root stay as in a pass).
fn scan_only(solver: &Solver) -> f64 {
    use rayon::prelude::*;
    let p = &solver.scene.particles;
    (0..p.len())
        .into_par_iter()
        .filter(|&i| p.kind[i] != Kind::Wall)
        .map(|i| {
            let mut sum = 0.0;
            solver.for_each_neighbor(i, |_, _, r| sum += r);
            sum
        })
        .sum()
}

fn sizes() -> Vec<usize> {
    std::env::var("SPHPMS_BENCH_SIZES")
        .ok()
        .map(|v| v.split(',').filter_map(|s| s.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![20_000, 200_000, 1_000_000])
}

fn benches(c: &mut Criterion) {
    for kind in [SceneType::Water, SceneType::Soil, SceneType::SoilBox] {
        for size in sizes() {
            let mut solver = build(kind, size).expect("bench scene");
            // Two steps first, so that the state is one of a running scene.
            for _ in 0..2 {
                solver.step(1.0).expect("stable");
            }
            let n = solver.scene.particles.len();
            let mut group = c.benchmark_group(format!("{}, {n} particles", kind.name()));
            group.sample_size(10);
            for (name, stage) in [
                ("neighbour build (sort, reorder, lists)", Stage::SortIfStale),
                ("wall pass", Stage::Walls),
                ("force pass", Stage::Force),
                ("continuity pass", Stage::Continuity),
            ] {
                group.bench_function(name, |b| b.iter(|| solver.run_stage_alone(stage)));
            }
            if solver.scene.soil.is_some() {
                solver.use_reference_soil_passes(true);
                for (name, stage) in [
                    ("force pass, reference form", Stage::Force),
                    ("continuity pass, reference form", Stage::Continuity),
                ] {
                    group.bench_function(name, |b| b.iter(|| solver.run_stage_alone(stage)));
                }
                solver.use_reference_soil_passes(false);
            }
            group.bench_function("neighbour search alone (no pair physics)", |b| {
                b.iter(|| std::hint::black_box(scan_only(&solver)))
            });
            // Criterion runs thousands of steps: a bench flow that has run its course (the dam
            // break's water splashing past the runaway limit) starts again.
            group.bench_function("full step", |b| {
                b.iter(|| {
                    if solver.step(1.0).is_err() {
                        solver = build(kind, size).expect("bench scene");
                    }
                })
            });
            group.finish();
        }
    }
}

criterion_group!(step, benches);
criterion_main!(step);
