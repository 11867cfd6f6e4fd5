//! # dem-geom: the geometry of polygonal discrete elements
//!
//! ## Overview
//! Rigid convex polygons ([`ConvexPolygon`]), their placement ([`Pose`]), bounding boxes
//! ([`Aabb`]), rigid [`Wall`]s, and the overlap geometry that the contact laws of
//! Schneider, D'Addetta & Ramm ("On Material Modeling by Polygonal Discrete Elements",
//! Section 3, Fig. 1) are built on: the overlap polygon, its area A₀, the contact line and
//! its length b₀, the normal **n** and the contact point.
//!
//! Beside them: validated [`SimplePolygon`]s (convex or not: specimen outlines) and the
//! [`planar`] helpers every crate of the workspace shares — cross products, signed areas,
//! convex hulls, point–segment distances, half-plane clipping and the clean-up of vertex
//! lists ([`planar::clean_vertices`], which both polygon types validate with).
//!
//! This crate knows nothing about forces, masses or time: it is the bottom layer of the
//! workspace (`dem-contact`, `dem-cohesion`, `dem-mesh`, `dem-homog` and `dem-core` build on
//! it). Lengths are in any consistent unit; every tolerance is relative to the size of the
//! polygons involved, never absolute.
//!
//! ## When to use
//! * to build and validate particle shapes (Voronoi cells, hexagons, rectangles);
//! * to compute the overlap of two particles, or of a particle with a wall, for a contact
//!   law ([`overlap()`], [`overlap_relative`], [`overlap_wall`], [`polygon_wall_overlap`]);
//! * to inspect the overlap polygon itself ([`overlap_polygon`]), e.g. for pictures;
//! * to describe a region (a specimen's outline) and ask what lies inside it
//!   ([`SimplePolygon`]), or to clip, hull and measure polygons of your own ([`planar`]).
//!
//! ## Basic usage
//! ```
//! use dem_geom::{ConvexPolygon, Pose, overlap, glam::DVec2};
//!
//! let hex = ConvexPolygon::regular(6, 0.01).unwrap();       // circumradius 1 cm
//! let a = Pose::default();
//! let b = Pose::new(DVec2::new(0.0172, 0.0), 0.1);          // slightly rotated neighbour
//! let o = overlap(&hex, &a, &hex, &b).expect("they overlap");
//! assert!(o.area > 0.0);
//! assert!(o.normal.x > 0.99);                                // from a towards b
//! // The contact line is perpendicular to the normal, its midpoint the contact point.
//! let [p1, p2] = o.contact_line();
//! assert!(((p1 + p2) * 0.5 - o.contact_point).length() < 1e-15);
//! ```
//!
//! ## The rule for degenerate overlaps
//! Two convex polygons usually cross at two points, and the paper's definitions apply
//! directly. For every other case (more crossings, vertex on vertex, parallel edges, one
//! polygon inside the other, touching) the [`overlap`](mod@overlap) module docs give the
//! rule used: the contact line vector **S** summed over the overlap edges on A's boundary,
//! which makes eq. 7 exactly conservative, with a documented fallback when **S** vanishes.
//!
//! ## Implementing your own
//! Shapes form a closed set (convex polygons and walls): there is no shape trait to
//! implement. A new particle shape is a new [`ConvexPolygon`] (any strictly convex polygon
//! with up to [`MAX_VERTICES`] vertices):
//! ```
//! use dem_geom::{ConvexPolygon, glam::DVec2};
//! let kite = ConvexPolygon::new(&[
//!     DVec2::new(0.0, -1.0), DVec2::new(0.5, 0.0), DVec2::new(0.0, 2.0), DVec2::new(-0.5, 0.0),
//! ]).unwrap();
//! assert_eq!(kite.vertex_count(), 4);
//! ```

pub mod aabb;
pub mod invalid;
pub mod overlap;
pub mod planar;
pub mod polygon;
pub mod pose;
pub mod simple;
pub mod wall;

pub use aabb::Aabb;
pub use glam;
pub use invalid::InvalidValue;
pub use overlap::{
    Crossing, EdgeOrigin, Overlap, OverlapCache, OverlapPolygon, overlap, overlap_polygon,
    overlap_relative, overlap_relative_cached,
};
pub use planar::CleanUpError;
pub use polygon::{ConvexPolygon, MAX_INPUT_VERTICES, MAX_VERTICES, PolygonError, PolygonParts};
pub use pose::Pose;
pub use simple::{SimplePolygon, SimplePolygonError};
pub use wall::{Wall, WallError, overlap_wall, polygon_wall_overlap};
