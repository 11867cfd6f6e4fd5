//! RVEs cut by the specimen's outline (`BaseRule::CutByOutline`): which particles are
//! members, and the stress of a cut RVE under a known uniform stress.
//!
//! **The exact expected value.** A square tessellation of cells of side a filling a box is
//! loaded by a uniform stress σ: every face between cells i and j (unit normal n from i to
//! j, midpoint x_f) carries −σ n a t on j, and every face on the box's edge carries the
//! traction of the platens, σ n_out a t, as an external force at its midpoint. For the
//! union Ω of any set of cells, the forces from outside Ω act on the faces of ∂Ω, those on
//! the box's edge included, as σ n_Ω a t; the midpoint rule is exact for the linear x, so
//! Σ f ⊗ x_f = t σ ∮ n ⊗ x ds = t σ |Ω|. A cut RVE is such a union, so its Love–Weber
//! average (`contact_stress`, over the members' area |Ω|) is σ to round-off, as for a whole
//! RVE.

use dem_homog::glam::{DMat2, DVec2};
use dem_homog::{
    BaseRule, ContactForce, ExternalForce, RveIssue, RveOptions, RveSet, Snapshot, SpecimenOutline,
};
use std::f64::consts::PI;

/// The n × n square tessellation of side `a` filling [0, n a]², loaded by `sigma` on
/// every inner face and by the platens' traction on every outer face.
fn loaded_box(n: usize, a: f64, sigma: DMat2) -> Snapshot {
    let centre = |i: usize, j: usize| DVec2::new((i as f64 + 0.5) * a, (j as f64 + 0.5) * a);
    let centres: Vec<DVec2> = (0..n * n).map(|k| centre(k % n, k / n)).collect();
    let d = (4.0 * a * a / PI).sqrt();
    let mut s = Snapshot::at_rest(&centres, &vec![d; centres.len()]).unwrap();
    s.thickness = 0.1;
    let t = s.thickness;
    for (k, &c) in centres.iter().enumerate() {
        let (i, j) = (k % n, k / n);
        // Inner faces to the right and above.
        for (di, dj, other) in [(1, 0, k + 1), (0, 1, k + n)] {
            if i + di < n && j + dj < n {
                let normal = DVec2::new(di as f64, dj as f64);
                s.contacts.push(ContactForce {
                    pair: [k as u32, other as u32],
                    point: c + 0.5 * a * normal,
                    force_on_j: -(sigma * normal) * a * t,
                });
            }
        }
        // Outer faces: the platens push with σ n_out on the face.
        let outward = [
            (i == 0, -DVec2::X),
            (i + 1 == n, DVec2::X),
            (j == 0, -DVec2::Y),
            (j + 1 == n, DVec2::Y),
        ];
        for (on_edge, normal) in outward {
            if on_edge {
                s.external.push(ExternalForce {
                    particle: k as u32,
                    point: c + 0.5 * a * normal,
                    force: (sigma * normal) * a * t,
                });
            }
        }
    }
    s
}

fn sigma() -> DMat2 {
    // Biaxial compression with shear, symmetric.
    DMat2::from_cols(DVec2::new(-1.0e7, 0.3e7), DVec2::new(0.3e7, -2.0e7))
}

fn max_abs(m: DMat2) -> f64 {
    m.to_cols_array()
        .iter()
        .fold(0.0f64, |x, &e| x.max(e.abs()))
}

#[test]
fn cut_rves_average_a_uniform_stress_exactly() {
    let (n, a) = (16usize, 0.01);
    let s = loaded_box(n, a, sigma());
    let outline = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::splat(n as f64 * a)).unwrap();
    for size in [3.0, 7.0, 39.0] {
        let options = RveOptions::new(size)
            .unwrap()
            .with_bases(BaseRule::CutByOutline);
        let rves = RveSet::new(&s, &outline, options).unwrap();
        // Every particle is a base particle.
        assert_eq!(rves.len(), n * n);
        let (mut cut, mut whole) = (0, 0);
        for r in rves.evaluate(&s).unwrap().records {
            let (i, j) = (r.base % n, r.base / n);
            let on_edge = i == 0 || j == 0 || i + 1 == n || j + 1 == n;
            if on_edge {
                // The base particle touches a platen: eq. 21's polygon cannot enclose it.
                assert_eq!(r.averages, Err(RveIssue::BaseOnBoundary), "base {i}, {j}");
                continue;
            }
            let av = r
                .averages
                .unwrap_or_else(|e| panic!("RVE{size} at {i}, {j}: {e:?}"));
            let err = max_abs(av.contact_stress - sigma());
            assert!(
                err < 1e-12 * max_abs(sigma()),
                "RVE{size} at {i}, {j}: {} against {}",
                av.contact_stress,
                sigma()
            );
            // The members' area is that of the cells they are.
            assert!((av.member_area / (a * a) - r.members as f64).abs() < 1e-9);
            if outline.contains_disc(r.reference_position, rves.radius()) {
                whole += 1;
            } else {
                cut += 1;
            }
        }
        // RVE39 (radius 0.195 m) leaves the 0.16 m box everywhere.
        assert!(cut >= 4 * (n - 3), "RVE{size}: only {cut} cut RVEs checked");
        if size == 39.0 {
            assert_eq!(whole, 0);
        }
    }
}

#[test]
fn cut_rves_keep_only_members_inside_the_outline() {
    // A 10 × 10 lattice of unit cells; the outline is its left half, x in [0, 5].
    let pts: Vec<DVec2> = (0..100)
        .map(|k| DVec2::new((k % 10) as f64 + 0.5, (k / 10) as f64 + 0.5))
        .collect();
    let snap = Snapshot::at_rest(&pts, &vec![1.0; 100]).unwrap();
    let outline = SpecimenOutline::rectangle(DVec2::ZERO, DVec2::new(5.0, 10.0)).unwrap();
    let size = 5.0;
    let radius = 0.5 * size;
    let rves = RveSet::new(
        &snap,
        &outline,
        RveOptions::new(size)
            .unwrap()
            .with_bases(BaseRule::CutByOutline),
    )
    .unwrap();
    // The bases are the 50 particles with x < 5, ascending.
    let expected_bases: Vec<u32> = (0..100u32).filter(|&k| k % 10 < 5).collect();
    assert_eq!(rves.bases(), expected_bases.as_slice());
    for (k, &b) in rves.bases().iter().enumerate() {
        // Brute force: every particle within the radius and left of x = 5.
        let xb = pts[b as usize];
        let expected: Vec<u32> = (0..100u32)
            .filter(|&j| {
                let p = pts[j as usize];
                p.x < 5.0 && (p - xb).length() <= radius
            })
            .collect();
        assert_eq!(rves.members(k), expected.as_slice(), "base {b}");
    }
    // The paper's rule on the same outline keeps only the circles that fit: centres at
    // x = 2.5 and 2.5 <= y <= 7.5, i.e. the rows 2 to 7.
    let paper = RveSet::new(&snap, &outline, RveOptions::new(size).unwrap()).unwrap();
    assert_eq!(paper.bases(), &[22, 32, 42, 52, 62, 72]);
    // Where both rules have the RVE, it is the same one.
    for (k, &b) in paper.bases().iter().enumerate() {
        let c = rves.bases().iter().position(|&x| x == b).unwrap();
        assert_eq!(paper.members(k), rves.members(c));
    }
}
