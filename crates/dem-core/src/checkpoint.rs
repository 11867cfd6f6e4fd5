//! The whole state of a simulation as plain data, to save and resume a run.
//!
//! ## Overview
//! [`Simulation::to_checkpoint`] copies everything a run depends on into a [`Checkpoint`];
//! [`Simulation::from_checkpoint`] checks one and turns it back into a simulation that
//! continues bit for bit as the original would have: a run stopped at step k and resumed
//! gives the same bits at step n as a run that never stopped. A `Checkpoint` implements
//! serde's `Serialize` and `Deserialize` when the laws, the model and the integrator do
//! (with their per-contact, per-bond and per-particle states); this crate writes no file
//! (the library crates stay free of I/O): `dem-io` puts a checkpoint in a versioned,
//! checksummed file.
//!
//! ## What is saved, what is rebuilt
//! Saved: the contact law, the cohesion model and the integrator with their parameters;
//! each particle's shape, mass, inertia, thickness and prescribed components; the degrees
//! of freedom, the integrator's history, the forces of the last step and the centres the
//! last step placed the particles at; both contact sets (pairs, the law's history, the
//! overlap warm starts, the last results); the bonds (pairs, the model's data, responses,
//! statuses, the last step's events, the broken count); the contact events of the last
//! step; the walls (geometry, motions, displacements, velocities, reactions, servo
//! integrals, where they were when listed); the background plate's springs, pressures
//! and last results; gravity; the external loads and their programmes; the numerical
//! damping and its forces of the last step (the ledger books them at the end-of-step
//! velocities); the clock (Δt, t,
//! steps); the energy ledger and its gravity reference; the run guard (limits, domain, the
//! balance's reference and the largest energy seen, what to do with a particle that
//! leaves); the removals' records; the settings (parallel, the Δt check). The results of the last step are saved because the views, the guard and the
//! ledger read them between steps ([`Simulation::set_motion`] books them again).
//!
//! Rebuilt on loading, because they are exact functions of the saved data: the vertices
//! about the centroid, the equal-area diameters and bounding radii (from the shapes); the
//! neighbour list's grids and pairs (from the centres and radii of its last rebuild, which
//! are saved, so it rebuilds at the same steps); the plate's quadrature (from the shapes);
//! which candidate pairs the bonds switch off; which particles are removed (from the
//! records); the pairs that touched at the last step (the active pairs of the saved
//! results, which the next step's contact events compare with); the guard's particle
//! areas, energy floor and whether the law balances; the rotated vertices (refreshed at the start of every
//! step before they are read).
//!
//! ## Why a checkpoint type, and not serde on `Simulation`
//! The state is read back through checks that name what is wrong with a
//! [`DemError`] (a length that does not match the particle count, a bond naming a particle
//! that does not exist, a non-finite velocity): a serde `Deserialize` impl could only
//! return the format's own error with a message. So the serialized form is a
//! separate type, plain data, and [`Simulation::from_checkpoint`] is the one door back in.
//! Taking a checkpoint copies the state once (about the cost of
//! [`Simulation::clone`](Clone::clone) without the neighbour list).
//!
//! ## What is checked on loading
//! The builder's checks where they apply (the law's parameters, every particle's mass,
//! inertia and thickness positive and finite, the walls' geometry and motions, the plate's
//! parameters, the bonds `[i, j]` with `i < j < n`, sorted and unique, Δt > 0, gravity
//! finite, the loads' particles existing and their forces finite, the damping's parameter
//! in range), plus those of a state: every per-particle array has one entry per particle,
//! every per-pair or per-bond array one per pair or bond, the candidate pairs are the ones
//! the neighbour list gives (over the live particles), every pair names bodies that exist
//! and none a removed particle, a removed particle is fixed and at rest, every number the
//! simulation owns is finite. The parameters of the laws and models are read through their
//! own checks (their serde goes through their constructors). The per-contact, per-bond
//! and per-particle states of the laws, models and integrators are generic and read as
//! they were written: a file's checksum (in `dem-io`) guards them against damage. Δt is
//! not checked against the stable step again: it was when it was set.
//!
//! ## Basic usage
//! ```
//! use dem_core::prelude::*;
//! let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), CoulombSpring::new(1e6, 0.3).unwrap());
//! let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
//! let mut sim = Simulation::builder(law)
//!     .particle(Particle::new(sq.clone(), Pose::from_position(DVec2::new(-0.006, 0.0)), 1000.0)
//!         .with_velocity(DVec2::new(0.5, 0.0), 0.0))
//!     .particle(Particle::new(sq, Pose::from_position(DVec2::new(0.006, 0.0)), 1000.0))
//!     .integrator(VelocityVerlet)
//!     .dt(1e-6)
//!     .build()
//!     .unwrap();
//! sim.run(1_000, &mut ()).unwrap();
//! let saved = sim.to_checkpoint();
//! let mut resumed = Simulation::from_checkpoint(saved).unwrap();
//! sim.run(2_000, &mut ()).unwrap();
//! resumed.run(2_000, &mut ()).unwrap();
//! assert_eq!(resumed.step_count(), 3_000);
//! assert_eq!(resumed.position(0).to_array(), sim.position(0).to_array());
//! assert_eq!(resumed.energy(), sim.energy());
//! ```

use dem_cohesion::CohesionModel;
use dem_contact::{ContactLaw, NeighbourList};
use dem_geom::{
    ConvexPolygon, InvalidValue, OverlapCache, PolygonParts,
    glam::{DVec2, DVec3},
};
use dem_integrate::{Dof, Integrator};
use serde::{Deserialize, Serialize};

use crate::background::PlateContacts;
use crate::bodies::{Bodies, Placement};
use crate::bonds::BondSet;
use crate::clock::Clock;
use crate::contacts::ContactSet;
use crate::damping::Damping;
use crate::energy::EnergyBook;
use crate::events::ContactEvents;
use crate::external::{ExternalLoad, validate_loads};
use crate::guard::{Guard, energy_floor};
use crate::particle::PRESCRIBED_ALL;
use crate::removal::Removals;
use crate::walls::Walls;
use crate::{DemError, Simulation};

/// The owner named in the [`InvalidValue`]s of a checkpoint that fails its checks.
pub(crate) const OWNER: &str = "Checkpoint";

/// The whole state of a [`Simulation`] as plain data: what
/// [`Simulation::to_checkpoint`] takes and [`Simulation::from_checkpoint`] checks and
/// resumes (see the [module docs](self) for what it holds and how it is checked).
///
/// It is `Serialize` and `Deserialize` when the contact law `C`, the cohesion model `B`
/// and the integrator `I` are, with their states (`C::State`, `B::Bond`, `I::State`): the
/// laws, models and integrators of this workspace all are. Its fields are private: the
/// layout is the file format's business (`dem-io`), not an API.
///
/// ```
/// use dem_core::prelude::*;
/// use dem_core::Checkpoint;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
/// let mut sim = Simulation::builder(law).particle(p).gravity(DVec2::new(0.0, -9.81))
///     .dt(1e-5).build().unwrap();
/// sim.run(10, &mut ()).unwrap();
/// let saved: Checkpoint<_, _, _> = sim.to_checkpoint();
/// assert_eq!((saved.step_count(), saved.particle_count()), (10, 1));
/// ```
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(bound(
    serialize = "C: Serialize, C::State: Serialize, B: Serialize, B::Bond: Serialize, \
                 I: Serialize, I::State: Serialize",
    deserialize = "C: Deserialize<'de>, C::State: Deserialize<'de>, B: Deserialize<'de>, \
                   B::Bond: Deserialize<'de>, I: Deserialize<'de>, I::State: Deserialize<'de>"
))]
pub struct Checkpoint<C: ContactLaw, B: CohesionModel, I: Integrator> {
    law: C,
    cohesion: B,
    integrator: I,
    bodies: BodyData,
    /// The centres the last step placed the particles at (after its prediction).
    centres: Vec<DVec2>,
    dofs: Vec<Dof>,
    integrator_state: Vec<I::State>,
    forces: Vec<DVec3>,
    walls: Walls,
    plate: PlateContacts,
    gravity: DVec2,
    loads: Vec<ExternalLoad>,
    damping: Damping,
    clock: Clock,
    neighbours: NeighbourList,
    particle_contacts: ContactSet<(C::State, OverlapCache)>,
    wall_contacts: ContactSet<C::State>,
    bonds: BondSet<B>,
    contact_events: ContactEvents,
    energy: EnergyBook,
    parallel: bool,
    check_dt: bool,
    guard: Option<Guard>,
    removals: Removals,
}

/// The particles' constants a checkpoint saves; the rest of [`Bodies`] follows from the
/// shapes.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct BodyData {
    /// Exact: a polygon's own serde form recentres it.
    shapes: Vec<PolygonParts>,
    mass: Vec<f64>,
    inertia: Vec<f64>,
    thickness: Vec<f64>,
    prescribed: Vec<u8>,
}

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Checkpoint<C, B, I> {
    /// The steps the saved run had taken.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
    /// sim.run(3, &mut ()).unwrap();
    /// assert_eq!(sim.to_checkpoint().step_count(), 3);
    /// ```
    pub fn step_count(&self) -> u64 {
        self.clock.steps
    }

    /// The simulated time of the saved run (s in SI).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).dt(0.25).unchecked_dt().build().unwrap();
    /// sim.run(2, &mut ()).unwrap();
    /// assert_eq!(sim.to_checkpoint().time(), 0.5);
    /// ```
    pub fn time(&self) -> f64 {
        self.clock.time
    }

    /// The number of particles saved.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
    /// assert_eq!(sim.to_checkpoint().particle_count(), 1);
    /// ```
    pub fn particle_count(&self) -> usize {
        self.bodies.shapes.len()
    }
}

impl<C, B, I> Simulation<C, B, I>
where
    C: ContactLaw + Clone,
    B: CohesionModel + Clone,
    I: Integrator,
{
    /// A copy of the whole state, to save (with `dem-io`, or any serde format) and resume
    /// with [`from_checkpoint`](Self::from_checkpoint). See the
    /// [`checkpoint`](crate::checkpoint) module for what it holds.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).gravity(DVec2::new(0.0, -9.81))
    ///     .dt(1e-5).build().unwrap();
    /// sim.run(100, &mut ()).unwrap();
    /// let resumed = Simulation::from_checkpoint(sim.to_checkpoint()).unwrap();
    /// assert_eq!(resumed.velocity(0), sim.velocity(0));
    /// ```
    pub fn to_checkpoint(&self) -> Checkpoint<C, B, I> {
        let b = &self.bodies;
        Checkpoint {
            law: self.law.clone(),
            cohesion: self.cohesion.clone(),
            integrator: self.integrator.clone(),
            bodies: BodyData {
                shapes: b.shapes.iter().map(ConvexPolygon::to_parts).collect(),
                mass: b.mass.clone(),
                inertia: b.inertia.clone(),
                thickness: b.thickness.clone(),
                prescribed: b.prescribed.clone(),
            },
            centres: self.placement.centres.clone(),
            dofs: self.dofs.clone(),
            integrator_state: self.integrator_state.clone(),
            forces: self.forces.clone(),
            walls: self.walls.clone(),
            plate: self.plate.clone(),
            gravity: self.gravity,
            loads: self.loads.clone(),
            damping: self.damping.clone(),
            clock: self.clock,
            neighbours: self.neighbours.clone(),
            particle_contacts: self.particle_contacts.clone(),
            wall_contacts: self.wall_contacts.clone(),
            bonds: self.bonds.clone(),
            contact_events: self.contact_events.clone(),
            energy: self.energy,
            parallel: self.parallel,
            check_dt: self.check_dt,
            guard: self.guard.clone(),
            removals: self.removals.clone(),
        }
    }
}

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// The simulation a [`Checkpoint`] saved, checked (see the
    /// [`checkpoint`](crate::checkpoint) module for the checks): it continues bit for bit
    /// as the saved one would have. A checkpoint that fails a check is refused with the
    /// [`DemError`] that names what is wrong; nothing panics.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).dt(1e-5).build().unwrap();
    /// let mut resumed = Simulation::from_checkpoint(sim.to_checkpoint()).unwrap();
    /// sim.run(10, &mut ()).unwrap();
    /// resumed.run(10, &mut ()).unwrap();
    /// assert_eq!(resumed.time(), sim.time());
    /// ```
    pub fn from_checkpoint(c: Checkpoint<C, B, I>) -> Result<Self, DemError> {
        c.law.validate()?;
        let n = c.bodies.shapes.len();
        check_bodies(&c.bodies)?;
        let shapes = c
            .bodies
            .shapes
            .into_iter()
            .map(ConvexPolygon::from_parts)
            .collect::<Result<Vec<_>, _>>()?;
        let bodies = Bodies::from_parts(
            shapes,
            c.bodies.mass,
            c.bodies.inertia,
            c.bodies.thickness,
            c.bodies.prescribed,
        );
        length("centres", c.centres.len(), n)?;
        finite("centres", c.centres.iter().flat_map(|x| [x.x, x.y]))?;
        length("degrees of freedom", c.dofs.len(), n)?;
        for (index, d) in c.dofs.iter().enumerate() {
            let [x, y, phi, vx, vy, omega] = [d.q.x, d.q.y, d.q.z, d.v.x, d.v.y, d.v.z];
            let named = [
                ("position.x", x),
                ("position.y", y),
                ("angle", phi),
                ("velocity.x", vx),
                ("velocity.y", vy),
                ("angular_velocity", omega),
            ];
            for (name, v) in named {
                InvalidValue::finite("Particle", name, v)
                    .map_err(|source| DemError::InvalidParticle { index, source })?;
            }
        }
        length("integrator states", c.integrator_state.len(), n)?;
        length("forces", c.forces.len(), n)?;
        finite("forces", c.forces.iter().flat_map(|f| f.to_array()))?;
        InvalidValue::finite_vector(OWNER, "gravity", c.gravity)?;
        validate_loads(&c.loads, n)?;
        c.damping.check_loaded(n)?;
        InvalidValue::positive(OWNER, "dt", c.clock.dt)?;
        InvalidValue::finite(OWNER, "time", c.clock.time)?;
        if c.clock.steps == u64::MAX {
            let reason = "leaves no step to take";
            return Err(InvalidValue::new(OWNER, "steps", c.clock.steps as f64, reason).into());
        }
        c.walls.check_loaded()?;
        let mut plate = c.plate;
        plate.restore(&bodies.shapes)?;
        let mut removals = c.removals;
        removals.restore(n, c.clock.steps)?;
        check_removed(&removals, &bodies, &c.dofs, &c.wall_contacts, &c.bonds)?;
        check_neighbours(&c.neighbours, n, &removals, &c.particle_contacts)?;
        c.particle_contacts
            .check_loaded("particle contacts", n, n, true)?;
        c.wall_contacts
            .check_loaded("wall contacts", n, c.walls.len(), false)?;
        c.bonds.check_loaded(n)?;
        c.contact_events.check_loaded(n, c.walls.len())?;
        let mut contact_events = c.contact_events;
        contact_events.restore(&c.particle_contacts, &c.wall_contacts);
        c.energy.check_loaded()?;
        let mut guard = c.guard;
        if let Some(g) = &mut guard {
            let areas = bodies.shapes.iter().map(|s| s.area()).collect();
            let floor = energy_floor(&bodies.mass, &bodies.radius);
            g.restore(areas, floor, c.law.has_potential())?;
        }
        let mut placement = Placement::new(&bodies);
        placement.refresh(&bodies, &c.dofs, usize::MAX);
        placement.centres = c.centres;
        let mut sim = Simulation {
            law: c.law,
            cohesion: c.cohesion,
            integrator: c.integrator,
            bodies,
            placement,
            dofs: c.dofs,
            integrator_state: c.integrator_state,
            forces: c.forces,
            walls: c.walls,
            plate,
            gravity: c.gravity,
            loads: c.loads,
            damping: c.damping,
            clock: c.clock,
            neighbours: c.neighbours,
            particle_contacts: c.particle_contacts,
            wall_contacts: c.wall_contacts,
            bonds: c.bonds,
            contact_events,
            energy: c.energy,
            parallel: c.parallel,
            check_dt: c.check_dt,
            guard,
            removals,
        };
        // Which candidate pairs the bonds switch off follows from both lists.
        sim.suppress_bonded_contacts();
        Ok(sim)
    }
}

/// Checks the particles' constants as the builder does: a particle count that fits the
/// pair lists, one entry per particle, masses, inertias and thicknesses positive and
/// finite, prescribed components a mask of three bits.
fn check_bodies(b: &BodyData) -> Result<(), DemError> {
    let n = b.shapes.len();
    if n == 0 || n > u32::MAX as usize {
        let reason = "must be at least 1 and fit in 32 bits";
        return Err(InvalidValue::new(OWNER, "particle count", n as f64, reason).into());
    }
    length("masses", b.mass.len(), n)?;
    length("inertias", b.inertia.len(), n)?;
    length("thicknesses", b.thickness.len(), n)?;
    length("prescribed components", b.prescribed.len(), n)?;
    for index in 0..n {
        let particle = |source| DemError::InvalidParticle { index, source };
        InvalidValue::positive("Particle", "mass", b.mass[index]).map_err(particle)?;
        InvalidValue::positive("Particle", "inertia", b.inertia[index]).map_err(particle)?;
        InvalidValue::positive("Particle", "thickness", b.thickness[index]).map_err(particle)?;
        let mask = b.prescribed[index];
        if mask > PRESCRIBED_ALL {
            let reason = "must be a mask of the bits x = 1, y = 2, rotation = 4";
            let bad = InvalidValue::new("Particle", "prescribed components", mask.into(), reason);
            return Err(particle(bad));
        }
    }
    Ok(())
}

/// Checks the removed particles: fixed and at rest, in no wall contact and no bond (their
/// particle contacts are checked with the neighbour list's).
fn check_removed<S: Default + Clone + Send, B: CohesionModel>(
    removals: &Removals,
    bodies: &Bodies,
    dofs: &[Dof],
    walls: &ContactSet<S>,
    bonds: &BondSet<B>,
) -> Result<(), DemError> {
    if removals.is_empty() {
        return Ok(());
    }
    for r in removals.records() {
        let i = r.particle as usize;
        if bodies.prescribed[i] != PRESCRIBED_ALL || dofs[i].v != DVec3::ZERO {
            let reason = "a removed particle is fixed and at rest";
            return Err(InvalidValue::new(OWNER, "removals", i as f64, reason).into());
        }
    }
    let gone = |i: u32| removals.is_gone(i as usize);
    let named = walls.pairs().iter().map(|p| p[0]);
    if let Some(i) = named
        .chain(bonds.pairs().iter().flatten().copied())
        .find(|&i| gone(i))
    {
        let reason = "a removed particle is in a saved wall contact or bond";
        return Err(InvalidValue::new(OWNER, "removals", f64::from(i), reason).into());
    }
    Ok(())
}

/// Checks the neighbour list against the particles: built for the live ones, and listing
/// the saved candidate pairs.
fn check_neighbours<S: Default + Clone + Send>(
    list: &NeighbourList,
    n: usize,
    removals: &Removals,
    contacts: &ContactSet<S>,
) -> Result<(), DemError> {
    if !list.is_built() {
        let reason = "a started simulation has a built neighbour list";
        return Err(InvalidValue::new(OWNER, "neighbour list", 0.0, reason).into());
    }
    let live = if removals.is_empty() {
        n
    } else {
        removals.live().len()
    };
    length("neighbour list", list.particle_count(), live)?;
    let mut listed = Vec::new();
    removals.extend_pairs(list.pairs(), &mut listed);
    if listed != contacts.pairs() {
        let reason = "the saved candidate pairs differ from the neighbour list's";
        let found = contacts.pairs().len() as f64;
        return Err(InvalidValue::new(OWNER, "particle contacts", found, reason).into());
    }
    Ok(())
}

/// An error unless an array of `name` has the `expected` length.
pub(crate) fn length(
    name: &'static str,
    found: usize,
    expected: usize,
) -> Result<(), InvalidValue> {
    if found == expected {
        Ok(())
    } else {
        Err(InvalidValue::new(
            OWNER,
            name,
            found as f64,
            "has the wrong length for the saved state",
        ))
    }
}

/// An error naming `name` unless every value is finite.
pub(crate) fn finite(
    name: &'static str,
    values: impl IntoIterator<Item = f64>,
) -> Result<(), InvalidValue> {
    for v in values {
        InvalidValue::finite(OWNER, name, v)?;
    }
    Ok(())
}

/// Walls saved field by field, exactly: a wall's own serde form goes through
/// [`Wall::half_plane`](dem_geom::Wall::half_plane), which normalises the normal again
/// (and may move its last bit). Loaded walls are checked with
/// [`Wall::validate`](dem_geom::Wall::validate), as the builder checks them.
pub(crate) mod exact_walls {
    use dem_geom::{Wall, glam::DVec2};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// The fields of a [`Wall`].
    #[derive(Serialize, Deserialize)]
    enum RawWall {
        HalfPlane { point: DVec2, normal: DVec2 },
        Segment { start: DVec2, end: DVec2 },
    }

    pub fn serialize<S: Serializer>(walls: &[Wall], s: S) -> Result<S::Ok, S::Error> {
        let raw: Vec<RawWall> = walls
            .iter()
            .map(|w| match *w {
                Wall::HalfPlane { point, normal } => RawWall::HalfPlane { point, normal },
                Wall::Segment { start, end } => RawWall::Segment { start, end },
            })
            .collect();
        raw.serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<Wall>, D::Error> {
        let raw = Vec::<RawWall>::deserialize(d)?;
        Ok(raw
            .into_iter()
            .map(|w| match w {
                RawWall::HalfPlane { point, normal } => Wall::HalfPlane { point, normal },
                RawWall::Segment { start, end } => Wall::Segment { start, end },
            })
            .collect())
    }
}
