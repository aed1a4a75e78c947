//! The cell list finds exactly the brute-force neighbours, with and without periodic axes,
//! on random clouds (proptest), and its counting sort groups particles by cell.
use proptest::prelude::*;
use sphpms::math::Vec3;
use sphpms::neighbors::{brute_force, CellList, Domain};

fn cloud(seed: &[(f64, f64, f64)], domain: &Domain) -> Vec<Vec3> {
    let l = domain.length();
    seed.iter()
        .map(|&(a, b, c)| domain.min + Vec3::new(a * l.x, b * l.y, c * l.z))
        .collect()
}

fn check(domain: Domain, pos: Vec<Vec3>, radius: f64) {
    let mut cells = CellList::new(domain.clone(), radius).unwrap();
    let order = cells.sort(&pos);
    let sorted: Vec<Vec3> = order.iter().map(|&k| pos[k as usize]).collect();
    for i in 0..sorted.len() {
        let mut found = Vec::new();
        cells.for_each_neighbor(i, &sorted, |j, xij, r| {
            assert!((xij.norm() - r).abs() < 1e-12);
            found.push(j);
        });
        found.sort();
        let expected = brute_force::neighbors(&domain, &sorted, i, radius);
        assert_eq!(found, expected, "particle {i}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn cell_list_matches_brute_force(seed in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64), 1..300),
                                     periodic in prop::array::uniform3(any::<bool>())) {
        let domain = Domain { min: Vec3::new(-0.3, 0.1, 0.0), max: Vec3::new(0.5, 0.9, 0.45), periodic };
        let pos = cloud(&seed, &domain);
        check(domain, pos, 0.13);
    }
}

#[test]
fn periodic_neighbours_wrap_around() {
    let domain = Domain {
        min: Vec3::zeros(),
        max: Vec3::new(1.0, 1.0, 1.0),
        periodic: [true, false, false],
    };
    let pos = vec![Vec3::new(0.02, 0.5, 0.5), Vec3::new(0.97, 0.5, 0.5)];
    let mut cells = CellList::new(domain, 0.1).unwrap();
    let order = cells.sort(&pos);
    let sorted: Vec<Vec3> = order.iter().map(|&k| pos[k as usize]).collect();
    let mut seen = Vec::new();
    cells.for_each_neighbor(0, &sorted, |j, xij, r| seen.push((j, xij.x, r)));
    assert_eq!(seen.len(), 1);
    assert!((seen[0].2 - 0.05).abs() < 1e-12);
}

#[test]
fn too_short_periodic_axis_is_an_error() {
    let domain = Domain {
        min: Vec3::zeros(),
        max: Vec3::new(1.0, 1.0, 0.24), // 2.4 supports: fewer than 5 half-support cells
        periodic: [false, false, true],
    };
    assert!(CellList::new(domain, 0.1).is_err());
}
