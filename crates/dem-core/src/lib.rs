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
//! ## Implementing your own
//! Swap any part at compile time: a contact law is a [`ContactLaw`](contact::ContactLaw)
//! (or a [`NormalLaw`](contact::NormalLaw) and a [`TangentialLaw`](contact::TangentialLaw)
//! in a [`Composite`](contact::Composite)), a bond law a
//! [`CohesionModel`](cohesion::CohesionModel), a time integrator an
//! [`Integrator`](integrate::Integrator); observe a run with an [`Observer`]. See each
//! crate's docs for a dozen-line example.

mod access;
mod background;
mod bodies;
mod bonds;
mod builder;
mod clock;
mod cohesive;
mod contacts;
mod deposition;
mod energy;
mod error;
mod forces;
mod homogenize;
mod loading;
mod observer;
mod particle;
mod scene;
mod sim;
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
pub use cohesive::{Bonds, bonds_from_adjacency, bonds_from_adjacency_with};
pub use deposition::{Deposited, Deposition};
pub use energy::EnergyLedger;
pub use error::DemError;
pub use homogenize::snapshot;
pub use observer::{Every, Flow, Observer, Outcome};
pub use particle::{Motion, Particle};
pub use sim::Simulation;
pub use view::{BondEvent, BondInfo, ContactInfo, SimulationView};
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
    pub use crate::integrate::{GearPc5, Integrator, VelocityVerlet};
    pub use crate::{
        BackgroundPlate, DemError, EnergyLedger, Every, Flow, Motion, Observer, Particle,
        PlatePressure, Servo, ServoTarget, Simulation, SimulationView, WallMotion,
    };
}
