//! Time integrators for rigid polygonal particles in 2-D: Gear's fifth-order
//! predictor–corrector ([`GearPc5`]), its variant for strong damping
//! ([`GearPc5Damped`]) and velocity Verlet ([`VelocityVerlet`]).
//!
//! # Overview
//!
//! Every particle has three generalised coordinates q = (x₁, x₂, φ) — the centre
//! of mass and the rotation angle — and their rates v = (ẋ₁, ẋ₂, φ̇), stored
//! together in a [`Dof`]. The equation of motion (eq. 1–2 of the paper,
//! M^g ẍ^g = f^g + f̂^g) is solved for the generalised acceleration
//! a = M⁻¹(f + f̂) by the simulation; this crate only advances q and v in time.
//!
//! An [`Integrator`] works in two phases around the simulation's force pass,
//! like LAMMPS' initial/final integrate:
//!
//! 1. [`Integrator::predict`] moves q and v to t + Δt (forces may depend on the
//!    predicted v, e.g. the damping terms of eq. 5 and 7);
//! 2. the simulation computes a = M⁻¹(f + f̂) at the predicted state;
//! 3. [`Integrator::correct`] finishes the step with that acceleration.
//!
//! Per-particle data carried from step to step (Gear: the higher derivatives;
//! Verlet: the last acceleration) is the associated type
//! [`Integrator::State`], so the simulation can keep it in a contiguous array
//! next to the [`Dof`]s.
//!
//! | method | global order | largest stable ωΔt, undamped oscillator (ρ ≤ 1) | ωΔt at which the amplitude grows 10× within 10⁴ periods |
//! | --- | --- | --- | --- |
//! | [`VelocityVerlet`] | 2 | 2 (exact; 2.0000 measured) | 2.0000 |
//! | [`GearPc5::new`] (α₀ = 3/16) | 5 | 0.3130 | 0.386 |
//! | [`GearPc5::position_only`] (α₀ = 3/20) | 6 in q (5 in v) for ẍ = f(x); 5 with velocity-dependent forces | none: ρ > 1 for every Δt > 0 | 0.343 |
//! | [`GearPc5Damped`] (α₀ = 3/16, forces see v + aΔt) | 5 for ẍ = f(x) (bit for bit [`GearPc5`]); 2 with velocity-dependent forces | 0.3130 | 0.386 |
//!
//! ρ is the spectral radius of the one-step amplification matrix of
//! ẍ = −ω²x. All figures come from `tests/harmonic_oscillator.rs`:
//! the orders from `convergence_order_undamped` and `convergence_order_damped`,
//! the limits from `largest_stable_step_spectral` (spectral radius from the
//! growth of ‖Mᵏ‖, cross-checked by `largest_stable_step_sensitive_run`, a run
//! of 2·10⁶ steps) and `largest_step_before_blow_up` (bisection over 10⁴
//! periods). The derivations are in the docs of [`GearPc5`] and
//! [`VelocityVerlet`].
//!
//! With physical damping (every DEM contact of eq. 5 and 7 has some) the
//! limits change: see [`GearPc5`], section "Stability". For damping alone
//! (ẍ = −γẋ) the limits are γΔt ≤ 2 for Verlet, **0.163** for [`GearPc5`] and
//! **1.314** for [`GearPc5Damped`].
//!
//! ```
//! use dem_integrate::Dof;
//! use glam::DVec3;
//!
//! let dof = Dof::new(DVec3::new(0.0, 1.0, 0.0), DVec3::ZERO);
//! assert_eq!(dof.q.y, 1.0);
//! ```
//!
//! # Gear with strong damping
//!
//! The paper runs Gear at Δt = 10⁻⁶ s with γₙ = 10⁵ 1/s (Section 5.5). Read as
//! eq. 5 and 7 write it, f = M_eff·γₙ·vₙ, γₙ is a rate (1/s) and is the damping
//! rate of the relative motion of one pair: γΔt = 0.10, inside [`GearPc5`]'s
//! limit. A particle of a dense pack carries about six such dashpots, and its most
//! damped mode has γ ≈ 3γₙ (each contact's M_eff = m/2 on one particle's mass),
//! γΔt ≈ 0.30: beyond the limit 0.163, so the textbook corrector (force at the
//! predicted velocity) grows there by about 1.4× per step. [`GearPc5`] is that
//! textbook corrector; [`GearPc5Damped`] lets the force pass see the Euler velocity
//! v + aΔt instead, which is stable to γΔt = 1.314 at the price of second order
//! with damping (its docs derive both and compare the candidates). The paper's
//! text does not say which velocity its damping saw; a code that evaluates the
//! damping with a lower-order velocity (the previous step's, say, stable to
//! γΔt = 1.372) runs the paper's settings without trouble.
//!
//! Could γₙ mean something else? The paper prints "γₙ = 10⁵" without a unit. As a
//! rate it is unit-free across the paper's own system (kN, cm, g, s), since
//! seconds are seconds. A damping per unit overlap area, f = M_eff·γₙ·A₀·vₙ
//! (γₙ in 1/(s·cm²)), would be far weaker: in the dense biaxial test (cells of
//! about 1 cm², d_c ≈ 0.57 cm, E_n = 100 kN/cm², side pressure q = 1 kN/cm²,
//! so a contact force of about q·d ≈ 1.1 kN per cm of thickness) eq. 5 gives
//! A₀ = f·d_c/E_n ≈ 6·10⁻³ cm², a rate of about 600 1/s, γΔt ≈ 6·10⁻⁴: an
//! almost elastic contact (ζ ≈ 0.005) and stable for any of these methods. As a
//! rate, γₙ = 10⁵ 1/s makes one face contact of such cells (ω ≈ 7·10⁴ 1/s)
//! damped at ζ = γₙ/2ω ≈ 0.7, a restitution of a few per cent: what a
//! quasi-static test wants. Eq. 5 and 7 as written
//! have no A₀ in the damping term, so this library takes γₙ as the rate; the other
//! reading cannot be excluded from the text alone.
//!
//! Measured on a settled pile of 2500 random polygons with the paper's material
//! (`examples/stability_table.rs`, table in `docs/stability.md`): with
//! γₙ = 10⁵ 1/s, [`GearPc5`]'s step estimate is 2.4·10⁻⁷ s and the pile fails
//! at 2.0 (eq. 7) and 1.62 (eq. 5) times it, so the paper's step, 4.1 times the
//! estimate, is out of reach; [`GearPc5Damped`]'s estimate is 1.2·10⁻⁶ s (eq. 7) to
//! 1.5·10⁻⁶ s (eq. 5), the pile is stable to 3 times it, and the paper's
//! Δt = 10⁻⁶ s is inside.
//!
//! # When to use
//!
//! - [`GearPc5`] (default α₀ = 3/16) is the paper's integrator: explicit, one
//!   force evaluation per step, fifth order on smooth motion, slightly
//!   dissipative. Use it to reproduce the paper, for damped contact dynamics,
//!   and wherever accuracy per force evaluation matters more than long-time
//!   energy behaviour. Its stable step is small (ωΔt < 0.313 on the undamped
//!   oscillator, with ω the highest contact frequency), which is rarely binding
//!   in DEM, where Δt is chosen well below the contact time anyway.
//! - [`VelocityVerlet`] is the reference: symplectic, second order, six times
//!   larger stable step (ωΔt < 2), no energy drift for conservative forces
//!   (eq. 7 without damping). It sees velocity-dependent forces only at the
//!   half-step velocity, which makes it first-order accurate for damped
//!   contacts.
//! - [`GearPc5Damped`] is [`GearPc5`] for strongly damped packs (the paper's
//!   γₙ = 10⁵ 1/s at Δt = 10⁻⁶ s): the same method for forces of the positions,
//!   stable with damping up to γΔt = 1.314 instead of 0.163, but second order
//!   (not fifth) in the damped motion. Use it where the step estimate of a
//!   [`GearPc5`] scene is set by damping.
//! - [`GearPc5::position_only`] (α₀ = 3/20) is for forces that depend on
//!   positions only; it is one order more accurate in q there, but its
//!   amplitude grows slowly (|λ| − 1 ≈ 0.07 (ωΔt)⁸ per step) without damping.
//!
//! ```
//! use dem_integrate::{GearPc5, Integrator, VelocityVerlet};
//!
//! // Stable step for a contact of stiffness k and effective mass m: ω = sqrt(k/m).
//! let (k, m): (f64, f64) = (1.0e6, 1.0e-2);
//! let omega = (k / m).sqrt();
//! let dt_gear = 0.3130 / omega;
//! let dt_verlet = 2.0 / omega;
//! assert!(dt_gear < dt_verlet);
//! assert_eq!(GearPc5::default().name(), "GearPc5");
//! assert_eq!(VelocityVerlet.name(), "VelocityVerlet");
//! ```
//!
//! # Basic usage
//!
//! The simulation keeps one [`Dof`] and one [`Integrator::State`] per particle,
//! calls [`Integrator::initialize`] once with the accelerations at t = 0, and
//! then per step: `predict` → force pass at the predicted state → `correct`
//! ([`Integrator::step`] does the three in one call when the force pass is a
//! closure). A particle falling under gravity:
//!
//! ```
//! use dem_integrate::{Dof, GearPc5, Integrator};
//! use glam::DVec3;
//!
//! let gear = GearPc5::new();
//! let g = DVec3::new(0.0, -9.81, 0.0);
//! let mut dof = Dof::new(DVec3::new(0.0, 10.0, 0.0), DVec3::new(1.0, 0.0, 0.5));
//! let mut state = Default::default();
//! gear.initialize(&dof, &mut state, g);
//!
//! let dt = 1.0e-3;
//! for _ in 0..1000 {
//!     gear.predict(&mut dof, &mut state, dt);
//!     let accel = g; // here the simulation computes M⁻¹(f + f̂) at the predicted state
//!     gear.correct(&mut dof, &mut state, accel, dt);
//! }
//! // A constant acceleration is integrated exactly (to round-off).
//! let t = 1.0;
//! let exact = DVec3::new(t, 10.0 - 0.5 * 9.81 * t * t, 0.5 * t);
//! assert!((dof.q - exact).length() < 1e-12);
//! ```
//!
//! Because the state stores unscaled derivatives, Δt may change from one step
//! to the next, as long as `predict` and `correct` of one step get the same Δt.
//!
//! # Implementing your own
//!
//! An integrator is a small `Clone + Debug` value with an associated per-particle
//! state. The symplectic Euler method (kick, then drift, first order) in a dozen
//! lines; here the whole step happens in `predict` with the acceleration of
//! the previous step, and `correct` only stores the new one:
//!
//! ```
//! use dem_integrate::{Dof, Integrator};
//! use glam::DVec3;
//!
//! #[derive(Clone, Copy, Debug, Default)]
//! struct SymplecticEuler;
//!
//! impl Integrator for SymplecticEuler {
//!     type State = DVec3; // the last acceleration
//!     fn initialize(&self, _dof: &Dof, state: &mut DVec3, accel: DVec3) {
//!         *state = accel;
//!     }
//!     fn predict(&self, dof: &mut Dof, state: &mut DVec3, dt: f64) {
//!         dof.v += *state * dt;
//!         dof.q += dof.v * dt;
//!     }
//!     fn correct(&self, _dof: &mut Dof, state: &mut DVec3, accel: DVec3, _dt: f64) {
//!         *state = accel;
//!     }
//! }
//!
//! // Harmonic oscillator ẍ = −x, one period.
//! let euler = SymplecticEuler;
//! let mut dof = Dof::new(DVec3::X, DVec3::ZERO);
//! let mut state = DVec3::ZERO;
//! euler.initialize(&dof, &mut state, -dof.q);
//! let n = 10_000;
//! let dt = std::f64::consts::TAU / n as f64;
//! for _ in 0..n {
//!     euler.step(&mut dof, &mut state, dt, |d| -d.q);
//! }
//! assert!((dof.q - DVec3::X).length() < 1e-3);
//! ```
//!
//! The same integrator drives a whole simulation in the repository's
//! `examples/custom_integrator.rs`, whose tests check its free flight against the method's
//! own closed form and its bounce off an undamped contact
//! (`cargo test --example custom_integrator`).

mod gear;
mod gear_damped;
pub mod stability;
mod verlet;

pub use gear::{ForceDependence, GearPc5, GearState};
pub use gear_damped::{GearDampedState, GearPc5Damped};
pub use verlet::{VelocityVerlet, VerletState};

use glam::DVec3;

/// Generalised coordinates of one rigid particle in 2-D: q = (x₁, x₂, φ)
/// (centre of mass and rotation angle) and their rates v = (ẋ₁, ẋ₂, φ̇).
/// (Paper eq. 1–2: M^g ẍ^g = f^g + f̂^g.)
///
/// The third component is the rotation; the integrators treat all three
/// components alike, so the generalised acceleration passed to
/// [`Integrator::correct`] must be (f₁/m, f₂/m, M/I).
///
/// ```
/// use dem_integrate::Dof;
/// use glam::DVec3;
///
/// let dof = Dof::new(DVec3::new(1.0, 2.0, 0.1), DVec3::new(0.0, -1.0, 3.0));
/// assert_eq!(dof.position(), glam::DVec2::new(1.0, 2.0));
/// assert_eq!(dof.angle(), 0.1);
/// assert_eq!(Dof::default(), Dof::new(DVec3::ZERO, DVec3::ZERO));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dof {
    /// Generalised coordinates (x₁, x₂, φ).
    pub q: DVec3,
    /// Generalised velocities (ẋ₁, ẋ₂, φ̇).
    pub v: DVec3,
}

impl Dof {
    /// Coordinates `q` and rates `v`.
    ///
    /// ```
    /// use dem_integrate::Dof;
    /// use glam::DVec3;
    ///
    /// let dof = Dof::new(DVec3::X, DVec3::Z);
    /// assert_eq!((dof.q, dof.v), (DVec3::X, DVec3::Z));
    /// ```
    #[inline]
    pub const fn new(q: DVec3, v: DVec3) -> Self {
        Self { q, v }
    }

    /// A particle at rest at `q`.
    ///
    /// ```
    /// use dem_integrate::Dof;
    /// use glam::DVec3;
    ///
    /// assert_eq!(Dof::at_rest(DVec3::ONE).v, DVec3::ZERO);
    /// ```
    #[inline]
    pub const fn at_rest(q: DVec3) -> Self {
        Self { q, v: DVec3::ZERO }
    }

    /// Centre of mass (x₁, x₂).
    ///
    /// ```
    /// use dem_integrate::Dof;
    /// use glam::{DVec2, DVec3};
    ///
    /// assert_eq!(Dof::at_rest(DVec3::new(3.0, 4.0, 1.0)).position(), DVec2::new(3.0, 4.0));
    /// ```
    #[inline]
    pub fn position(&self) -> glam::DVec2 {
        self.q.truncate()
    }

    /// Rotation angle φ (radians, counter-clockwise).
    ///
    /// ```
    /// use dem_integrate::Dof;
    /// use glam::DVec3;
    ///
    /// assert_eq!(Dof::at_rest(DVec3::new(3.0, 4.0, 1.0)).angle(), 1.0);
    /// ```
    #[inline]
    pub fn angle(&self) -> f64 {
        self.q.z
    }

    /// Translational velocity (ẋ₁, ẋ₂).
    ///
    /// ```
    /// use dem_integrate::Dof;
    /// use glam::{DVec2, DVec3};
    ///
    /// let dof = Dof::new(DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0));
    /// assert_eq!(dof.velocity(), DVec2::new(1.0, 2.0));
    /// ```
    #[inline]
    pub fn velocity(&self) -> glam::DVec2 {
        self.v.truncate()
    }

    /// Angular velocity φ̇.
    ///
    /// ```
    /// use dem_integrate::Dof;
    /// use glam::DVec3;
    ///
    /// assert_eq!(Dof::new(DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0)).angular_velocity(), 3.0);
    /// ```
    #[inline]
    pub fn angular_velocity(&self) -> f64 {
        self.v.z
    }
}

/// A time integrator in two phases, called by the simulation around its force pass:
/// `predict` moves q and v to t+Δt before forces are computed (forces may depend on the predicted v);
/// `correct` receives the generalised acceleration a = M⁻¹(f + f̂) computed at the predicted state and finishes the step.
///
/// One step is `predict(dof, state, dt)`, the force pass on the predicted
/// [`Dof`]s, then `correct(dof, state, accel, dt)` with the same `dt`
/// ([`step`](Integrator::step) does the three for a force closure). Between
/// steps `dt` may change. The methods act on one particle and allocate
/// nothing; the simulation loops over its arrays.
///
/// ```
/// use dem_integrate::{Dof, Integrator, VelocityVerlet};
/// use glam::DVec3;
///
/// fn fall<I: Integrator>(integrator: &I) -> Dof {
///     let g = DVec3::new(0.0, -10.0, 0.0);
///     let mut dof = Dof::default();
///     let mut state = I::State::default();
///     integrator.initialize(&dof, &mut state, g);
///     for _ in 0..10 {
///         integrator.predict(&mut dof, &mut state, 0.1);
///         integrator.correct(&mut dof, &mut state, g, 0.1);
///     }
///     dof
/// }
/// assert!((fall(&VelocityVerlet).q.y + 5.0).abs() < 1e-12);
/// ```
pub trait Integrator: Send + Sync + Clone + std::fmt::Debug {
    /// Per-particle state carried between steps (Gear: the higher derivatives; Verlet: the last acceleration).
    type State: Default + Clone + Send + Sync + std::fmt::Debug;

    /// Called once before the first step with the acceleration at t = 0.
    fn initialize(&self, dof: &Dof, state: &mut Self::State, accel: DVec3);

    /// First phase of a step of length `dt`: moves `dof` (and `state`) to the
    /// predicted state at t + Δt, at which the simulation then computes the
    /// forces.
    fn predict(&self, dof: &mut Dof, state: &mut Self::State, dt: f64);

    /// Second phase: finishes the step with the generalised acceleration
    /// `accel` = M⁻¹(f + f̂) computed at the predicted state. `dt` must be the
    /// one passed to the preceding [`predict`](Integrator::predict).
    fn correct(&self, dof: &mut Dof, state: &mut Self::State, accel: DVec3, dt: f64);

    /// The largest Δt for which the method is stable on the test equation
    /// ẍ = −ω²x − γẋ (`omega` = ω ≥ 0 in 1/s, `damping_rate` = γ ≥ 0 in 1/s), with the
    /// force evaluated at the state `predict` leaves, as the simulation evaluates it. A
    /// particle on springs k and dashpots c is such an oscillator with ω² = k/m, γ = c/m;
    /// the simulation's step estimate asks this for its stiffest and most damped mode (see
    /// [`stability`]). Infinite when ω = γ = 0, NaN for a negative or non-finite input.
    ///
    /// The default measures it by running the method on the test equation
    /// ([`stability::probe_stable_step`]); methods with a known limit override it.
    ///
    /// ```
    /// use dem_integrate::{Dof, Integrator, VelocityVerlet};
    /// use glam::DVec3;
    ///
    /// /// Symplectic Euler, which keeps the default.
    /// #[derive(Clone, Debug)]
    /// struct Euler;
    /// impl Integrator for Euler {
    ///     type State = DVec3;
    ///     fn initialize(&self, _: &Dof, a: &mut DVec3, accel: DVec3) { *a = accel; }
    ///     fn predict(&self, d: &mut Dof, a: &mut DVec3, dt: f64) { d.v += *a * dt; d.q += d.v * dt; }
    ///     fn correct(&self, _: &mut Dof, a: &mut DVec3, accel: DVec3, _: f64) { *a = accel; }
    /// }
    /// // Undamped, symplectic Euler is stable to ωΔt = 2, like Verlet.
    /// assert!((Euler.stable_step(1.0, 0.0) - 2.0).abs() < 1e-3);
    /// assert_eq!(VelocityVerlet.stable_step(1.0, 0.0), 2.0);
    /// ```
    fn stable_step(&self, omega: f64, damping_rate: f64) -> f64 {
        stability::probe_stable_step(self, omega, damping_rate)
    }

    /// A short human-readable name of the method, for logs and snapshots.
    /// The default is the type's name without its module path.
    ///
    /// ```
    /// use dem_integrate::{GearPc5, Integrator};
    ///
    /// assert_eq!(GearPc5::new().name(), "GearPc5");
    /// ```
    fn name(&self) -> &'static str {
        let full = std::any::type_name::<Self>();
        let path = full.split('<').next().unwrap_or(full);
        path.rsplit("::").next().unwrap_or(path)
    }

    /// One whole step: [`predict`](Integrator::predict), `accel(dof)` at the
    /// predicted state, [`correct`](Integrator::correct). Convenient for a
    /// single particle or a test; a simulation with many interacting
    /// particles calls the two phases itself around its force pass.
    ///
    /// ```
    /// use dem_integrate::{Dof, GearPc5, Integrator};
    /// use glam::DVec3;
    ///
    /// // Damped oscillator ẍ = −x − 0.2ẋ: the force sees the predicted velocity.
    /// let gear = GearPc5::new();
    /// let mut dof = Dof::new(DVec3::X, DVec3::ZERO);
    /// let mut state = Default::default();
    /// gear.initialize(&dof, &mut state, -dof.q);
    /// for _ in 0..1000 {
    ///     gear.step(&mut dof, &mut state, 0.01, |d| -d.q - 0.2 * d.v);
    /// }
    /// // The amplitude decays like e^{−0.1 t}: e^{−1} ≈ 0.37 at t = 10.
    /// assert!(dof.q.length() < 0.4);
    /// ```
    #[inline]
    fn step<F>(&self, dof: &mut Dof, state: &mut Self::State, dt: f64, accel: F)
    where
        F: FnOnce(&Dof) -> DVec3,
    {
        self.predict(dof, state, dt);
        let a = accel(dof);
        self.correct(dof, state, a, dt);
    }
}
