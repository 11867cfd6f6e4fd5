//! # dem-cohesion: bonds between polygonal particles
//!
//! ## Overview
//! Cohesion joins particles that are glued together in their initial state (paper
//! Section 4). A bond is made from the rest geometry of a pair ([`BondGeometry`]: both
//! centres and angles, the edge they share, the out-of-plane thickness t) and updated in
//! place every step from the pair's [`BondKinematics`]; it returns a [`BondResponse`]
//! (force on j, torques on both, stored energy, dissipated power, [`BondStatus`]). The
//! simulation of `dem-core` calls a bond model through the [`CohesionModel`] trait. Every
//! force is that of the slab of thickness t (the default beam section and the interface
//! area are both taken as edge length × t).
//!
//! The three models of the paper, in order of increasing cost:
//!
//! * [`BrittleBeam`] (Section 4.1): a massless Timoshenko beam between the centres of
//!   mass, rigidly attached to both particles, co-rotational (deformation measured against
//!   the current chord, so rigid motions give no force), with the exact end-load stiffness
//!   of eqs. 11–12: N = (EA/L₀)·u, m_i = k₁φ_i + k₂φ_j, m_j = k₂φ_i + k₁φ_j,
//!   k₁ = EI(4+Φ)/(L₀(1+Φ)), k₂ = EI(2−Φ)/(L₀(1+Φ)), Φ = 12EI/(G A_Q L₀²). It breaks
//!   when eq. 13 holds in tension: (ε/ε_max)² + max(|φ_i|, |φ_j|)/φ_max ≥ 1, ε > 0.
//! * [`DamageBeam`] (Section 4.2): the same beam with the elasto-damage matrix of eq. 14
//!   (axial stiffness (1 − H d)EA, H = 1 in tension; (1 − d)EI, (1 − d)G A_Q), the linear
//!   softening of eq. 15, d = (ε_m/ε*)(ε* − ε₀)/(ε_m − ε₀) between ε₀ and ε_m, driven by the
//!   largest equivalent strain ε* of eq. 16 at the mid-section,
//!   ε̃ = ⟨ε_ax + |κ_mid|·h/2⟩ + |γ_mid|, with κ_mid = (φ_j − φ_i)/L₀ and
//!   γ_mid = Φ/(2(1+Φ))·(φ_i + φ_j).
//! * [`SofteningInterface`] (Section 4.3): a zero-thickness interface along the shared
//!   edge, integrated at Gauss–Lobatto points; displacement jumps from the rigid motions
//!   of both particles in the reference frame of particle i; elastic k_n, k_t per unit
//!   area; a tension cut-off f₁ = σ_n + tan γ|σ_t| − (1 − κ)σ_n^max and a Coulomb surface
//!   f₂ = |σ_t| + tan φ σ_n − (1 − κ)σ_t^max with non-associated flow (g₁ = σ_n,
//!   g₂ = |σ_t| + tan ψ σ_n); linear softening dκ = dλ₁/ū_n + dλ₂/ū_t with
//!   ū = 2G_f/σ^max, so that pure tension dissipates G_f,n and pure shear G_f,t per unit
//!   area; an exact return map (elastic predictor, plastic corrector).
//!
//! Each model holds default parameters used by [`CohesionModel::bond`]; a second
//! constructor (`bond_with`, or the bond type's `new`) takes explicit parameters for one
//! bond, so that phases of a microstructure or random strengths can differ per bond. The
//! parameter types are checked ([`CohesionError`] names the parameter and its value) and
//! serialise with serde, checked again when read. [`NoCohesion`] is the model of a scene
//! without bonds and costs nothing.
//!
//! **Tangent stiffness.** [`CohesionModel::tangent_stiffness`] gives the 6×6 matrix
//! K = −∂Q/∂q of a bond in the generalized coordinates q = (x_i, y_i, θ_i, x_j, y_j, θ_j)
//! (Q the generalized forces of [`BondResponse::generalized_forces`]), so that a static
//! problem can be solved by Newton's method: analytic for [`BrittleBeam`] (the Hessian of
//! its energy), by central differences ([`central_difference_stiffness`]) for the others.
//!
//! **Energy.** A bond reports the elastic energy it stores and the power it dissipates
//! (ΔD/dt; each bond type also accumulates its dissipated energy exactly, independent of
//! dt). The response of the step in which a bond breaks carries its forces and the energy
//! it still holds; the simulation removes the bond and books that energy as released.
//!
//! ## When to use
//! Use [`NoCohesion`] (the default of the simulation) for granular materials. For cohesive
//! specimens: [`BrittleBeam`] for an inexpensive, extremely brittle lattice (the L-shape
//! test of Section 6.2.1); [`DamageBeam`] for a more ductile failure at the same cost (the
//! glued nuts of Section 6.2.2); [`SofteningInterface`] for fracture-energy-regularised
//! cracking along the particle faces with friction under compression (the concrete of
//! Section 6.2.3). Beams are an overlay lattice: contact acts beside them
//! ([`CohesionModel::contact_while_bonded`] is `true`); the interface carries compression
//! itself (`false`). Implement [`CohesionModel`] for a bond law of your own.
//!
//! ## Basic usage
//! ```
//! use dem_cohesion::{BondGeometry, BondKinematics, BrittleBeam, BrittleBeamParameters,
//!                    CohesionModel};
//! use dem_cohesion::glam::DVec2;
//!
//! // Two 1 cm squares side by side, sharing the edge x = 5 mm, 1 cm thick.
//! let g = BondGeometry {
//!     centres: [DVec2::ZERO, DVec2::new(0.01, 0.0)],
//!     angles: [0.0, 0.0],
//!     edge: [DVec2::new(0.005, -0.005), DVec2::new(0.005, 0.005)],
//!     thickness: 0.01,
//! };
//! let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
//! let mut bond = model.bond(&g).unwrap();
//!
//! // Particle j lifted by 1 µm: the beam shears and bends; force on j points down.
//! let k = BondKinematics { position: [DVec2::ZERO, DVec2::new(0.01, 1e-6)],
//!                          ..BondKinematics::at_rest(&g) };
//! let r = model.bond_force(&mut bond, &k);
//! assert!(r.force_on_j.y < 0.0);
//! // Equilibrium of the pair: the torques balance the couple of the two forces.
//! let d = k.position[1] - k.position[0];
//! assert!((r.torque[0] + r.torque[1] + d.perp_dot(r.force_on_j)).abs() < 1e-12);
//!
//! // The same motion made rigid (the pair rotated about i's centre) gives no force.
//! let a: f64 = 0.3;
//! let rigid = BondKinematics { position: [DVec2::ZERO, 0.01 * DVec2::from_angle(a)],
//!                              angle: [a, a], ..k };
//! assert!(model.bond_force(&mut bond, &rigid).force_on_j.length() < 1e-6);
//! ```
//!
//! ## Implementing your own
//! A bond is a value of the model's `Bond` type, created from the rest geometry of the
//! pair and updated in place every step. A linear spring between the centres:
//! ```
//! use dem_cohesion::{BondGeometry, BondKinematics, BondResponse, BondStatus, CohesionError, CohesionModel};
//! use dem_cohesion::glam::DVec2;
//!
//! struct CentreSpring { k: f64 }
//! #[derive(Clone, Debug)]
//! struct Rest { length: f64 }
//!
//! impl CohesionModel for CentreSpring {
//!     type Bond = Rest;
//!     fn bond(&self, g: &BondGeometry) -> Result<Rest, CohesionError> {
//!         Ok(Rest { length: (g.centres[1] - g.centres[0]).length() })
//!     }
//!     fn bond_force(&self, bond: &mut Rest, k: &BondKinematics) -> BondResponse {
//!         let d = k.position[1] - k.position[0];
//!         let stretch = d.length() - bond.length;
//!         let f = -self.k * stretch * d.normalize_or_zero();
//!         BondResponse { force_on_j: f, torque: [0.0; 2], energy: 0.5 * self.k * stretch * stretch,
//!                        dissipation_power: 0.0, status: BondStatus::Intact }
//!     }
//! }
//!
//! let model = CentreSpring { k: 10.0 };
//! let mut bond = Rest { length: 1.0 };
//! let k = BondKinematics { position: [DVec2::ZERO, DVec2::new(1.1, 0.0)], ..Default::default() };
//! let r = model.bond_force(&mut bond, &k);
//! assert!((r.force_on_j.x + 1.0).abs() < 1e-12);
//! // The tangent stiffness comes for free, by central differences: k along the axis.
//! let kt = model.tangent_stiffness(&bond, &k);
//! assert!((kt[3][3] - 10.0).abs() < 1e-6);
//! ```
//!
//! The repository's `examples/custom_cohesion.rs` takes the same idea to a whole scene: a
//! spring that snaps at a critical strain, with an exact tangent, glueing two squares that
//! are pulled apart, and tests that it snaps at the right strain and that the work of the
//! pull is what the snap releases (`cargo test --example custom_cohesion`).

mod beam;
mod brittle;
mod check;
mod damage;
mod interface;

pub use beam::{BeamDeformation, BeamElasticity, BeamSection};
pub use brittle::{BrittleBeam, BrittleBeamBond, BrittleBeamParameters};
pub use damage::{DamageBeam, DamageBeamBond, DamageBeamParameters};
pub use glam;
pub use interface::{
    InterfaceBond, InterfaceParameters, InterfacePoint, InterfaceSpec, MAX_INTERFACE_POINTS,
    SofteningInterface,
};

use glam::DVec2;

pub use dem_geom::InvalidValue;

/// The state of both particles of a bond at the current step.
///
/// ```
/// use dem_cohesion::{BondGeometry, BondKinematics, glam::DVec2};
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], angles: [0.1, 0.2], ..Default::default() };
/// let k = BondKinematics::at_rest(&g);
/// assert_eq!(k.generalized_coordinates(), [0.0, 0.0, 0.1, 1.0, 0.0, 0.2]);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BondKinematics {
    /// Centres of mass of particle i and particle j.
    pub position: [DVec2; 2],
    /// Rotation angles φ of i and j (radians).
    pub angle: [f64; 2],
    /// Velocities of the centres.
    pub velocity: [DVec2; 2],
    /// Angular velocities.
    pub angular_velocity: [f64; 2],
    /// The time step.
    pub dt: f64,
}

impl BondKinematics {
    /// The pair at rest in its bonding configuration (zero velocities, dt = 0).
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, BondKinematics, glam::DVec2};
    /// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// assert_eq!(BondKinematics::at_rest(&g).position, g.centres);
    /// ```
    pub fn at_rest(geometry: &BondGeometry) -> Self {
        Self {
            position: geometry.centres,
            angle: geometry.angles,
            ..Default::default()
        }
    }

    /// q = (x_i, y_i, θ_i, x_j, y_j, θ_j).
    ///
    /// ```
    /// # use dem_cohesion::{BondKinematics, glam::DVec2};
    /// let k = BondKinematics { position: [DVec2::new(1.0, 2.0), DVec2::new(3.0, 4.0)],
    ///                          angle: [5.0, 6.0], ..Default::default() };
    /// assert_eq!(k.generalized_coordinates(), [1.0, 2.0, 5.0, 3.0, 4.0, 6.0]);
    /// ```
    pub fn generalized_coordinates(&self) -> [f64; 6] {
        let [pi, pj] = self.position;
        [pi.x, pi.y, self.angle[0], pj.x, pj.y, self.angle[1]]
    }

    /// The kinematics with positions and angles from q = (x_i, y_i, θ_i, x_j, y_j, θ_j);
    /// velocities and dt kept.
    ///
    /// ```
    /// # use dem_cohesion::BondKinematics;
    /// let q = [1.0, 2.0, 5.0, 3.0, 4.0, 6.0];
    /// let k = BondKinematics { dt: 1e-6, ..Default::default() }.with_generalized_coordinates(q);
    /// assert_eq!((k.generalized_coordinates(), k.dt), (q, 1e-6));
    /// ```
    pub fn with_generalized_coordinates(self, q: [f64; 6]) -> Self {
        Self {
            position: [DVec2::new(q[0], q[1]), DVec2::new(q[3], q[4])],
            angle: [q[2], q[5]],
            ..self
        }
    }
}

/// What happened to a bond at this step.
///
/// ```
/// use dem_cohesion::{BondGeometry, BondKinematics, BondStatus, CohesionModel, DamageBeam,
///                    DamageBeamParameters, glam::DVec2};
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
///     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
/// let model = DamageBeam::new(DamageBeamParameters::glued_nuts());
/// let mut bond = model.bond(&g).unwrap();
/// let at = |x: f64| BondKinematics { position: [DVec2::ZERO, DVec2::new(x, 0.0)], ..Default::default() };
/// assert_eq!(model.bond_force(&mut bond, &at(1.001)).status, BondStatus::Intact);
/// assert_eq!(model.bond_force(&mut bond, &at(1.1)).status, BondStatus::Damaged);
/// assert_eq!(model.bond_force(&mut bond, &at(1.3)).status, BondStatus::Broken);
/// ```
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize,
)]
pub enum BondStatus {
    /// Elastic, undamaged.
    #[default]
    Intact,
    /// Damage has started or grown (damage and interface models).
    Damaged,
    /// The bond is gone; from the next step on the pair interacts by contact only.
    Broken,
}

/// The response of one bond: forces and torques on its two particles.
///
/// ```
/// use dem_cohesion::{BondResponse, glam::DVec2};
/// let r = BondResponse { force_on_j: DVec2::new(1.0, 2.0), torque: [3.0, 4.0], ..Default::default() };
/// assert_eq!(r.generalized_forces(), [-1.0, -2.0, 3.0, 1.0, 2.0, 4.0]);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BondResponse {
    /// Force on particle j (particle i receives the opposite).
    pub force_on_j: DVec2,
    /// Torques about the centres of mass of i and j (the force couple included).
    pub torque: [f64; 2],
    /// Elastic energy stored in the bond.
    pub energy: f64,
    /// Power dissipated by damage or plasticity, ≥ 0.
    pub dissipation_power: f64,
    /// The bond's status after this step.
    pub status: BondStatus,
}

impl BondResponse {
    /// The generalized forces Q = (F_i,x, F_i,y, τ_i, F_j,x, F_j,y, τ_j) on the
    /// coordinates of [`BondKinematics::generalized_coordinates`], F_i = −F_j.
    ///
    /// ```
    /// # use dem_cohesion::{BondResponse, glam::DVec2};
    /// let q = BondResponse { force_on_j: DVec2::X, ..Default::default() }.generalized_forces();
    /// assert_eq!(q[0] + q[3], 0.0);
    /// ```
    pub fn generalized_forces(&self) -> [f64; 6] {
        let f = self.force_on_j;
        [-f.x, -f.y, self.torque[0], f.x, f.y, self.torque[1]]
    }
}

/// The geometry of a pair of particles at the moment they are bonded: what a model needs
/// to make a bond's rest state (a beam's length and cross-section, an interface's edge).
///
/// ```
/// use dem_cohesion::{BondGeometry, glam::DVec2};
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
///     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
/// assert_eq!((g.edge[1] - g.edge[0]).length(), 1.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BondGeometry {
    /// Centres of mass of particle i and particle j (world).
    pub centres: [DVec2; 2],
    /// Rotation angles φ of i and j at bonding.
    pub angles: [f64; 2],
    /// The two ends of the edge the particles share (world): a beam's cross-section height
    /// is its length, an interface lies along it.
    pub edge: [DVec2; 2],
    /// Out-of-plane thickness t of the bond.
    pub thickness: f64,
}

/// The tangent stiffness of a bond, `K[a][b] = −∂Q_a/∂q_b`, in the generalized coordinates
/// q = (x_i, y_i, θ_i, x_j, y_j, θ_j) and forces Q of [`BondResponse::generalized_forces`].
/// For an elastic bond it is the Hessian of the stored energy (symmetric, positive
/// semi-definite at rest, with the three rigid-body modes in its null space).
///
/// ```
/// use dem_cohesion::{BondGeometry, BondKinematics, BondStiffness, BrittleBeam,
///                    BrittleBeamParameters, CohesionModel, glam::DVec2};
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
///     edge: [DVec2::new(0.5, -0.1), DVec2::new(0.5, 0.1)], thickness: 1.0, ..Default::default() };
/// let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
/// let k: BondStiffness = model.tangent_stiffness(&model.bond(&g).unwrap(), &BondKinematics::at_rest(&g));
/// // A translation of both particles along x costs nothing: the row sums vanish.
/// assert!((k[0][0] + k[0][3]).abs() < 1e-6 * k[0][0]);
/// ```
pub type BondStiffness = [[f64; 6]; 6];

/// A cohesion model: the law of the bonds between glued particles.
///
/// The simulation makes every bond once with [`bond`](Self::bond) from the rest geometry
/// of its pair, then calls [`bond_force`](Self::bond_force) once per step with the pair's
/// kinematics (in parallel over bonds: a bond's history lives in the bond, the model is
/// shared), applies the forces, books energy and dissipation, and removes bonds whose
/// status is [`BondStatus::Broken`].
///
/// ```
/// use dem_cohesion::{BondGeometry, BondKinematics, CohesionModel, InterfaceParameters,
///                    SofteningInterface, glam::DVec2};
/// fn total_force<M: CohesionModel>(model: &M, bonds: &mut [M::Bond], k: &BondKinematics) -> DVec2 {
///     bonds.iter_mut().map(|b| model.bond_force(b, k).force_on_j).sum()
/// }
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
///     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
/// let model = SofteningInterface::new(InterfaceParameters::concrete_matrix());
/// let mut bonds = vec![model.bond(&g).unwrap()];
/// assert_eq!(total_force(&model, &mut bonds, &BondKinematics::at_rest(&g)), DVec2::ZERO);
/// ```
pub trait CohesionModel: Send + Sync {
    /// Per-bond data: rest geometry, parameters that may vary per bond, damage history.
    type Bond: Clone + Send + Sync + std::fmt::Debug;
    /// A new bond from the geometry of the pair, with the model's own parameters.
    fn bond(&self, geometry: &BondGeometry) -> Result<Self::Bond, CohesionError>;
    /// The bond's forces for this step; may update its history.
    fn bond_force(&self, bond: &mut Self::Bond, k: &BondKinematics) -> BondResponse;
    /// Whether ordinary contact acts between the two particles while their bond holds:
    /// `true` for an overlay lattice (beams), `false` for a model that carries the
    /// contact itself (an interface in compression).
    fn contact_while_bonded(&self) -> bool {
        true
    }
    /// The tangent stiffness K = −∂Q/∂q of `bond` at `k` (see [`BondStiffness`]), for a
    /// Newton solution of a static problem. The bond is not changed: history-dependent
    /// models give the consistent tangent of a step from their current state.
    ///
    /// The default takes central differences of [`bond_force`](Self::bond_force) on copies
    /// of the bond ([`central_difference_stiffness`]) with steps 1e-6·|x_j − x_i| and
    /// 1e-6 rad; models override it with an analytic matrix or better-scaled steps.
    fn tangent_stiffness(&self, bond: &Self::Bond, k: &BondKinematics) -> BondStiffness {
        let l = (k.position[1] - k.position[0]).length();
        let dx = if l.is_finite() && l > 0.0 {
            1e-6 * l
        } else {
            1e-6
        };
        central_difference_stiffness(self, bond, k, [dx, 1e-6])
    }
}

/// The tangent stiffness of `bond` at `k` by central differences of `bond_force` on
/// copies of the bond: `K[a][b] = −(Q_a(q + δ_b e_b) − Q_a(q − δ_b e_b))/(2δ_b)`, with
/// δ = `steps[0]` for the four translations and `steps[1]` for the two rotations. The pair
/// is first translated so that x_i is at the origin (a bond's forces depend only on the
/// relative position of its particles), which keeps the perturbations clear of the
/// round-off of large coordinates. Error O(δ²) plus round-off O(ε·|x_j − x_i|/δ);
/// allocation-free if the bond's `Clone` is.
///
/// ```
/// use dem_cohesion::{central_difference_stiffness, BondGeometry, BondKinematics,
///                    BrittleBeam, BrittleBeamParameters, CohesionModel};
/// use dem_cohesion::glam::DVec2;
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
///     edge: [DVec2::new(0.5, -0.1), DVec2::new(0.5, 0.1)], thickness: 1.0, ..Default::default() };
/// let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
/// let bond = model.bond(&g).unwrap();
/// let k = BondKinematics::at_rest(&g);
/// let numeric = central_difference_stiffness(&model, &bond, &k, [1e-6, 1e-6]);
/// let exact = model.tangent_stiffness(&bond, &k);
/// assert!((numeric[3][3] - exact[3][3]).abs() < 1e-6 * exact[3][3]); // EA/L = 2e9
/// ```
pub fn central_difference_stiffness<M: CohesionModel + ?Sized>(
    model: &M,
    bond: &M::Bond,
    k: &BondKinematics,
    steps: [f64; 2],
) -> BondStiffness {
    // Bond forces depend on the relative position only: move x_i to the origin so that
    // the perturbations are not lost in the round-off of large coordinates.
    let origin = k.position[0];
    let k = &BondKinematics {
        position: [DVec2::ZERO, k.position[1] - origin],
        ..*k
    };
    let q = k.generalized_coordinates();
    let mut out = [[0.0; 6]; 6];
    for b in 0..6 {
        let h = if b % 3 == 2 { steps[1] } else { steps[0] };
        let eval = |delta: f64| {
            let mut qb = q;
            qb[b] += delta;
            let mut copy = bond.clone();
            model
                .bond_force(&mut copy, &k.with_generalized_coordinates(qb))
                .generalized_forces()
        };
        let plus = eval(h);
        let minus = eval(-h);
        for a in 0..6 {
            out[a][b] = -(plus[a] - minus[a]) / (2.0 * h);
        }
    }
    out
}

/// What is wrong when a bond cannot be made or a parameter is out of range.
///
/// ```
/// use dem_cohesion::{BeamElasticity, CohesionError};
/// let err = BeamElasticity::new(0.0, 1.0).unwrap_err();
/// assert!(matches!(err, CohesionError::Invalid(e) if e.name == "youngs_modulus"));
/// ```
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CohesionError {
    /// The model makes no bonds (`NoCohesion`).
    #[error("this cohesion model makes no bonds")]
    NoBonds,
    /// A parameter or a geometric quantity is out of range; the owner is the model.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
}

/// No cohesion: the default. Its bond type is uninhabited, so no bond can be created and a
/// scene without cohesion pays nothing for the slot.
///
/// ```
/// use dem_cohesion::{BondGeometry, CohesionError, CohesionModel, NoCohesion};
/// assert_eq!(NoCohesion.bond(&BondGeometry::default()).unwrap_err(), CohesionError::NoBonds);
/// // NoCohesion's bonds cannot exist: the type is uninhabited.
/// let bonds: Vec<<NoCohesion as CohesionModel>::Bond> = Vec::new();
/// assert!(bonds.is_empty());
/// assert_eq!(std::mem::size_of::<NoCohesion>(), 0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct NoCohesion;

/// The bond type of [`NoCohesion`]: uninhabited, so no value of it exists. Unlike
/// [`std::convert::Infallible`] it implements serde's traits, so a simulation without
/// cohesion can be saved like any other (a saved list of `NoBond`s is always empty).
///
/// ```
/// use dem_cohesion::NoBond;
/// let none: Vec<NoBond> = serde_json::from_str("[]").unwrap();
/// assert!(none.is_empty());
/// assert!(serde_json::from_str::<NoBond>("0").is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum NoBond {}

impl CohesionModel for NoCohesion {
    type Bond = NoBond;

    fn bond(&self, _: &BondGeometry) -> Result<Self::Bond, CohesionError> {
        Err(CohesionError::NoBonds)
    }

    fn bond_force(&self, bond: &mut Self::Bond, _: &BondKinematics) -> BondResponse {
        match *bond {}
    }

    fn tangent_stiffness(&self, bond: &Self::Bond, _: &BondKinematics) -> BondStiffness {
        match *bond {}
    }
}
