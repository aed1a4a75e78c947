//! The report's runs made side by side (`report::queue`): the same bytes as made one at a
//! time, in the order asked for, and an error in one run is the queue's error.
use crate::common::temp_dir;
use sphpms::report::queue;
use sphpms::report::runs::RunSpec;

/// Three short plane dam breaks that differ in cost (resolution), so that the queue reorders
/// them (longest first).
fn specs() -> Vec<RunSpec> {
    ["0.004", "0.0035", "0.005"]
        .iter()
        .map(|dx| {
            RunSpec::new(
                "dam-break",
                &format!("dd{dx}"),
                &[
                    format!("numerics.spacing={dx}"),
                    "numerics.end_time=0.05".into(),
                    "numerics.snapshot_interval=0".into(),
                ],
            )
        })
        .collect()
}

#[test]
fn runs_made_side_by_side_are_the_runs_made_one_at_a_time() {
    let (one, two) = (temp_dir("queue-one"), temp_dir("queue-two"));
    let specs = specs();
    let a = queue::make_all(&one, &specs, false, None, 1, "test").unwrap();
    let b = queue::make_all(&two, &specs, false, None, 2, "test").unwrap();
    assert_eq!(a.len(), specs.len());
    assert_eq!(b.len(), specs.len());
    for ((x, y), spec) in a.iter().zip(&b).zip(&specs) {
        assert_eq!(x.spec.tag, spec.tag);
        assert_eq!(y.spec.tag, spec.tag);
        let read = |r: &sphpms::report::runs::SavedRun| {
            std::fs::read(r.dir.join("timeseries.csv")).unwrap()
        };
        assert!(read(x) == read(y), "{}: timeseries.csv differs", spec.tag);
        assert_eq!(y.summary.timing.threads, 1);
    }
    // The costs order them: the finest first.
    let cost: Vec<f64> = specs.iter().map(queue::estimated_cost).collect();
    assert!(cost[1] > cost[0] && cost[0] > cost[2], "{cost:?}");
}

#[test]
fn a_run_that_cannot_start_is_the_queues_error() {
    let dir = temp_dir("queue-error");
    let mut specs = specs();
    specs[2].sets.push("numerics.spacing=-1".into());
    let r = queue::make_all(&dir, &specs, false, None, 2, "test");
    let e = r.expect_err("an error");
    assert!(e.contains("numerics.spacing"), "{e}");
}
