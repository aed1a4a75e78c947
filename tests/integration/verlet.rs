//! The Verlet lists find exactly the brute-force neighbours after the particles move, as long as
//! they say they still hold (random clouds and motions, proptest, with and without periodic
//! axes), a common motion of every particle does not age them, and a pass over them visits
//! the pairs of a cell scan of the same sort, with the same bits, in a fixed order: within half
//! the support first, then the rest of the support, each in the scan's order.
use proptest::prelude::*;
use sphpms::math::Vec3;
use sphpms::neighbors::{brute_force, CellList, Domain, Neighbors, VerletLists};
use sphpms::particles::Kind;

const RADIUS: f64 = 0.13;
const SKIN: f64 = 0.03;

fn domain(periodic: [bool; 3]) -> Domain {
    Domain {
        min: Vec3::new(-0.3, 0.1, 0.0),
        max: Vec3::new(0.5, 0.9, 0.45),
        periodic,
    }
}

/// Sorted positions, the cell list sorted by them and the lists built from them (every
/// particle a medium particle).
fn built(domain: &Domain, seed: &[(f64, f64, f64)]) -> (Vec<Vec3>, CellList, VerletLists) {
    let l = domain.length();
    let pos: Vec<Vec3> = seed
        .iter()
        .map(|&(a, b, c)| domain.min + Vec3::new(a * l.x, b * l.y, c * l.z))
        .collect();
    let mut cells = CellList::with_skin(domain.clone(), RADIUS, SKIN).unwrap();
    let sorted: Vec<Vec3> = cells.sort(&pos).iter().map(|&k| pos[k as usize]).collect();
    let kind = vec![Kind::Medium; sorted.len()];
    let mut lists = VerletLists::new(&cells);
    lists.build(&cells, &sorted, &kind, &[]);
    (sorted, cells, lists)
}

/// `n` points spread over the unit cube (a Kronecker sequence).
fn spread(n: usize) -> Vec<(f64, f64, f64)> {
    (0..n)
        .map(|k| {
            let t = k as f64;
            (
                (t * 0.618).fract(),
                (t * 0.414).fract(),
                (t * 0.732).fract(),
            )
        })
        .collect()
}

fn listed(lists: &VerletLists, pos: &[Vec3], i: usize) -> Vec<usize> {
    let mut found = Vec::new();
    lists.for_each_neighbor(i, pos, |j, xij, r| {
        assert!((xij.norm() - r).abs() < 1e-12);
        found.push(j);
    });
    found.sort();
    found
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Random displacements, scaled so that the lists are just fresh or just stale, on top of
    /// a common shift four skins long: while `stale` is false, every pair is found.
    #[test]
    fn lists_find_every_pair_while_they_hold(
        seed in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64), 1..300),
        kick in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), 300),
        scale in 0.2..0.8f64,
        periodic in prop::array::uniform3(any::<bool>()),
    ) {
        let domain = domain(periodic);
        let (sorted, _, lists) = built(&domain, &seed);
        prop_assert!(!lists.stale(&sorted));
        let shift = Vec3::new(4.0 * SKIN, -2.0 * SKIN, SKIN);
        let moved: Vec<Vec3> = sorted
            .iter()
            .zip(&kick)
            .map(|(x, &(a, b, c))| x + shift + Vec3::new(a, b, c) * (scale * SKIN))
            .collect();
        if !lists.stale(&moved) {
            for i in 0..moved.len() {
                let expected = brute_force::neighbors(&domain, &moved, i, RADIUS);
                prop_assert_eq!(listed(&lists, &moved, i), expected, "particle {}", i);
            }
        }
    }
}

#[test]
fn a_common_motion_does_not_age_the_lists_but_a_relative_one_does() {
    let seed = spread(200);
    let (sorted, _, lists) = built(&domain([false; 3]), &seed);
    let along: Vec<Vec3> = sorted
        .iter()
        .map(|x| x + Vec3::new(0.5, 0.0, 0.0))
        .collect();
    assert!(!lists.stale(&along), "a common motion of 17 skins");
    let mut apart = sorted.clone();
    apart[7].y += 1.01 * SKIN;
    assert!(lists.stale(&apart), "one particle moved one skin");
    apart[7].y -= 0.02 * SKIN;
    assert!(!lists.stale(&apart), "one particle moved 0.99 skin");
}

#[test]
fn a_pass_over_the_lists_gives_the_pairs_and_bits_of_a_cell_scan() {
    let seed = spread(400);
    for periodic in [[false; 3], [true, false, true]] {
        let (sorted, cells, lists) = built(&domain(periodic), &seed);
        for i in 0..sorted.len() {
            let (mut a, mut b) = (Vec::new(), Vec::new());
            cells.for_each_neighbor(i, &sorted, |j, xij, r| a.push((j, xij, r)));
            lists.for_each_neighbor(i, &sorted, |j, xij, r| b.push((j, xij, r)));
            // The scan's order, the pairs within half the support moved to the front.
            let half = 0.5 * RADIUS;
            let (mut near, far): (Vec<_>, Vec<_>) = a.into_iter().partition(|p| p.2 < half);
            near.extend(far);
            assert_eq!(near, b, "particle {i}, periodic {periodic:?}");
        }
    }
}

#[test]
fn wall_particles_list_only_the_medium() {
    let seed = spread(300);
    let (sorted, cells, mut lists) = built(&domain([false; 3]), &seed);
    let kind: Vec<Kind> = (0..sorted.len())
        .map(|k| if k % 3 == 0 { Kind::Wall } else { Kind::Medium })
        .collect();
    let mut medium_before = vec![0u32];
    for k in &kind {
        medium_before.push(medium_before.last().unwrap() + (*k != Kind::Wall) as u32);
    }
    lists.build(&cells, &sorted, &kind, &medium_before);
    let domain = domain([false; 3]);
    for i in 0..sorted.len() {
        let all = brute_force::neighbors(&domain, &sorted, i, RADIUS);
        let expected: Vec<usize> = if kind[i] == Kind::Wall {
            all.into_iter().filter(|&j| kind[j] != Kind::Wall).collect()
        } else {
            all
        };
        assert_eq!(listed(&lists, &sorted, i), expected, "particle {i}");
    }
}

/// A water slab thinner than the lists' cells allow with the full skin (8 spacings at
/// h = 1.5 Δd: 2.67 supports across the periodic z) runs with a narrowed skin, and its
/// neighbours stay the brute-force ones while the dam breaks (checked every 5 steps).
#[test]
fn a_thin_periodic_water_slab_narrows_the_skin_and_finds_every_pair() {
    let mut s = super::common::solver_of("dam-break-slab", &["numerics.h_factor=1.5"]);
    let builds = s.clock.rebuilds;
    for step in 0..60 {
        s.step(1.0).unwrap();
        if step % 5 != 4 {
            continue;
        }
        let p = &s.scene.particles;
        let support = s.scene.kernel.support();
        for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Medium) {
            let mut found = Vec::new();
            s.for_each_neighbor(i, |j, _, _| found.push(j));
            found.sort();
            assert_eq!(
                found,
                brute_force::neighbors(&s.scene.domain, &p.pos, i, support),
                "particle {i} after step {step}"
            );
        }
    }
    assert!(s.clock.rebuilds > builds, "the lists were never rebuilt");
}
