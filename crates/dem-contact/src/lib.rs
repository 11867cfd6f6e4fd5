//! # dem-contact: contact laws and neighbour search for polygonal DEM
//!
//! ## Overview
//! The force between two touching polygons (paper Section 3): a normal law
//! ([`TillemansHerrmann`], eq. 5, or [`FengOwen`], eq. 7) and a tangential law
//! ([`ViscousCoulomb`], eq. 8, [`CoulombSpring`], eq. 9, or [`Frictionless`]) composed into
//! a [`ContactLaw`] by [`Composite`]. Laws see the overlap geometry of `dem-geom` and the
//! kinematics of the pair through a [`ContactInput`] and return a [`ContactResponse`]; the
//! history a law keeps per contact (the tangential spring of eq. 9) is its associated
//! `State`, zero-sized for memoryless laws.
//!
//! The [`neighbour`] module finds the pairs that may touch: linked cells with a Verlet skin.
//! The [`plate`] module is the friction of particles lying on a background plate (eq. 10).
//!
//! All laws work in any consistent unit system; parameters are documented in SI with the
//! paper's values converted. Forces are for the slab of out-of-plane thickness `t` of the
//! contact (`ContactInput::thickness`), masses are `ρ·A·t`.
//!
//! ## When to use
//! Pick the paper's combinations: eq. 5 + eq. 8 for the biaxial tests and cohesive
//! specimens, eq. 7 + eq. 9 for the steel-nut experiments (energy-conserving elasticity
//! and true sticking). Compose your own when you need another law; the simulation in
//! `dem-core` is generic over [`ContactLaw`], so a missing combination is a compile error,
//! never a failure at run time.
//!
//! ## Basic usage
//! ```
//! use dem_contact::{Composite, ContactInput, ContactLaw, ContactPair, FengOwen, CoulombSpring};
//! use dem_geom::{ConvexPolygon, Pose, overlap, glam::DVec2};
//!
//! // The steel-nut data of Section 6.1 in SI.
//! let law = Composite::new(FengOwen::new(1.0e10, 0.0).unwrap(),
//!                          CoulombSpring::new(2.9e6, 0.29).unwrap());
//! let hex = ConvexPolygon::regular(6, 0.01).unwrap();
//! let o = overlap(&hex, &Pose::default(), &hex, &Pose::from_position(DVec2::new(0.0172, 0.0)))
//!     .unwrap();
//! let c = ContactInput {
//!     overlap: &o,
//!     relative_velocity: DVec2::new(-0.01, 0.0),
//!     effective_mass: 1e-3,
//!     characteristic_length: 0.01,
//!     thickness: 1.0,
//!     dt: 1e-5,
//!     pair: ContactPair::Particles(0, 1),
//! };
//! let mut history = Default::default();
//! let f = law.force(&c, &mut history);
//! assert!(f.normal > 0.0);
//! ```
//!
//! ## Implementing your own
//! A law is a struct and one `impl`, in your own crate. Here a linear spring on the
//! penetration depth estimated as A₀/b₀, with the tangential law of eq. 8:
//! ```
//! use dem_contact::{Composite, ContactInput, NormalForce, NormalLaw, ViscousCoulomb};
//!
//! struct DepthSpring { k: f64 }
//!
//! impl NormalLaw for DepthSpring {
//!     type State = ();
//!     fn normal_force(&self, c: &ContactInput<'_>, _: &mut ()) -> NormalForce {
//!         let depth = c.overlap.area / c.overlap.contact_line_length.max(1e-12);
//!         let f = self.k * depth * c.thickness;
//!         NormalForce { total: f, energy: 0.5 * self.k * depth * depth * c.thickness, damping_power: 0.0 }
//!     }
//! }
//!
//! let law = Composite::new(DepthSpring { k: 1e7 }, ViscousCoulomb::new(0.3, 1e3).unwrap());
//! # let _ = law;
//! ```
//!
//! A law with a dashpot builds its force with [`NormalForce::spring_dashpot`], which applies
//! the no-tension clamp and books the dissipation of the part applied. A law may also mix
//! its pairs' properties its own way ([`ContactLaw::pair_properties`], eq. 6 by default).
//!
//! Two whole examples, each run in a scene and tested against a closed form, are in the
//! repository: `examples/custom_normal_law.rs` (a spring–dashpot on the depth, whose
//! contact time and restitution are checked) and `examples/custom_tangential_law.rs`
//! (Coulomb friction smoothed with tanh, whose sliding distance is v²/(2μg)); run their
//! tests with `cargo test --example custom_normal_law`.

mod law;
pub mod neighbour;
mod normal;
mod params;
pub mod plate;
mod tangential;

pub use dem_geom;
pub use dem_geom::InvalidValue;
pub use law::{
    BodyProperties, Composite, ContactInput, ContactLaw, ContactPair, ContactResponse, NormalForce,
    NormalLaw, PairProperties, TangentialForce, TangentialLaw,
};
pub use neighbour::{Levels, NeighbourError, NeighbourList};
pub use normal::{FengOwen, TillemansHerrmann};
pub use plate::{PlateForce, PlateFriction, PlateInput, PlateInputError, PlateQuadrature};
pub use tangential::{CoulombSpring, Frictionless, ViscousCoulomb};
