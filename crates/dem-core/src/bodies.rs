//! The particles' constants and their current placement, in contiguous arrays.

use dem_contact::BodyProperties;
use dem_geom::{ConvexPolygon, glam::DVec2};
use dem_integrate::Dof;
use rayon::prelude::*;

use crate::Particle;

/// Per-particle constants: shape, vertices, mass properties, constraints.
#[derive(Clone, Debug)]
pub(crate) struct Bodies {
    pub shapes: Vec<ConvexPolygon>,
    /// Vertices about the centroid with a fixed stride per particle.
    pub local: Vec<DVec2>,
    pub vertex_count: Vec<u8>,
    pub stride: usize,
    /// M = ρ·A·t (kg in SI).
    pub mass: Vec<f64>,
    /// Θ = ρ·t·J about the centroid (kg·m² in SI).
    pub inertia: Vec<f64>,
    /// Equal-area diameter (m in SI).
    pub diameter: Vec<f64>,
    /// Bounding radius about the centroid (m in SI).
    pub radius: Vec<f64>,
    /// Out-of-plane thickness (m in SI).
    pub thickness: Vec<f64>,
    /// Prescribed components per particle (bits: x, y, rotation).
    pub prescribed: Vec<u8>,
}

impl Bodies {
    /// The constants of `particles` (validated by the builder).
    pub fn new(particles: &[crate::Particle]) -> Self {
        let each = |f: fn(&Particle) -> f64| particles.iter().map(f).collect::<Vec<f64>>();
        Self::from_parts(
            particles.iter().map(|p| p.shape.clone()).collect(),
            each(Particle::mass),
            each(Particle::inertia),
            each(|p| p.thickness),
            particles.iter().map(|p| p.motion.constraint().0).collect(),
        )
    }

    /// The constants of particles with these shapes, masses, inertias, thicknesses and
    /// prescribed components (one each per particle, checked by the caller); the rest is
    /// derived from the shapes. A checkpoint saves these parts only.
    pub fn from_parts(
        shapes: Vec<ConvexPolygon>,
        mass: Vec<f64>,
        inertia: Vec<f64>,
        thickness: Vec<f64>,
        prescribed: Vec<u8>,
    ) -> Self {
        let n = shapes.len();
        let stride = shapes
            .iter()
            .map(ConvexPolygon::vertex_count)
            .max()
            .unwrap_or(3);
        let mut local = vec![DVec2::ZERO; n * stride];
        let mut vertex_count = Vec::with_capacity(n);
        for (i, s) in shapes.iter().enumerate() {
            let v = s.vertices();
            local[i * stride..i * stride + v.len()].copy_from_slice(v);
            vertex_count.push(v.len() as u8);
        }
        Self {
            local,
            vertex_count,
            stride,
            mass,
            inertia,
            diameter: shapes.iter().map(|s| s.equal_area_diameter()).collect(),
            radius: shapes.iter().map(|s| s.bounding_radius()).collect(),
            thickness,
            prescribed,
            shapes,
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.mass.len()
    }

    /// What particle `i` brings to its contacts.
    #[inline]
    pub fn properties(&self, i: usize) -> BodyProperties {
        BodyProperties {
            mass: self.mass[i],
            diameter: self.diameter[i],
            thickness: self.thickness[i],
        }
    }
}

/// Where the particles are at the current step: centres and vertices rotated to the
/// current angle, updated from the degrees of freedom once per step.
#[derive(Clone, Debug)]
pub(crate) struct Placement {
    pub centres: Vec<DVec2>,
    /// The vertices of [`Bodies::local`] rotated to the current angle, same stride.
    pub rotated: Vec<DVec2>,
}

impl Placement {
    /// The placement of `bodies` before the first refresh.
    pub fn new(bodies: &Bodies) -> Self {
        Self {
            centres: vec![DVec2::ZERO; bodies.len()],
            rotated: bodies.local.clone(),
        }
    }

    /// The rotated vertices of particle `i`.
    #[inline]
    pub fn vertices(&self, bodies: &Bodies, i: usize) -> &[DVec2] {
        let s = i * bodies.stride;
        &self.rotated[s..s + bodies.vertex_count[i] as usize]
    }

    /// Updates the centres and rotated vertices from the degrees of freedom; the rotation
    /// runs in parallel in chunks of at least `min_len` particles.
    pub fn refresh(&mut self, bodies: &Bodies, dofs: &[Dof], min_len: usize) {
        let stride = bodies.stride;
        let local = &bodies.local;
        self.rotated
            .par_chunks_mut(stride)
            .enumerate()
            .with_min_len(min_len)
            .for_each(|(i, out)| {
                let (s, c) = dofs[i].q.z.sin_cos();
                let r = DVec2::new(c, s);
                for (o, v) in out.iter_mut().zip(&local[i * stride..(i + 1) * stride]) {
                    *o = r.rotate(*v);
                }
            });
        for (c, d) in self.centres.iter_mut().zip(dofs) {
            *c = DVec2::new(d.q.x, d.q.y);
        }
    }
}
