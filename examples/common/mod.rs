//! Helpers shared by the examples.
#![allow(dead_code)]

pub mod chart;
pub mod cli;
pub mod glued_nuts;
pub mod honeycomb;
pub mod pile;
pub mod svg;

use dem_core::prelude::*;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// A random convex polygon: 5 to 8 vertices at sorted random angles on an ellipse of mean
/// radius `radius`, rejecting slivers (less than half the area of the circle).
pub fn random_polygon(rng: &mut ChaCha8Rng, radius: f64) -> ConvexPolygon {
    loop {
        let n = rng.random_range(5..=8);
        let mut angles: Vec<f64> = (0..n)
            .map(|_| rng.random_range(0.0..std::f64::consts::TAU))
            .collect();
        angles.sort_by(f64::total_cmp);
        let stretch = rng.random_range(0.75..1.25);
        let vertices: Vec<DVec2> = angles
            .iter()
            .map(|a| DVec2::new(stretch * a.cos(), a.sin() / stretch) * radius)
            .collect();
        if let Ok(p) = ConvexPolygon::new(&vertices)
            && p.area() > 0.5 * std::f64::consts::PI * radius * radius
        {
            return p;
        }
    }
}

/// The shared edges of the broken bonds `pairs` in the particles' current places: each
/// edge (from `adjacency`, sorted by pair, in the reference configuration where particle
/// `i` had its centroid at `centroids[i]`) carried rigidly with the first particle of its
/// pair, whose pose is now `poses[i]`. Pairs that are not in `adjacency` are skipped.
pub fn broken_edges(
    adjacency: &[dem_core::mesh::SharedEdge],
    centroids: &[DVec2],
    poses: &[Pose],
    pairs: impl IntoIterator<Item = [u32; 2]>,
) -> Vec<[DVec2; 2]> {
    pairs
        .into_iter()
        .filter_map(|pair| {
            let k = adjacency.binary_search_by_key(&pair, |e| e.pair).ok()?;
            let e = &adjacency[k];
            let i = pair[0] as usize;
            let carry = |p: DVec2| poses[i].transform_point(p - centroids[i]);
            Some([carry(e.endpoints[0]), carry(e.endpoints[1])])
        })
        .collect()
}
