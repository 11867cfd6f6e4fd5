//! Fuzzing the serde readers of dem-geom (see `common/fuzz.rs`): random bytes, edited
//! JSON and JSON with one field replaced give an error or a valid value, never a panic.
//!
//! Validity is checked independently of the reader: a wall has finite points and a unit
//! normal (to 1e-12, the constructors' tolerance); a convex polygon has 3 to
//! `MAX_VERTICES` finite vertices turning left at every corner, a positive finite area and
//! polar moment, and is what `ConvexPolygon::new` makes of its vertices; a simple polygon
//! likewise. The plain data types (poses, boxes, overlaps) carry no invariant beyond what
//! JSON can hold; for them only the absence of panics is checked, and a deserialised
//! overlap cache must give the same overlap as no cache.

#[path = "common/fuzz.rs"]
mod fuzz;

use dem_geom::{
    Aabb, ConvexPolygon, Crossing, EdgeOrigin, MAX_VERTICES, Overlap, OverlapCache, Pose,
    SimplePolygon, Wall, glam::DVec2, overlap_relative, overlap_relative_cached,
};
use proptest::prelude::*;

fn valid_wall(w: &Wall) -> Result<(), String> {
    let n = w.normal();
    let points = match *w {
        Wall::HalfPlane { point, normal } => {
            if normal != n {
                return Err(format!("normal {normal} but normal() {n}"));
            }
            [point, point]
        }
        Wall::Segment { start, end } => {
            if start == end {
                return Err("a segment of zero length".into());
            }
            [start, end]
        }
    };
    fuzz::finite(
        "wall",
        &[points[0].x, points[0].y, points[1].x, points[1].y],
    )?;
    if !n.is_finite() || (n.length() - 1.0).abs() > 1e-12 {
        return Err(format!("normal {n} of length {}", n.length()));
    }
    Ok(())
}

fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

fn valid_convex(p: &ConvexPolygon) -> Result<(), String> {
    let v = p.vertices();
    if !(3..=MAX_VERTICES).contains(&v.len()) {
        return Err(format!("{} vertices", v.len()));
    }
    fuzz::finite(
        "vertices",
        &v.iter().flat_map(|q| [q.x, q.y]).collect::<Vec<_>>(),
    )?;
    let n = v.len();
    for k in 0..n {
        let (a, b, c) = (v[k], v[(k + 1) % n], v[(k + 2) % n]);
        if cross(b - a, c - b) <= 0.0 {
            return Err(format!("corner {} does not turn left", (k + 1) % n));
        }
    }
    let (area, j, r) = (p.area(), p.polar_moment(), p.bounding_radius());
    if !(area.is_finite() && area > 0.0 && j.is_finite() && j > 0.0 && r.is_finite() && r > 0.0) {
        return Err(format!("area {area}, polar moment {j}, radius {r}"));
    }
    // Built again from its own vertices it is the same polygon, up to the round-off of
    // placing the centroid at the origin again (~ε of the size per coordinate).
    let q = ConvexPolygon::new(v).map_err(|e| format!("its own vertices are refused: {e}"))?;
    let close = q.vertex_count() == n
        && q.vertices()
            .iter()
            .zip(v)
            .all(|(a, b)| (*a - *b).length() <= 1e-12 * r)
        && (q.area() - area).abs() <= 1e-12 * area;
    if !close {
        return Err(format!("ConvexPolygon::new of its vertices gives {q:?}"));
    }
    Ok(())
}

fn valid_simple(p: &SimplePolygon) -> Result<(), String> {
    let v = p.vertices();
    fuzz::finite(
        "vertices",
        &v.iter().flat_map(|q| [q.x, q.y]).collect::<Vec<_>>(),
    )?;
    if !(p.area().is_finite() && p.area() > 0.0) {
        return Err(format!("area {}", p.area()));
    }
    let q = SimplePolygon::new(v).map_err(|e| format!("its own vertices are refused: {e}"))?;
    if (q.area() - p.area()).abs() > 1e-12 * p.area() {
        return Err(format!("SimplePolygon::new of its vertices gives {q:?}"));
    }
    Ok(())
}

fn no_check<T>(_: &T) -> Result<(), String> {
    Ok(())
}

/// A deserialised cache, used for two overlapping squares and two overlapping hexagons,
/// gives what the cold computation gives.
fn usable_cache(cache: &OverlapCache) -> Result<(), String> {
    let square = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
    let hex = ConvexPolygon::regular(6, 1.0).unwrap();
    for (p, offset) in [
        (&square, DVec2::new(0.9, 0.1)),
        (&hex, DVec2::new(1.5, 0.2)),
    ] {
        let cold = overlap_relative(p.vertices(), p.vertices(), offset).map(|o| o.area);
        let mut c = *cache;
        let warm =
            overlap_relative_cached(p.vertices(), p.vertices(), offset, &mut c).map(|o| o.area);
        match (cold, warm) {
            (Some(a), Some(b)) if (a - b).abs() <= 1e-12 => {}
            (None, None) => {}
            _ => return Err(format!("warm {warm:?} against cold {cold:?}")),
        }
    }
    Ok(())
}

fn wall_samples() -> Vec<String> {
    fuzz::samples(&[
        Wall::half_plane(DVec2::new(0.0, -1.0), DVec2::Y).unwrap(),
        Wall::half_plane(DVec2::new(0.3, 2.0), DVec2::new(1.0, -1.0).normalize()).unwrap(),
        Wall::segment(DVec2::new(-1.0, 0.0), DVec2::new(1.0, 0.5)).unwrap(),
    ])
}

fn convex_samples() -> Vec<String> {
    fuzz::samples(&[
        ConvexPolygon::regular(5, 0.01).unwrap(),
        ConvexPolygon::rectangle(2.0, 0.5).unwrap(),
        ConvexPolygon::new(&[DVec2::ZERO, DVec2::X, DVec2::new(0.2, 0.7)]).unwrap(),
    ])
}

fn simple_samples() -> Vec<String> {
    fuzz::samples(&[SimplePolygon::new(&[
        DVec2::ZERO,
        DVec2::new(2.0, 0.0),
        DVec2::new(2.0, 1.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(1.0, 2.0),
        DVec2::new(0.0, 2.0),
    ])
    .unwrap()])
}

/// A cache filled by a real overlap, so the samples hold meaningful edges.
fn cache_samples() -> Vec<String> {
    let square = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
    let mut cache = OverlapCache::default();
    overlap_relative_cached(
        square.vertices(),
        square.vertices(),
        DVec2::new(0.9, 0.1),
        &mut cache,
    );
    assert!(!cache.is_empty());
    fuzz::samples(&[cache])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn wall_reader(case in fuzz::case()) {
        fuzz::fuzz::<Wall>(&wall_samples(), &case, valid_wall)?;
    }

    #[test]
    fn convex_polygon_reader(case in fuzz::case()) {
        fuzz::fuzz::<ConvexPolygon>(&convex_samples(), &case, valid_convex)?;
    }

    #[test]
    fn simple_polygon_reader(case in fuzz::case()) {
        fuzz::fuzz::<SimplePolygon>(&simple_samples(), &case, valid_simple)?;
    }

    #[test]
    fn plain_data_readers(case in fuzz::case()) {
        let pose = fuzz::samples(&[Pose::new(DVec2::new(1.0, 2.0), 0.5)]);
        fuzz::fuzz::<Pose>(&pose, &case, no_check)?;
        let aabb = fuzz::samples(&[Aabb { min: DVec2::ZERO, max: DVec2::ONE }]);
        fuzz::fuzz::<Aabb>(&aabb, &case, no_check)?;
        let o = fuzz::samples(&[overlap_relative(
            ConvexPolygon::regular(6, 1.0).unwrap().vertices(),
            ConvexPolygon::regular(6, 1.0).unwrap().vertices(),
            DVec2::new(1.5, 0.2),
        )
        .unwrap()]);
        fuzz::fuzz::<Overlap>(&o, &case, no_check)?;
        let origins = fuzz::samples(&[EdgeOrigin::A(1), EdgeOrigin::B(2), EdgeOrigin::Both(0, 3)]);
        fuzz::fuzz::<EdgeOrigin>(&origins, &case, no_check)?;
        let crossing = fuzz::samples(&[Crossing {
            point: DVec2::X,
            from: EdgeOrigin::A(0),
            to: EdgeOrigin::B(1),
        }]);
        fuzz::fuzz::<Crossing>(&crossing, &case, no_check)?;
    }

    #[test]
    fn overlap_cache_reader(case in fuzz::case()) {
        fuzz::fuzz::<OverlapCache>(&cache_samples(), &case, usable_cache)?;
    }
}

/// A cache read from JSON whose length is beyond its 8 lines is harmless (it used to index
/// past its lines).
#[test]
fn overlap_cache_with_a_long_length_is_refused_or_harmless() {
    let json = r#"{"lines":[0,1,2,3,128,129,130,131],"len":9}"#;
    if let Ok(cache) = serde_json::from_str::<OverlapCache>(json) {
        usable_cache(&cache).unwrap();
    }
}

/// An edge index of 40 (bit 7 clear: polygon A) is harmless (it used to shift a u32 by
/// 40).
#[test]
fn overlap_cache_with_a_large_edge_index_is_refused_or_harmless() {
    let json = r#"{"lines":[40,1,2,3,0,0,0,0],"len":4}"#;
    if let Ok(cache) = serde_json::from_str::<OverlapCache>(json) {
        usable_cache(&cache).unwrap();
    }
}
