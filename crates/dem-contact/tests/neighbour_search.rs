//! Linked-cell neighbour search against brute force, the Verlet-skin guarantee, typed errors,
//! determinism and the bounded grid.

use dem_contact::neighbour::{
    EXTRA_CELLS, Levels, MAX_CELLS_PER_PARTICLE, MAX_LEVELS, NeighbourError, NeighbourList,
};
use glam::DVec2;
use proptest::prelude::*;
use rand::seq::SliceRandom;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Every level policy the tests run against.
const POLICIES: [Levels; 4] = [
    Levels::Single,
    Levels::Multi {
        ratio: 2.0,
        max_levels: 8,
    },
    Levels::Multi {
        ratio: 1.5,
        max_levels: 3,
    },
    Levels::Multi {
        ratio: 4.0,
        max_levels: MAX_LEVELS,
    },
];

/// The O(N²) reference: every pair with `|c_i − c_j| < r_i + r_j + skin`, in lexicographic order.
fn brute_force(centres: &[DVec2], radii: &[f64], skin: f64) -> Vec<[u32; 2]> {
    let mut pairs = Vec::new();
    for i in 0..centres.len() {
        for j in i + 1..centres.len() {
            if centres[i].distance(centres[j]) < radii[i] + radii[j] + skin {
                pairs.push([i as u32, j as u32]);
            }
        }
    }
    pairs
}

/// Checks the list's invariants and its equality with brute force.
fn assert_matches_brute_force(list: &NeighbourList, centres: &[DVec2], radii: &[f64]) {
    let pairs = list.pairs();
    for w in pairs.windows(2) {
        assert!(
            w[0] < w[1],
            "not sorted or duplicated: {:?} then {:?}",
            w[0],
            w[1]
        );
    }
    for &[i, j] in pairs {
        assert!(i < j, "pair [{i}, {j}] not ordered");
    }
    let expected = brute_force(centres, radii, list.skin());
    assert_eq!(
        pairs,
        expected.as_slice(),
        "pair list differs from brute force"
    );
}

fn cell_bound(list: &NeighbourList, n: usize) -> usize {
    list.level_count() * (MAX_CELLS_PER_PARTICLE * n + EXTRA_CELLS)
}

/// A random particle set: centres in a box of the given size, radii from a range.
fn random_set(
    rng: &mut ChaCha8Rng,
    n: usize,
    size: f64,
    r: std::ops::Range<f64>,
) -> (Vec<DVec2>, Vec<f64>) {
    let centres = (0..n)
        .map(|_| DVec2::new(rng.random_range(0.0..size), rng.random_range(0.0..size)))
        .collect();
    let radii = (0..n).map(|_| rng.random_range(r.clone())).collect();
    (centres, radii)
}

/// Particle sets of several kinds: uniform radii, wide spreads, identical radii, all at one
/// point, and with some radii exactly zero.
fn particle_set() -> impl Strategy<Value = (Vec<DVec2>, Vec<f64>)> {
    let point = |size: f64| (0.0..size, 0.0..size).prop_map(|(x, y)| DVec2::new(x, y));
    prop_oneof![
        // moderate spread, dense to dilute boxes
        (0usize..160, 1.0..30.0f64).prop_flat_map(move |(n, size)| (
            prop::collection::vec(point(size), n),
            prop::collection::vec(0.2..1.0f64, n)
        )),
        // wide spread
        (0usize..160, 1.0..20.0f64).prop_flat_map(move |(n, size)| (
            prop::collection::vec(point(size), n),
            prop::collection::vec(0.01..1.0f64, n)
        )),
        // identical radii
        (0usize..160, 1.0..20.0f64, 0.05..1.0f64).prop_flat_map(move |(n, size, r)| (
            prop::collection::vec(point(size), n),
            Just(vec![r; n])
        )),
        // all particles at the same point
        (0usize..60, -10.0..10.0f64, -10.0..10.0f64).prop_flat_map(|(n, x, y)| (
            Just(vec![DVec2::new(x, y); n]),
            prop::collection::vec(0.0..1.0f64, n)
        )),
        // some zero radii, very wide spread (log-uniform)
        (0usize..120, 0.5..10.0f64).prop_flat_map(move |(n, size)| (
            prop::collection::vec(point(size), n),
            prop::collection::vec(
                prop_oneof![Just(0.0), (-5.0..0.0f64).prop_map(|e| 10f64.powf(e))],
                n
            )
        )),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn pairs_equal_brute_force(
        (centres, radii) in particle_set(),
        skin in 0.001..0.5f64,
        policy in 0usize..POLICIES.len(),
    ) {
        let mut list = NeighbourList::with_levels(skin, POLICIES[policy]).unwrap();
        prop_assert!(list.update(&centres, &radii).unwrap());
        assert_matches_brute_force(&list, &centres, &radii);
        prop_assert!(list.cell_count() <= cell_bound(&list, centres.len()));
    }

    /// Reusing one list for a second, unrelated set leaves nothing stale behind.
    #[test]
    fn reused_list_equals_brute_force(
        (c1, r1) in particle_set(),
        (c2, r2) in particle_set(),
        skin in 0.001..0.5f64,
        policy in 0usize..POLICIES.len(),
    ) {
        let mut list = NeighbourList::with_levels(skin, POLICIES[policy]).unwrap();
        list.rebuild(&c1, &r1).unwrap();
        list.rebuild(&c2, &r2).unwrap();
        assert_matches_brute_force(&list, &c2, &r2);
        list.rebuild(&c1, &r1).unwrap();
        assert_matches_brute_force(&list, &c1, &r1);
    }

    /// Moves of less than skin/2 keep the list, and it still holds every pair that can touch.
    #[test]
    fn small_moves_keep_every_touching_pair(
        (centres, radii) in particle_set(),
        skin in 0.01..0.5f64,
        policy in 0usize..POLICIES.len(),
        seed in any::<u64>(),
    ) {
        let mut list = NeighbourList::with_levels(skin, POLICIES[policy]).unwrap();
        list.update(&centres, &radii).unwrap();
        let before = list.pairs().to_vec();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let moved: Vec<DVec2> = centres
            .iter()
            .map(|&c| {
                let angle = rng.random_range(0.0..std::f64::consts::TAU);
                let len = rng.random_range(0.0..0.49 * skin);
                c + len * DVec2::from_angle(angle)
            })
            .collect();
        prop_assert!(!list.update(&moved, &radii).unwrap());
        prop_assert_eq!(list.pairs(), before.as_slice());
        for [i, j] in brute_force(&moved, &radii, 0.0) {
            prop_assert!(list.pairs().binary_search(&[i, j]).is_ok(), "touching pair [{}, {}] missing", i, j);
        }
        prop_assert_eq!(list.rebuild_count(), 1);
    }
}

#[test]
fn moving_one_particle_past_half_skin_rebuilds() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut centres, radii) = random_set(&mut rng, 400, 20.0, 0.3..0.6);
    let skin = 0.1;
    for levels in POLICIES {
        let mut list = NeighbourList::with_levels(skin, levels).unwrap();
        assert!(list.update(&centres, &radii).unwrap());
        assert!(!list.update(&centres, &radii).unwrap());
        centres[123].x += 0.49 * skin;
        assert!(!list.update(&centres, &radii).unwrap());
        assert!(list.max_displacement(&centres) < 0.5 * skin);
        centres[123].y += 0.2 * skin; // now |Δc| ≈ 0.53 skin
        assert!(list.max_displacement(&centres) > 0.5 * skin);
        assert!(list.update(&centres, &radii).unwrap());
        assert_eq!(list.rebuild_count(), 2);
        assert_eq!(list.max_displacement(&centres), 0.0);
        assert_matches_brute_force(&list, &centres, &radii);
    }
}

/// The worst case the skin/2 rule is designed for: two particles just outside the list moving
/// straight at each other by (almost) skin/2 each end up (almost) touching, never overlapping.
#[test]
fn head_on_approach_closes_the_skin() {
    let skin = 0.2;
    let mut centres = vec![DVec2::ZERO, DVec2::new(2.0 + skin + 1e-9, 0.0)];
    let radii = [1.0, 1.0];
    let mut list = NeighbourList::new(skin).unwrap();
    list.update(&centres, &radii).unwrap();
    assert!(list.pairs().is_empty());
    centres[0].x += 0.4999 * skin;
    centres[1].x -= 0.4999 * skin;
    assert!(!list.update(&centres, &radii).unwrap());
    assert!(centres[0].distance(centres[1]) >= 2.0);
    centres[0].x += 1e-3;
    assert!(list.update(&centres, &radii).unwrap());
    assert_eq!(list.pairs(), &[[0, 1]]);
}

#[test]
fn growing_radius_counts_as_displacement() {
    let skin = 0.1;
    let centres = [DVec2::ZERO, DVec2::new(2.0 + skin + 1e-6, 0.0)];
    let mut radii = [1.0, 1.0];
    let mut list = NeighbourList::new(skin).unwrap();
    list.update(&centres, &radii).unwrap();
    assert!(list.pairs().is_empty());
    radii[0] = 1.04; // growth below skin/2: kept
    assert!(!list.update(&centres, &radii).unwrap());
    radii[0] = 0.5; // shrinking never triggers
    assert!(!list.update(&centres, &radii).unwrap());
    radii[0] = 1.0 + 0.6 * skin; // would overlap particle 1 after another small growth
    assert!(list.update(&centres, &radii).unwrap());
    assert_eq!(list.pairs(), &[[0, 1]]);
}

#[test]
fn changed_particle_count_rebuilds() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (centres, radii) = random_set(&mut rng, 100, 8.0, 0.2..0.5);
    let mut list = NeighbourList::new(0.05).unwrap();
    assert!(list.update(&centres, &radii).unwrap());
    assert_eq!(list.particle_count(), 100);
    assert!(list.update(&centres[..60], &radii[..60]).unwrap());
    assert_eq!(list.particle_count(), 60);
    assert_matches_brute_force(&list, &centres[..60], &radii[..60]);
    assert_eq!(list.max_displacement(&centres), f64::INFINITY);
    assert!(list.update(&centres, &radii).unwrap());
    assert_matches_brute_force(&list, &centres, &radii);
}

#[test]
fn empty_and_single_particle() {
    for levels in POLICIES {
        let mut list = NeighbourList::with_levels(0.1, levels).unwrap();
        assert!(!list.is_built());
        assert!(list.pairs().is_empty());
        assert!(list.update(&[], &[]).unwrap());
        assert!(list.is_built());
        assert!(!list.update(&[], &[]).unwrap());
        assert!(list.pairs().is_empty());
        assert_eq!(list.cell_count(), 0);
        assert_eq!(list.max_displacement(&[]), 0.0);
        assert!(list.update(&[DVec2::ONE], &[0.5]).unwrap());
        assert!(list.pairs().is_empty());
        assert_eq!(list.level_count(), 1);
    }
}

#[test]
fn zero_radii_and_all_zero() {
    let centres = [DVec2::ZERO, DVec2::new(0.05, 0.0), DVec2::new(0.3, 0.0)];
    for levels in POLICIES {
        let mut list = NeighbourList::with_levels(0.1, levels).unwrap();
        list.rebuild(&centres, &[0.0, 0.0, 0.0]).unwrap();
        assert_eq!(list.pairs(), &[[0, 1]]);
        list.rebuild(&centres, &[0.0, 0.0, 0.25]).unwrap();
        assert_matches_brute_force(&list, &centres, &[0.0, 0.0, 0.25]);
    }
}

#[test]
fn bad_input_gives_typed_errors() {
    for value in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = NeighbourList::new(value).unwrap_err();
        assert!(
            matches!(err, NeighbourError::Invalid(e) if e.name == "skin" && e.value.to_bits() == value.to_bits()),
            "{err:?}"
        );
    }
    for ratio in [1.0, 0.5, f64::NAN, f64::INFINITY] {
        let err = NeighbourList::with_levels(
            0.1,
            Levels::Multi {
                ratio,
                max_levels: 4,
            },
        )
        .unwrap_err();
        assert!(
            matches!(err, NeighbourError::Invalid(e) if e.name == "ratio" && e.value.to_bits() == ratio.to_bits())
        );
    }
    for max_levels in [0, MAX_LEVELS + 1] {
        let err = NeighbourList::with_levels(
            0.1,
            Levels::Multi {
                ratio: 2.0,
                max_levels,
            },
        )
        .unwrap_err();
        assert_eq!(err, NeighbourError::InvalidMaxLevels { value: max_levels });
    }

    let good_c = vec![DVec2::ZERO, DVec2::X, DVec2::Y, DVec2::ONE];
    let good_r = vec![0.6; 4];
    let mut list = NeighbourList::new(0.1).unwrap();
    list.update(&good_c, &good_r).unwrap();
    let pairs = list.pairs().to_vec();

    let mut c = good_c.clone();
    c[2].y = f64::NAN;
    let err = list.update(&c, &good_r).unwrap_err();
    assert!(
        matches!(err, NeighbourError::InvalidCentre { index: 2, value } if value.x == 0.0 && value.y.is_nan()),
        "{err:?}"
    );
    assert!(err.to_string().contains("particle 2"), "{err}");
    c[2].y = f64::INFINITY;
    assert!(matches!(
        list.rebuild(&c, &good_r),
        Err(NeighbourError::InvalidCentre { index: 2, .. })
    ));

    let mut r = good_r.clone();
    r[3] = f64::INFINITY;
    assert_eq!(
        list.update(&good_c, &r),
        Err(NeighbourError::InvalidRadius {
            index: 3,
            value: f64::INFINITY
        })
    );
    r[3] = -0.1;
    assert_eq!(
        list.rebuild(&good_c, &r),
        Err(NeighbourError::InvalidRadius {
            index: 3,
            value: -0.1
        })
    );
    r[3] = f64::NAN;
    assert!(matches!(
        list.update(&good_c, &r),
        Err(NeighbourError::InvalidRadius { index: 3, value }) if value.is_nan()
    ));

    assert_eq!(
        list.update(&good_c, &good_r[..3]),
        Err(NeighbourError::LengthMismatch {
            centres: 4,
            radii: 3
        })
    );
    assert_eq!(
        list.rebuild(&good_c[..1], &good_r),
        Err(NeighbourError::LengthMismatch {
            centres: 1,
            radii: 4
        })
    );

    // Errors leave the list as it was.
    assert_eq!(list.pairs(), pairs.as_slice());
    assert_eq!(list.rebuild_count(), 1);
    assert!(!list.update(&good_c, &good_r).unwrap());
}

#[test]
fn deterministic_and_independent_of_order() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let (centres, radii) = random_set(&mut rng, 2000, 40.0, 0.05..0.8);
    for levels in POLICIES {
        let mut a = NeighbourList::with_levels(0.05, levels).unwrap();
        let mut b = NeighbourList::with_levels(0.05, levels).unwrap();
        a.rebuild(&centres, &radii).unwrap();
        b.rebuild(&centres, &radii).unwrap();
        assert_eq!(a.pairs(), b.pairs());
        let first = a.pairs().to_vec();
        a.rebuild(&centres, &radii).unwrap();
        assert_eq!(a.pairs(), first.as_slice());

        // Build from a shuffled order and map the pairs back to the original indices.
        let mut perm: Vec<usize> = (0..centres.len()).collect();
        perm.shuffle(&mut rng);
        let pc: Vec<DVec2> = perm.iter().map(|&k| centres[k]).collect();
        let pr: Vec<f64> = perm.iter().map(|&k| radii[k]).collect();
        b.rebuild(&pc, &pr).unwrap();
        let mut mapped: Vec<[u32; 2]> = b
            .pairs()
            .iter()
            .map(|&[i, j]| {
                let (i, j) = (perm[i as usize] as u32, perm[j as usize] as u32);
                [i.min(j), i.max(j)]
            })
            .collect();
        mapped.sort_unstable();
        assert_eq!(mapped, first);
    }
}

#[test]
fn single_and_multilevel_agree_on_wide_grading() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    // A few boulders among many grains: d_max / d_min = 100.
    let (mut centres, mut radii) = random_set(&mut rng, 3000, 15.0, 0.01..0.03);
    let (bc, br) = random_set(&mut rng, 20, 15.0, 0.5..1.0);
    centres.extend(bc);
    radii.extend(br);
    let mut single = NeighbourList::new(0.005).unwrap();
    single.rebuild(&centres, &radii).unwrap();
    assert_eq!(single.level_count(), 1);
    let mut multi = NeighbourList::with_levels(
        0.005,
        Levels::Multi {
            ratio: 2.0,
            max_levels: 8,
        },
    )
    .unwrap();
    multi.rebuild(&centres, &radii).unwrap();
    assert!(multi.level_count() >= 3, "{}", multi.level_count());
    assert_eq!(single.pairs(), multi.pairs());
    assert_matches_brute_force(&multi, &centres, &radii);
}

#[test]
fn far_away_particle_keeps_the_grid_small() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let n = 1000;
    for far in [
        DVec2::new(1e6, 1e6),
        DVec2::new(-1e6, 3.0),
        DVec2::new(0.5, 1e300),
    ] {
        let (mut centres, mut radii) = random_set(&mut rng, n - 1, 30.0, 0.2..0.5);
        centres.push(far);
        radii.push(0.4);
        for levels in POLICIES {
            let mut list = NeighbourList::with_levels(0.05, levels).unwrap();
            list.rebuild(&centres, &radii).unwrap();
            assert!(
                list.cell_count() <= MAX_CELLS_PER_PARTICLE * n + EXTRA_CELLS * list.level_count(),
                "{} cells for {n} particles ({levels:?})",
                list.cell_count()
            );
            assert_matches_brute_force(&list, &centres, &radii);
        }
    }
}

/// Centres near ±f64::MAX: the bounding box overflows; the list falls back to one cell and
/// stays exact.
#[test]
fn extreme_coordinates_stay_exact() {
    let centres = [
        DVec2::new(f64::MAX, 0.0),
        DVec2::new(-f64::MAX, 0.0),
        DVec2::new(0.0, 0.0),
        DVec2::new(0.5, 0.0),
        DVec2::new(f64::MAX, -f64::MAX),
    ];
    let radii = [1.0, 1.0, 0.3, 0.3, 1e300];
    for levels in POLICIES {
        let mut list = NeighbourList::with_levels(0.1, levels).unwrap();
        list.rebuild(&centres, &radii).unwrap();
        assert_matches_brute_force(&list, &centres, &radii);
        assert!(list.cell_count() <= cell_bound(&list, centres.len()));
    }
}

#[test]
fn dense_pack_matches_brute_force() {
    // A jittered square lattice of touching discs: the typical DEM case.
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut centres = Vec::new();
    let mut radii = Vec::new();
    for y in 0..60 {
        for x in 0..60 {
            let jitter = DVec2::new(rng.random_range(-0.02..0.02), rng.random_range(-0.02..0.02));
            centres.push(DVec2::new(x as f64, y as f64) + jitter);
            radii.push(rng.random_range(0.45..0.55));
        }
    }
    for levels in POLICIES {
        let mut list = NeighbourList::with_levels(0.1, levels).unwrap();
        list.update(&centres, &radii).unwrap();
        assert_matches_brute_force(&list, &centres, &radii);
        assert!(list.pairs().len() > 3 * centres.len() / 2);
    }
}
