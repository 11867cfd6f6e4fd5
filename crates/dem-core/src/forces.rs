//! The force pass: contact, wall and bond forces, the background plate, gravity, and their
//! per-particle sums in a fixed order.

use dem_cohesion::CohesionModel;
use dem_contact::{ContactInput, ContactLaw, ContactPair, ContactResponse};
use dem_geom::{
    Overlap, OverlapCache,
    glam::{DVec2, DVec3},
    overlap_relative_cached, polygon_wall_overlap,
};
use dem_integrate::{Dof, Integrator};

use crate::Simulation;
use crate::bodies::{Bodies, Placement};
use crate::contacts::PairResult;
use crate::external::add_loads;
use crate::walls::Walls;

/// What the contact kernels read of the particles at the current step.
#[derive(Clone, Copy)]
pub(crate) struct Frame<'a> {
    pub bodies: &'a Bodies,
    pub placement: &'a Placement,
    pub dofs: &'a [Dof],
    pub dt: f64,
}

/// Velocity at the world point `p` of a rigid body with degrees of freedom `d` and centre
/// `centre`: v + ω × (p − centre).
#[inline]
pub(crate) fn point_velocity(d: &Dof, centre: DVec2, p: DVec2) -> DVec2 {
    DVec2::new(d.v.x, d.v.y) + d.v.z * (p - centre).perp()
}

impl Frame<'_> {
    /// Velocity of body `i` at the world point `p`.
    #[inline]
    fn point_velocity(&self, i: usize, p: DVec2) -> DVec2 {
        point_velocity(&self.dofs[i], self.placement.centres[i], p)
    }

    /// The contact of particles `i < j`: overlap (warm-started from `cache`), pair
    /// properties, law.
    #[inline]
    pub fn particle_contact<C: ContactLaw>(
        &self,
        law: &C,
        [i, j]: [u32; 2],
        (state, cache): &mut (C::State, OverlapCache),
    ) -> PairResult {
        let (i, j) = (i as usize, j as usize);
        let (b, centres) = (self.bodies, &self.placement.centres);
        let d = centres[j] - centres[i];
        let reach = b.radius[i] + b.radius[j];
        let overlap = if d.length_squared() < reach * reach {
            overlap_relative_cached(
                self.placement.vertices(b, i),
                self.placement.vertices(b, j),
                d,
                cache,
            )
        } else {
            None
        };
        let Some(o) = overlap else {
            *state = C::State::default();
            *cache = OverlapCache::default();
            return PairResult::default();
        };
        let o = o.translated(centres[i]);
        let relative_velocity =
            self.point_velocity(j, o.contact_point) - self.point_velocity(i, o.contact_point);
        let properties = law.pair_properties(&b.properties(i), Some(&b.properties(j)));
        let pair = ContactPair::Particles(i as u32, j as u32);
        let input = ContactInput::new(&o, relative_velocity, properties, self.dt, pair);
        let f = law.force(&input, state);
        self.result(&o, &f, input.normal_velocity(), i, Some(j))
    }

    /// The contact of particle `i` and wall `w`.
    #[inline]
    pub fn wall_contact<C: ContactLaw>(
        &self,
        law: &C,
        walls: &Walls,
        [i, w]: [u32; 2],
        state: &mut C::State,
    ) -> PairResult {
        let (i, w) = (i as usize, w as usize);
        let b = self.bodies;
        let centre = self.placement.centres[i];
        let vertices = self.placement.vertices(b, i);
        let Some(o) = polygon_wall_overlap(vertices, centre, &walls.current[w]) else {
            *state = C::State::default();
            return PairResult::default();
        };
        let o = o.translated(centre);
        let relative_velocity = walls.velocity[w] - self.point_velocity(i, o.contact_point);
        let properties = law.pair_properties(&b.properties(i), None);
        let pair = ContactPair::Wall {
            particle: i as u32,
            wall: w as u32,
        };
        let input = ContactInput::new(&o, relative_velocity, properties, self.dt, pair);
        let f = law.force(&input, state);
        self.result(&o, &f, input.normal_velocity(), i, None)
    }

    /// The force and torques of a law's response at the overlap's contact point.
    #[inline]
    fn result(
        &self,
        o: &Overlap,
        f: &ContactResponse,
        normal_velocity: f64,
        i: usize,
        j: Option<usize>,
    ) -> PairResult {
        let centres = &self.placement.centres;
        let force = f.normal * o.normal + f.tangential * o.tangent();
        let p = o.contact_point;
        let torque_j = j.map_or(0.0, |j| (p - centres[j]).perp_dot(force));
        PairResult {
            active: true,
            force_on_j: force,
            // The first body receives −force at the same point.
            torque_i: -(p - centres[i]).perp_dot(force),
            torque_j,
            point: p,
            normal: o.normal,
            area: o.area,
            energy: f.energy,
            damping_power: f.damping_power,
            friction_power: f.friction_power,
            normal_velocity,
        }
    }
}

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// Contact, wall and bond forces and the background plate (each in parallel, one
    /// result per interaction), then gravity, the per-particle sums, the external loads at
    /// time `time` (s in SI) and the numerical damping.
    pub(crate) fn force_pass(&mut self, time: f64) {
        let min_len = self.min_len();
        let frame = Frame {
            bodies: &self.bodies,
            placement: &self.placement,
            dofs: &self.dofs,
            dt: self.clock.dt,
        };
        let law = &self.law;
        let walls = &self.walls;
        self.particle_contacts
            .compute(min_len, |pair, st| frame.particle_contact(law, pair, st));
        self.wall_contacts
            .compute(min_len, |pair, st| frame.wall_contact(law, walls, pair, st));
        self.bonds
            .compute(&self.cohesion, &self.dofs, self.clock.dt, min_len);
        self.plate.update(&self.dofs, self.clock.dt, min_len);
        self.sum_forces();
        add_loads(&self.loads, time, &self.bodies.prescribed, &mut self.forces);
        // Last: local damping reads the whole unbalanced force.
        self.damping
            .apply(&self.bodies, &self.dofs, &mut self.forces);
    }

    /// Gravity plus every interaction's force and torque on each particle, and the walls'
    /// reactions, summed in a fixed order: the same bits whatever the thread count.
    fn sum_forces(&mut self) {
        let g = self.gravity;
        let forces = &mut self.forces;
        for (f, m) in forces.iter_mut().zip(&self.bodies.mass) {
            *f = DVec3::new(m * g.x, m * g.y, 0.0);
        }
        for ([i, j], r) in self.particle_contacts.active() {
            forces[i as usize] += (-r.force_on_j).extend(r.torque_i);
            forces[j as usize] += r.force_on_j.extend(r.torque_j);
        }
        let reaction = &mut self.walls.reaction;
        reaction.fill(DVec2::ZERO);
        for ([i, w], r) in self.wall_contacts.active() {
            forces[i as usize] += (-r.force_on_j).extend(r.torque_i);
            reaction[w as usize] += r.force_on_j;
        }
        for (f, r) in forces.iter_mut().zip(&self.plate.results) {
            *f += r.force.extend(r.torque);
        }
        for (r, &[i, j]) in self.bonds.responses().iter().zip(self.bonds.pairs()) {
            forces[i as usize] += (-r.force_on_j).extend(r.torque[0]);
            forces[j as usize] += r.force_on_j.extend(r.torque[1]);
        }
    }
}
