//! The plain data of the plots, taken from a simulation: polygons, walls, fields, broken
//! bonds and the segments that draw them.

use dem_core::SimulationView;
use dem_core::geom::{Pose, Wall, glam::DVec2};
use dem_core::mesh::SharedEdge;

/// The particles' polygons now: each one's vertices in the world frame (m).
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(4, 0.01).unwrap(), Pose::from_position(DVec2::X), 1000.0);
/// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
/// let polygons = dem_plot::polygons(&sim);
/// assert_eq!(polygons.len(), 1);
/// assert_eq!(polygons[0].len(), 4);
/// assert!(polygons[0].iter().all(|v| (v.distance(DVec2::X) - 0.01).abs() < 1e-12));
/// ```
pub fn polygons<S: SimulationView + ?Sized>(sim: &S) -> Vec<Vec<DVec2>> {
    (0..sim.particle_count())
        .map(|i| {
            let pose = Pose::new(sim.position(i), sim.angle(i));
            sim.shape(i).world_vertices(&pose).collect()
        })
        .collect()
}

/// The particles' displacements since `start` (their centroids then, m), as lengths (m).
/// A particle without a start position gets NaN (drawn as "no value").
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(4, 0.01).unwrap(), Pose::default(), 1000.0);
/// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
/// assert_eq!(dem_plot::displacements(&sim, &[DVec2::new(0.0, 0.003)]), [0.003]);
/// assert!(dem_plot::displacements(&sim, &[])[0].is_nan());
/// ```
pub fn displacements<S: SimulationView + ?Sized>(sim: &S, start: &[DVec2]) -> Vec<f64> {
    (0..sim.particle_count())
        .map(|i| {
            start
                .get(i)
                .map_or(f64::NAN, |s| sim.position(i).distance(*s))
        })
        .collect()
}

/// The particles' speeds now (m/s).
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(4, 0.01).unwrap(), Pose::default(), 1000.0)
///     .with_velocity(DVec2::new(3.0, 4.0), 0.0);
/// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
/// assert_eq!(dem_plot::speeds(&sim), [5.0]);
/// ```
pub fn speeds<S: SimulationView + ?Sized>(sim: &S) -> Vec<f64> {
    (0..sim.particle_count())
        .map(|i| sim.velocity(i).length())
        .collect()
}

/// The walls as segments to draw in the view from `min` to `max`: a segment wall is its
/// two ends, a half-plane the part of its surface line inside the view (a half-plane
/// whose line misses the view is left out).
///
/// ```
/// use dem_core::geom::{Wall, glam::DVec2};
/// let floor = Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap();
/// let lines = dem_plot::wall_lines(&[floor], DVec2::new(-1.0, -1.0), DVec2::new(2.0, 1.0));
/// assert_eq!(lines, [[DVec2::new(2.0, 0.0), DVec2::new(-1.0, 0.0)]]);
/// let above = Wall::half_plane(DVec2::new(0.0, 5.0), DVec2::Y).unwrap();
/// assert!(dem_plot::wall_lines(&[above], DVec2::new(-1.0, -1.0), DVec2::ONE).is_empty());
/// ```
pub fn wall_lines(walls: &[Wall], min: DVec2, max: DVec2) -> Vec<[DVec2; 2]> {
    walls
        .iter()
        .filter_map(|w| match *w {
            Wall::Segment { start, end } => Some([start, end]),
            Wall::HalfPlane { point, normal } => {
                clip_line(point, DVec2::new(-normal.y, normal.x), min, max)
            }
        })
        .collect()
}

/// The part inside the box [`min`, `max`] of the line through `p` along `d`
/// (Liang–Barsky), if any.
fn clip_line(p: DVec2, d: DVec2, min: DVec2, max: DVec2) -> Option<[DVec2; 2]> {
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for (p, d, lo, hi) in [(p.x, d.x, min.x, max.x), (p.y, d.y, min.y, max.y)] {
        if d == 0.0 {
            if p < lo || p > hi {
                return None;
            }
        } else {
            let (a, b) = ((lo - p) / d, (hi - p) / d);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
    }
    (t0 < t1 && t0.is_finite() && t1.is_finite()).then(|| [p + d * t0, p + d * t1])
}

/// The bonds of `reference` (pairs sorted, the bonds at the start of the run) that `sim`
/// no longer holds: the broken bonds, sorted.
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(4, 0.01).unwrap(), Pose::default(), 1000.0);
/// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
/// // This simulation has no bonds: every bond of the reference is broken.
/// assert_eq!(dem_plot::broken_bonds(&[[0, 1], [1, 2]], &sim), [[0, 1], [1, 2]]);
/// ```
pub fn broken_bonds<S: SimulationView + ?Sized>(reference: &[[u32; 2]], sim: &S) -> Vec<[u32; 2]> {
    let mut now: Vec<[u32; 2]> = sim.bonds().iter().map(|b| b.pair).collect();
    now.sort_unstable();
    let mut broken: Vec<[u32; 2]> = reference
        .iter()
        .copied()
        .filter(|p| now.binary_search(p).is_err())
        .collect();
    broken.sort_unstable();
    broken.dedup();
    broken
}

/// Segments between the two particles' centroids now, one per pair (pairs naming a
/// particle the simulation does not have are left out).
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let sq = ConvexPolygon::regular(4, 0.01).unwrap();
/// let sim = Simulation::builder(law)
///     .particle(Particle::new(sq.clone(), Pose::default(), 1000.0))
///     .particle(Particle::new(sq, Pose::from_position(DVec2::X), 1000.0))
///     .dt(1e-5).build().unwrap();
/// assert_eq!(dem_plot::centroid_segments(&sim, &[[0, 1], [0, 7]]), [[DVec2::ZERO, DVec2::X]]);
/// ```
pub fn centroid_segments<S: SimulationView + ?Sized>(
    sim: &S,
    pairs: &[[u32; 2]],
) -> Vec<[DVec2; 2]> {
    let n = sim.particle_count();
    pairs
        .iter()
        .filter(|p| (p[0] as usize) < n && (p[1] as usize) < n)
        .map(|p| [sim.position(p[0] as usize), sim.position(p[1] as usize)])
        .collect()
}

/// The shared edges of `pairs` (from `adjacency`, sorted by pair as
/// [`Specimen::adjacency`](dem_core::mesh::Specimen::adjacency) gives it, in the
/// configuration where particle `i` had the pose `reference[i]`), each carried rigidly
/// with the first particle of its pair to its pose `now[i]`: the crack along the faces
/// that came apart. Pairs that are not in `adjacency` or name a particle without a pose
/// are left out.
///
/// ```
/// use dem_core::geom::{Pose, glam::DVec2};
/// use dem_core::mesh::SharedEdge;
/// let edge = SharedEdge { pair: [0, 1], endpoints: [DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0)], length: 1.0, gap: 0.0 };
/// let start = [Pose::from_position(DVec2::new(0.5, 0.5)), Pose::from_position(DVec2::new(1.5, 0.5))];
/// // Particle 0 moved by (0, 2): its face moved with it.
/// let now = [Pose::from_position(DVec2::new(0.5, 2.5)), start[1]];
/// let cracks = dem_plot::shared_edge_segments(&[edge], &start, &now, &[[0, 1], [1, 2]]);
/// assert_eq!(cracks.len(), 1);
/// assert!(cracks[0][0].distance(DVec2::new(1.0, 2.0)) < 1e-12);
/// ```
pub fn shared_edge_segments(
    adjacency: &[SharedEdge],
    reference: &[Pose],
    now: &[Pose],
    pairs: &[[u32; 2]],
) -> Vec<[DVec2; 2]> {
    pairs
        .iter()
        .filter_map(|pair| {
            let k = adjacency.binary_search_by_key(pair, |e| e.pair).ok()?;
            let e = &adjacency[k];
            let i = pair[0] as usize;
            let (from, to) = (reference.get(i)?, now.get(i)?);
            let carry = |p: DVec2| to.transform_point(from.inverse_transform_point(p));
            Some([carry(e.endpoints[0]), carry(e.endpoints[1])])
        })
        .collect()
}

/// The particles' poses now.
///
/// ```
/// use dem_core::prelude::*;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(4, 0.01).unwrap(), Pose::new(DVec2::X, 0.5), 1000.0);
/// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
/// assert_eq!(dem_plot::poses(&sim)[0].position, DVec2::X);
/// ```
pub fn poses<S: SimulationView + ?Sized>(sim: &S) -> Vec<Pose> {
    (0..sim.particle_count())
        .map(|i| Pose::new(sim.position(i), sim.angle(i)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_slanted_line_is_clipped_to_the_box() {
        let [a, b] = clip_line(
            DVec2::ZERO,
            DVec2::new(1.0, 1.0),
            DVec2::splat(-1.0),
            DVec2::new(2.0, 0.5),
        )
        .unwrap();
        assert_eq!(a, DVec2::splat(-1.0));
        assert_eq!(b, DVec2::splat(0.5));
        assert!(clip_line(DVec2::new(5.0, 0.0), DVec2::Y, DVec2::ZERO, DVec2::ONE).is_none());
    }
}
