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

/// Sorts `pos` into `cells` and returns the positions in the sorted order.
fn sorted_positions(cells: &mut CellList, pos: &[Vec3]) -> Vec<Vec3> {
    let order = cells.sort(pos);
    order.iter().map(|&k| pos[k as usize]).collect()
}

fn check(domain: Domain, pos: Vec<Vec3>, radius: f64) {
    let mut cells = CellList::new(domain.clone(), radius).unwrap();
    let sorted = sorted_positions(&mut cells, &pos);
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
    let sorted = sorted_positions(&mut cells, &pos);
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

/// Between sorts a particle that crosses a periodic face is not wrapped (the solver wraps at
/// the sort): the scan still finds its neighbours, at their nearest image, as long as the pair
/// was inside the support when the particles were sorted.
#[test]
fn particles_moved_across_a_periodic_face_keep_their_neighbours() {
    let domain = Domain {
        min: Vec3::zeros(),
        max: Vec3::new(1.0, 0.6, 0.5),
        periodic: [true, true, true],
    };
    let radius = 0.1;
    // Particles on both sides of every face, close to it.
    let mut pos = Vec::new();
    for k in 0..400 {
        let t = k as f64;
        let near = |u: f64, l: f64| {
            if u < 0.5 {
                u * 0.06
            } else {
                l - (1.0 - u) * 0.06
            }
        };
        pos.push(Vec3::new(
            near((t * 0.618).fract(), 1.0),
            near((t * 0.414).fract(), 0.6),
            near((t * 0.732).fract(), 0.5),
        ));
    }
    let mut cells = CellList::new(domain.clone(), radius).unwrap();
    let sorted = sorted_positions(&mut cells, &pos);
    // Every particle moves 0.02 m towards and past its nearest face along each axis.
    let moved: Vec<Vec3> = sorted
        .iter()
        .map(|x| {
            let mut y = *x;
            for a in 0..3 {
                let l = domain.max[a];
                y[a] += if x[a] < 0.5 * l { -0.02 } else { 0.02 };
            }
            y
        })
        .collect();
    let crossed = moved
        .iter()
        .filter(|x| !domain.contains(x) || x.x < 0.0 || x.x > 1.0);
    assert!(
        crossed.count() > 100,
        "the test must move particles across the faces"
    );
    for i in 0..moved.len() {
        let mut found = Vec::new();
        cells.for_each_neighbor(i, &moved, |j, xij, r| {
            let image = domain.separation(&moved[i], &moved[j]);
            assert!(
                (xij - image).norm() < 1e-12,
                "particle {i}: {j} not at its nearest image"
            );
            assert!(r < radius);
            found.push(j);
        });
        found.sort();
        let expected: Vec<usize> = (0..moved.len())
            .filter(|&j| {
                j != i
                    && domain.separation(&moved[i], &moved[j]).norm() < radius
                    && domain.separation(&sorted[i], &sorted[j]).norm() < radius
            })
            .collect();
        for j in expected {
            assert!(found.contains(&j), "particle {i} lost neighbour {j}");
        }
    }
}
