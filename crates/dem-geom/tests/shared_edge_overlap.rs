//! Two cells of a tessellation touch along a shared edge: their overlap is nothing (or a
//! strip of round-off width), never a polygon larger than either cell.
//!
//! Before the half-plane intersection learned that two facing edges with no room between
//! them leave no interior, round-off could drop one of them and return an overlap several
//! times the cells' own area (about 1 pair in 400 with rotations of 10⁻¹⁵ rad): in a bonded
//! lattice that was a force of 10⁸ N out of nowhere, which blew the L-shape test up at
//! Δt = 1e-6 s.

mod common;

use common::{reference_overlap, world};
use dem_geom::{ConvexPolygon, Pose, glam::DVec2, overlap, planar::convex_hull};

/// xorshift64*: reproducible random numbers without a dependency.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

fn from_bits(bits: &[(u64, u64)]) -> Vec<DVec2> {
    bits.iter()
        .map(|&(x, y)| DVec2::new(f64::from_bits(x), f64::from_bits(y)))
        .collect()
}

#[test]
fn the_l_shape_cells_that_blew_up_do_not_overlap() {
    // Cells 1803 and 1853 of the L-shape lattice (spacing 1 cm, seed 2001) at step 64 of
    // the run at Δt = 1e-6 s, to the bit: they share an edge and are rotated by 1e-16 rad.
    let a = from_bits(&[
        (0x3f77117ac558ad8f, 0x3f70fcef1cae4e79),
        (0xbf7e6f9a65c320b1, 0x3f6a89aca20c5ef2),
        (0xbf7f603dfadeba31, 0x3f685bb44e8de072),
        (0xbf3227ab62c46f10, 0xbf76d90f677c6007),
        (0x3f6df50d9ef3429e, 0xbf746584eaf93507),
    ]);
    let b = from_bits(&[
        (0xbf46a2697495e180, 0x3f7e8d0ecbd05bfb),
        (0xbf6018d1614e9860, 0x3f7e8d0ecbd05bfb),
        (0xbf7ac19a228e9970, 0xbf73883f41e09205),
        (0x3f7abf7b088d34d0, 0xbf6fa04cec70e60a),
        (0x3f7ddaafb4c61910, 0xbf63c005cc467c8a),
    ]);
    let (a, b) = (
        ConvexPolygon::new(&a).unwrap(),
        ConvexPolygon::new(&b).unwrap(),
    );
    let pa = Pose::new(
        DVec2::new(
            f64::from_bits(0x3fd1af64399ab8fb),
            f64::from_bits(0x3fdf02976e85238a),
        ),
        f64::from_bits(0x3ca6a53daef6a0a3),
    );
    let pb = Pose::new(
        DVec2::new(
            f64::from_bits(0x3fd1a0ac388de6de),
            f64::from_bits(0x3fdf85cbc4d0be90),
        ),
        f64::from_bits(0x3cc4d219fa8af4ec),
    );
    let (reference, _) = reference_overlap(&world(&a, &pa), &world(&b, &pb));
    assert!(reference < 1e-18, "the reference sees {reference:e}");
    if let Some(o) = overlap(&a, &pa, &b, &pb) {
        assert!(
            o.area < 1e-18,
            "an overlap of {:e} m² between cells of {:e} m²",
            o.area,
            a.area()
        );
    }
}

/// A random pair of convex cells on either side of the edge p → q, both with that edge.
fn shared_edge_pair(rng: &mut Rng) -> Option<((ConvexPolygon, DVec2), (ConvexPolygon, DVec2))> {
    let p = DVec2::new(rng.uniform(-1.0, 0.0), rng.uniform(-0.2, 0.2));
    let q = DVec2::new(rng.uniform(0.2, 1.0), rng.uniform(-0.2, 0.2));
    let mut cell = |side: f64| {
        let normal = (q - p).normalize().perp() * side;
        let mut points = vec![p, q];
        for _ in 0..(2 + (rng.uniform(0.0, 3.0) as usize)) {
            let t = rng.uniform(-0.3, 1.3);
            points.push(p + (q - p) * t + normal * rng.uniform(0.2, 1.0));
        }
        ConvexPolygon::new_placed(&convex_hull(&points)).ok()
    };
    Some((cell(1.0)?, cell(-1.0)?))
}

#[test]
fn cells_sharing_an_edge_never_overlap_more_than_round_off() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut pairs = 0;
    while pairs < 20_000 {
        let Some(((a, ca), (b, cb))) = shared_edge_pair(&mut rng) else {
            continue;
        };
        pairs += 1;
        // Rotations and shifts of round-off size, as a lattice at rest has them.
        let pa = Pose::new(
            ca + DVec2::splat(rng.uniform(-1e-16, 1e-16)),
            rng.uniform(-1e-15, 1e-15),
        );
        let pb = Pose::new(cb, rng.uniform(-1e-15, 1e-15));
        let (reference, _) = reference_overlap(&world(&a, &pa), &world(&b, &pb));
        let smaller = a.area().min(b.area());
        if let Some(o) = overlap(&a, &pa, &b, &pb) {
            assert!(
                o.area <= 1e-12 * smaller && (o.area - reference).abs() <= 1e-12 * smaller,
                "pair {pairs}: overlap {:e}, reference {reference:e}, cells {smaller:e}",
                o.area
            );
        }
    }
}

#[test]
fn facing_edges_pressed_together_overlap_by_the_strip() {
    // The same pairs moved into each other by a depth δ: a strip of width δ along the
    // shared edge, as the independent clipper finds it, down to δ = 1e-10 of the size.
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let mut pairs = 0;
    while pairs < 5_000 {
        let Some(((a, ca), (b, cb))) = shared_edge_pair(&mut rng) else {
            continue;
        };
        pairs += 1;
        let depth = 10f64.powf(rng.uniform(-10.0, -3.0));
        // Move b along the normal of the shared edge, into a.
        let wa = world(&a, &Pose::from_position(ca));
        let towards = (ca - cb).normalize();
        let pb = Pose::from_position(cb + towards * depth);
        let (reference, _) = reference_overlap(&wa, &world(&b, &pb));
        let o = overlap(&a, &Pose::from_position(ca), &b, &pb).unwrap_or_else(|| {
            panic!("pair {pairs}: no overlap at depth {depth:e} ({reference:e})")
        });
        // Round-off of the vertices (~1e-16 of the unit size) moves a strip's area by
        // ~1e-16: the floor 64·ε, as in the other overlap tests.
        assert!(
            (o.area - reference).abs() <= 1e-9 * reference + 64.0 * f64::EPSILON,
            "pair {pairs}, depth {depth:e}: {:e} vs {reference:e}",
            o.area
        );
    }
}
