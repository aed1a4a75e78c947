//! Criterion benches: the neighbour build (counting sort + reorder) and one full step of a 3D
//! water block of about 100k medium particles in a tank (hydrostatic-column at Δd = 5 mm).
use criterion::{criterion_group, criterion_main, Criterion};
use sphpms::scenario::{self, Scene};
use sphpms::solver::Solver;
use std::path::Path;

fn water_block() -> Solver {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/hydrostatic-column.toml");
    let sets: Vec<String> = [
        "numerics.spacing=0.005",
        "domain.max=[0.25,0.7,0.125]",
        "blocks.0.max=[0.2,0.5,0.125]",
        "walls.0.max=[0.2,0.6,0.125]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let loaded = scenario::load(&path, &sets).expect("bench scenario");
    let scene = Scene::build(&loaded.scenario).expect("bench scene");
    Solver::new(scene, loaded.scenario.numerics.cfl, None).expect("bench solver")
}

fn benches(c: &mut Criterion) {
    let mut solver = water_block();
    let n = solver.scene.particles.len();
    let mut group = c.benchmark_group(format!("water block, {n} particles"));
    group.sample_size(10);
    group.bench_function("neighbour build (sort + reorder)", |b| {
        b.iter(|| solver.sort())
    });
    group.bench_function("full step", |b| {
        b.iter(|| solver.step(1.0).expect("stable"))
    });
    group.finish();
}

criterion_group!(step, benches);
criterion_main!(step);
