//! # dem-core: two-dimensional discrete elements with convex polygonal particles
//!
//! ## Overview
//! The simulation of Schneider, D'Addetta & Ramm ("On Material Modeling by Polygonal
//! Discrete Elements"): rigid convex polygons interacting by the overlap-area contact laws
//! of `dem-contact`, optionally bonded by a cohesion model of `dem-cohesion`, integrated in
//! time by an integrator of `dem-integrate`. This is the crate to depend on: it re-exports
//! the others ([`geom`], [`contact`], [`cohesion`], [`integrate`], [`mesh`], [`homog`]) and
//! has a [`prelude`].
//!
//! [`Simulation`] is generic over the contact law, the cohesion model (default
//! [`NoCohesion`](cohesion::NoCohesion), which costs nothing) and the integrator (default
//! [`GearPc5`](integrate::GearPc5)); a [`SimulationBuilder`] composes it. Quantities are in
//! any consistent unit system (the examples use SI); particles carry an out-of-plane
//! thickness (default 1) so that mass = ρ·A·t.
//!
//! ## When to use
//! For granular packings and (later) cohesive-frictional specimens of polygons in 2-D:
//! deposition, biaxial compression, shear. The force pass runs on rayon's thread pool and
//! gives the same bits on any number of threads.
//!
//! ## Basic usage
//! ```
//! use dem_core::prelude::*;
//!
//! // Tillemans–Herrmann normal law with viscous–Coulomb friction (eqs. 5 and 8).
//! let law = Composite::new(TillemansHerrmann::new(1e8, 1e3).unwrap(),
//!                          ViscousCoulomb::new(0.5, 1e3).unwrap());
//! let hex = ConvexPolygon::regular(6, 0.01).unwrap();
//! let mut sim = Simulation::builder(law)
//!     .particles((0..5).map(|k| Particle::new(hex.clone(),
//!         Pose::from_position(DVec2::new(0.0, 0.0105 + 0.025 * k as f64)), 2500.0)))
//!     .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y).unwrap())
//!     .gravity(DVec2::new(0.0, -9.81))
//!     .dt(2e-6)
//!     .build()
//!     .unwrap();
//! sim.run(20_000, &mut ()).unwrap();
//! assert!(sim.position(0).y < 0.0105);          // the stack has settled onto the floor
//! assert!(sim.energy().kinetic.is_finite());
//! ```
//!
//! ## How it fits
//! A [`Simulation`] is a handful of named parts, each in a file of its own: the particles'
//! constants (shape, mass, constraints) and their placement at the current step; the
//! degrees of freedom with the integrator's per-particle state; two contact sets
//! (particle–particle and particle–wall: the sorted candidate pairs, each pair's law
//! history and overlap warm start, the last results) kept by the neighbour list; the bond
//! set of the cohesion model; the walls and their controllers; the background plate; the
//! clock; the energy ledger. One [`step`](Simulation::step) is a fixed sequence over them —
//! predict, move the walls, refresh the geometry, relist when the skin is used up, the
//! force pass (contacts, walls, bonds, plate: each in parallel, one result per
//! interaction), the per-particle sums in a fixed order with the external loads and the
//! numerical damping, correct, bond events, ledger — so
//! the same scene gives the same bits on any number of threads. `docs/architecture.md` in
//! the repository draws the crates, the parts of a step and where a user plugs in.
//!
//! Loading and relaxation without code of your own between steps: an
//! [`ExternalLoad`] pushes listed particles with a force and torque scaled in time by a
//! [`Programme`] (constant, or a piecewise-linear table), added to the per-particle sums
//! after the interactions ([`external`]); [`NumericalDamping`] (Cundall's local damping or
//! global viscous damping, off by default at no cost) relaxes a quasi-static run without
//! tuning the contact dashpots ([`damping`]). Both are booked in the [`EnergyLedger`]
//! (`load_work`, `numerical_damping`), so the balance and the run guard still hold.
//!
//! The time step is checked when the simulation is built: beyond the scene's largest
//! stable step ([`Simulation::stable_dt`], estimated from its stiffest mode; see
//! [`step_estimate`]) the build fails with [`DemError::TimeStepTooLarge`], naming the mode.
//!
//! Errors of every layer convert into [`DemError`] with `?`; a number out of its range is
//! always an [`InvalidValue`](geom::InvalidValue) that names its owner, its name and its
//! value.
//!
//! ## Implementing your own
//! Swap any part at compile time: a contact law is a [`ContactLaw`](contact::ContactLaw)
//! (or a [`NormalLaw`](contact::NormalLaw) and a [`TangentialLaw`](contact::TangentialLaw)
//! in a [`Composite`](contact::Composite)), a bond law a
//! [`CohesionModel`](cohesion::CohesionModel), a time integrator an
//! [`Integrator`](integrate::Integrator); observe a run with an [`Observer`], which may
//! also stop it ([`Flow::Stop`]) or fail it. Each crate's docs show a dozen-line impl; the
//! repository has one whole example for each, written outside the crates, run in a scene
//! and tested against a closed form (`cargo test --example NAME`):
//!
//! | extension point | example |
//! | --- | --- |
//! | normal law | `examples/custom_normal_law.rs`: a spring–dashpot on the depth A₀/b₀ |
//! | tangential law | `examples/custom_tangential_law.rs`: Coulomb friction smoothed with tanh |
//! | contact law picking laws by pair | `examples/steel_nuts.rs`: one softer particle |
//! | cohesion model | `examples/custom_cohesion.rs`: a spring that snaps |
//! | integrator | `examples/custom_integrator.rs`: symplectic Euler |
//! | observer | `examples/custom_observer.rs`: a CSV writer and a stop-at-rest test in a tuple |

mod access;
mod background;
mod bodies;
mod bonds;
mod builder;
pub mod checkpoint;
mod clock;
mod cohesive;
mod contacts;
pub mod damping;
mod deposition;
mod edit;
mod energy;
mod error;
mod events;
pub mod external;
mod forces;
pub mod glue;
pub mod guard;
mod homogenize;
mod loading;
mod observer;
mod particle;
pub mod removal;
mod scene;
mod sim;
pub mod step_estimate;
mod view;
mod walls;

pub use dem_cohesion as cohesion;
pub use dem_contact as contact;
pub use dem_geom as geom;
pub use dem_homog as homog;
pub use dem_integrate as integrate;
pub use dem_mesh as mesh;

pub use background::{BackgroundPlate, PlatePressure};
pub use builder::SimulationBuilder;
pub use checkpoint::Checkpoint;
pub use cohesive::{Bonds, bonds_from_adjacency, bonds_from_adjacency_with};
pub use damping::NumericalDamping;
pub use deposition::{Deposited, Deposition};
pub use energy::EnergyLedger;
pub use error::DemError;
pub use external::{ExternalLoad, Programme};
pub use glue::{glue_bonds, glue_bonds_with};
pub use guard::{Domain, GuardTrip, RunGuard, TripReason};
pub use homogenize::snapshot;
pub use observer::{Every, Flow, Observer, Outcome};
pub use particle::{Motion, Particle};
pub use removal::{Leaving, Removal};
pub use sim::Simulation;
pub use step_estimate::{ModeMotion, ModeSource, StepEstimate};
pub use view::{BondEvent, BondInfo, ContactChange, ContactEvent, ContactInfo, SimulationView};
pub use walls::{Servo, ServoTarget, WallMotion};

/// The names most programs need.
///
/// ```
/// use dem_core::prelude::*;
/// let _law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), CoulombSpring::new(1e6, 0.3).unwrap());
/// ```
pub mod prelude {
    pub use crate::cohesion::{CohesionModel, NoCohesion};
    pub use crate::contact::{
        Composite, ContactLaw, CoulombSpring, FengOwen, Frictionless, NormalLaw, PlateFriction,
        TangentialLaw, TillemansHerrmann, ViscousCoulomb,
    };
    pub use crate::geom::glam::{DVec2, DVec3};
    pub use crate::geom::{ConvexPolygon, Pose, Wall};
    pub use crate::integrate::{GearPc5, GearPc5Damped, Integrator, VelocityVerlet};
    pub use crate::{
        BackgroundPlate, DemError, Domain, EnergyLedger, Every, ExternalLoad, Flow, Leaving,
        Motion, NumericalDamping, Observer, Particle, PlatePressure, Programme, RunGuard, Servo,
        ServoTarget, Simulation, SimulationView, StepEstimate, WallMotion,
    };
}
