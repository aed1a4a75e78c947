//! The same scenario gives the same bytes on 1 and on 2 threads (gather-only passes, fixed
//! neighbour order, exact max-reductions).
use crate::common::{scenario_path, temp_dir};
use sphpms::runner::{run, RunOptions};
use sphpms::scenario;

fn run_on(threads: usize, tag: &str) -> std::path::PathBuf {
    let sets = vec![
        "numerics.end_time=0.004".to_string(),
        "numerics.output_interval=0.001".to_string(),
    ];
    let loaded = scenario::load(&scenario_path("dam-break"), &sets).unwrap();
    let out = temp_dir(tag);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        run(
            &loaded,
            &RunOptions {
                out: Some(out.clone()),
                progress: false,
            },
        )
    })
    .unwrap();
    out
}

#[test]
fn one_and_two_threads_write_identical_bytes() {
    let a = run_on(1, "det-1");
    let b = run_on(2, "det-2");
    let mut compared = 0;
    for entry in std::fs::read_dir(&a).unwrap() {
        let name = entry.unwrap().file_name();
        let n = name.to_string_lossy();
        if n.ends_with(".csv") || n.ends_with(".vtu") || n.ends_with(".pvd") {
            let (x, y) = (
                std::fs::read(a.join(&name)).unwrap(),
                std::fs::read(b.join(&name)).unwrap(),
            );
            assert!(x == y, "{n} differs between 1 and 2 threads");
            compared += 1;
        }
    }
    assert!(compared >= 3);
}
