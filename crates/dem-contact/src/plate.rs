//! Friction between a particle and the background plate it lies on (paper Section 3.3,
//! eq. 10).
//!
//! ## Overview
//! In the steel-nut experiments of Section 6.1 the particles lie flat on a steel plate.
//! Every point of a particle's face that rests on the plate carries a shear stress, an
//! elasto-plastic Coulomb law analogous to the tangential contact law of eq. 9:
//!
//! ```text
//! τ_b = −E_b·u_b^el,      𝓕 = |τ_b| − μ_b·|σ_b| ≤ 0                      (eq. 10)
//! ```
//!
//! with u_b^el the elastic (recoverable) displacement of the point relative to the plate,
//! E_b the plate stiffness (N/m³ in SI: a stress per displacement; the paper's
//! 8.4·10² N/cm³ = 8.4·10⁸ N/m³), μ_b the friction coefficient and σ_b the normal pressure
//! between the face and the plate (for a particle lying flat under gravity σ_b = ρ·g·t,
//! [`PlateFriction::gravity_pressure`]). The stresses are integrated over the face into one
//! force and one torque about the centre of mass:
//!
//! ```text
//! f = ∫_A τ_b dA ≈ Σ_q w_q τ_q,      m = ∫_A r × τ_b dA ≈ Σ_q w_q (r_q × τ_q)
//! ```
//!
//! with r the offset from the centroid and (r_q, w_q) the quadrature points and weights of
//! a [`PlateQuadrature`]. Each point carries its own elastic displacement u_q, the
//! per-particle state: a slice of [`DVec2`] as long as the quadrature, so that a simulation
//! can keep the states of all particles in one contiguous array.
//!
//! The plate force acts on the face, not on the slab: it depends on the out-of-plane
//! thickness t only through σ_b (= ρ·g·t under gravity). The sliding force is
//! μ_b·|σ_b|·A, a fraction μ_b of the particle's weight ρ·g·t·A.
//!
//! ### One step
//! For every point, with (cos φ, sin φ) the particle's rotation, **v** and ω its velocity
//! and angular velocity and Δt the step ([`PlateInput`]):
//!
//! 1. r_q = R(φ)·p_q, the point's current world offset from the centroid (p_q in the body
//!    frame);
//! 2. **v**_q = **v** + ω **e**₃ × r_q, trial u_q ← u_q + **v**_q·Δt, trial τ_q = −E_b·u_q;
//! 3. if |τ_q| > μ_b|σ_b| the point slides: τ_q is returned to the cap along its own
//!    direction and u_q shortened to match (u_q = −τ_q/E_b); the slip is the length cut
//!    off;
//! 4. the force is Σ w_q τ_q, the torque Σ w_q (r_q × τ_q), the stored elastic energy
//!    Σ w_q ½E_b|u_q|², the power dissipated by sliding Σ w_q μ_b|σ_b|·|slip_q|/Δt.
//!
//! The ledger: the plate's work on the particle over a step equals the change of the
//! stored energy plus the dissipation booked, up to Σ w_q ½E_b|Δu_q|² per step (the
//! O(Δt²) of the incremental update; `tests/background_plate.rs` checks the identity).
//! The dissipation is booked at the current cap; if |σ_b| falls between steps, the spring
//! energy freed by the lower cap is not booked (under a constant gravity pressure this
//! never happens).
//!
//! **The displacements u_q are world-frame vectors**: the plate does not rotate, and the
//! spring of a point ties it to the spot of the plate it stuck to, whatever the particle's
//! rotation. They are *not* rotated with the particle.
//!
//! `velocity·dt` and `angular_velocity·dt` are taken as the motion of the particle over
//! the step, and r_q at the rotation given (the end of the step): pass the velocity at
//! which the integrator moves the particle over the step (the predicted velocity of
//! `dem-integrate`'s two-phase step, or (x_{n+1} − x_n)/Δt if you have it). The plate is
//! at rest; for a moving plate pass the particle's velocity relative to it (translation
//! only).
//!
//! ## When to use
//! For particles lying on a surface (the steel nuts on a plate of Section 6.1, eqs. 7 +
//! 9 + 10): it makes a lone particle slide to rest after v₀²/(2μ_b g), holds a particle
//! against a push below μ_b·|σ_b|·A, and brakes spinning particles with the torque
//! μ_b|σ_b|∫|r| dA. Leave it out for specimens standing between low-friction panes
//! (Section 6.2.2) or in a vertical plane under gravity.
//!
//! The law has no damping (eq. 10 has none): a particle that has come to rest on the plate
//! keeps oscillating on the point springs with an amplitude of at most the elastic
//! pre-slide distance μ_b|σ_b|/E_b (1·10⁻⁷ m for the paper's nuts with t = 1 cm).
//!
//! ### The time step
//! A point of area dA has the mass ρ·t·dA and the plate stiffness E_b·dA; so has the whole
//! particle, in translation (E_b·A against ρ·t·A) and in rotation (E_b·J against ρ·t·J):
//! the plate adds the angular frequency ω_b = √(E_b/(ρ·t)), the point-spring period
//! 2π·√(ρ·t/E_b). An explicit step must resolve it (ω_b·Δt < 2 for velocity Verlet, ≲ 0.3
//! for the Gear corrector). The paper's nuts (ρ = 3300 kg/m³, t = 1 cm, E_b = 8.4·10⁸ N/m³)
//! have ω_b ≈ 5.0·10³ 1/s, a period of 1.25 ms: ω_b·Δt = 0.05 at Δt = 10⁻⁵ s.
//!
//! ## Basic usage
//! ```
//! use dem_contact::plate::{PlateFriction, PlateInput, PlateQuadrature};
//! use dem_geom::{ConvexPolygon, glam::DVec2};
//!
//! // The steel nuts of Section 6.1 in SI: E_b = 8.4e2 N/cm³, μ_b = 0.26, ρ = 3.3 g/cm³.
//! let plate = PlateFriction::new(8.4e8, 0.26).unwrap();
//! let nut = ConvexPolygon::regular(6, 0.01).unwrap();
//! let quadrature = PlateQuadrature::new(&nut);           // once per particle shape
//! let mut state = quadrature.zero_state();               // per particle, kept across steps
//! let pressure = PlateFriction::gravity_pressure(3300.0, 9.81, 0.01).unwrap();
//!
//! // A particle sliding at 0.1 m/s along x, after enough steps to slide.
//! let input = PlateInput {
//!     rotation: DVec2::X,
//!     velocity: DVec2::new(0.1, 0.0),
//!     angular_velocity: 0.0,
//!     pressure,
//!     dt: 1e-5,
//! };
//! let mut f = plate.force(&quadrature, &input, &mut state).unwrap();
//! for _ in 0..10 {
//!     f = plate.force(&quadrature, &input, &mut state).unwrap();
//! }
//! // Sliding: the force is μ_b·σ_b·A against the motion, no torque.
//! let limit = 0.26 * pressure * nut.area();
//! assert!((f.force.x + limit).abs() < 1e-12 * limit);
//! assert!(f.torque.abs() < 1e-12 * limit * 0.01);
//! // The power dissipated is the force times the speed.
//! assert!((f.friction_power - limit * 0.1).abs() < 1e-9 * limit * 0.1);
//! ```
//!
//! ## How the quadrature is chosen
//! [`PlateQuadrature::new`] cuts the polygon from its centroid into one triangle per edge
//! and puts three points in each triangle: the interior rule with barycentric coordinates
//! (2/3, 1/6, 1/6) and its permutations and equal weights A_T/3 (Strang & Fix), exact for
//! polynomials of degree 2. That degree is what the rigid-body response needs:
//!
//! * Σ w_q = A (degree 0): the sliding force is exactly μ_b|σ_b|·A and the translational
//!   stiffness exactly E_b·A;
//! * Σ w_q r_q = ∫ r dA = 0 about the centroid (degree 1): a translation produces no
//!   torque and a rotation about the centroid no force, for any shape;
//! * Σ w_q |r_q|² = ∫ |r|² dA = J (degree 2): a small rigid rotation Δφ gives the torque
//!   −E_b·J·Δφ, the rotational stiffness in step with the inertia ρ·t·J.
//!
//! All weights are positive and all points interior, so each point is a patch of the face:
//! the stored energy is positive definite and the dissipation never negative.
//!
//! The friction torque of a spinning particle, μ_b|σ_b|∫|r| dA, integrates a cone with its
//! apex at the centroid, which no polynomial rule integrates exactly. The relative error of
//! the rule on ∫|r| dA (also the error of the spin-down time; see
//! [`PlateQuadrature::radial_moment`]):
//!
//! | shape | points | `new` | `refined(.., 1)` | `refined(.., 2)` |
//! | --- | --- | --- | --- | --- |
//! | regular triangle | 9 | −0.84 % | +0.060 % | +0.0061 % |
//! | square | 12 | −0.81 % | −0.060 % | −0.0069 % |
//! | regular hexagon | 18 | −0.43 % | −0.051 % | −0.0063 % |
//! | rectangle 10 × 1 | 12 | +0.39 % | +0.27 % | +0.061 % |
//!
//! (from `tests/background_plate.rs`, `radial_moment_error_table`). Other degree-2 rules
//! do worse: the edge-midpoint rule (2 points per triangle once shared points are merged)
//! is off by 2 % (hexagon) to 9 % (triangle). A degree-4 six-point rule is ten times
//! better on compact shapes but worse on elongated ones (1.3 % on a 5 × 1 right triangle).
//! For more accuracy [`PlateQuadrature::refined`] splits every triangle into four by its
//! edge midpoints, `levels` times, keeping the three-point rule on each: the points
//! quadruple and the error on compact shapes falls about eightfold per level.

use dem_geom::{ConvexPolygon, glam::DVec2};
use serde::{Deserialize, Serialize};

use crate::InvalidValue;
use crate::params::validated_serde;

/// Plate friction of eq. 10: an elastic shear stress `τ_b = −E_b·u_b^el` at every point of
/// the face, capped by `μ_b·|σ_b|`.
///
/// * `stiffness` E_b > 0: shear stress per displacement (N/m³ in SI; the paper's
///   8.4·10² N/cm³ = 8.4·10⁸ N/m³);
/// * `friction` μ_b ≥ 0 (the paper's 0.26 for steel nuts on steel).
///
/// Serialised as `{"stiffness": .., "friction": ..}` and validated on the way in like the
/// contact laws. See the [module docs](self) for the algorithm and the quadrature.
///
/// ```
/// use dem_contact::plate::PlateFriction;
/// let plate = PlateFriction::new(8.4e8, 0.26).unwrap();
/// let json = serde_json::to_string(&plate).unwrap();
/// assert_eq!(json, r#"{"stiffness":840000000.0,"friction":0.26}"#);
/// let bad = serde_json::from_str::<PlateFriction>(r#"{"stiffness":8.4e8,"friction":-0.26}"#);
/// assert!(bad.unwrap_err().to_string().contains("`friction` = -0.26"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PfData", into = "PfData")]
pub struct PlateFriction {
    stiffness: f64,
    friction: f64,
}

validated_serde!(PlateFriction, PfData, stiffness, friction);

/// What the plate does to one particle in one step, from [`PlateFriction::force`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlateForce {
    /// The force on the particle, `Σ w_q τ_q` (N in SI).
    pub force: DVec2,
    /// The torque on the particle about its centroid, `Σ w_q (r_q × τ_q)`,
    /// counter-clockwise positive.
    pub torque: f64,
    /// The elastic energy stored in the point springs after the step, `Σ w_q ½E_b|u_q|²`.
    pub energy: f64,
    /// The power dissipated by sliding in the step, `Σ w_q μ_b|σ_b|·|slip_q|/Δt` ≥ 0 (named
    /// like [`ContactResponse::friction_power`](crate::ContactResponse::friction_power)).
    pub friction_power: f64,
}

/// The kinematics of one particle in one step, for [`PlateFriction::force`].
///
/// ```
/// use dem_contact::plate::PlateInput;
/// use dem_geom::{Pose, glam::DVec2};
/// let pose = Pose::new(DVec2::new(0.1, 0.2), 0.3);
/// let input = PlateInput {
///     rotation: pose.rotation(),
///     velocity: DVec2::new(0.01, 0.0),
///     angular_velocity: 0.5,
///     pressure: 323.7,
///     dt: 1e-5,
/// };
/// assert!((input.rotation.length() - 1.0).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlateInput {
    /// The particle's rotation (cos φ, sin φ) at the end of the step, a unit vector as from
    /// [`Pose::rotation`](dem_geom::Pose::rotation) (to within 10⁻⁶; it is not
    /// renormalised).
    pub rotation: DVec2,
    /// Velocity of the centroid relative to the plate; `velocity·dt` is taken as its
    /// displacement over the step.
    pub velocity: DVec2,
    /// Angular velocity ω (rad/s, counter-clockwise); `angular_velocity·dt` is taken as the
    /// rotation over the step.
    pub angular_velocity: f64,
    /// Normal pressure σ_b between face and plate (Pa in SI); only |σ_b| enters. ρ·g·t for
    /// a particle lying flat under gravity ([`PlateFriction::gravity_pressure`]); 0 for a
    /// particle off the plate (every spring then lets go, dissipating nothing).
    pub pressure: f64,
    /// The time step Δt > 0.
    pub dt: f64,
}

/// Bad input to [`PlateFriction::force`]; the state is left untouched.
///
/// ```
/// use dem_contact::plate::{PlateFriction, PlateInput, PlateInputError, PlateQuadrature};
/// use dem_geom::{ConvexPolygon, glam::DVec2};
/// let plate = PlateFriction::new(1e8, 0.3).unwrap();
/// let q = PlateQuadrature::new(&ConvexPolygon::regular(4, 1.0).unwrap());
/// let input = PlateInput { rotation: DVec2::X, velocity: DVec2::ZERO, angular_velocity: 0.0,
///                          pressure: 1.0, dt: 0.0 };
/// let mut state = q.zero_state();
/// assert_eq!(plate.force(&q, &input, &mut state).unwrap_err().to_string(),
///     "PlateInput: `dt` = 0 is invalid: must be positive and finite");
/// assert_eq!(plate.force(&q, &PlateInput { dt: 1e-3, ..input }, &mut state[..3]),
///     Err(PlateInputError::StateLength { expected: 12, found: 3 }));
/// ```
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlateInputError {
    /// The state slice is not as long as the quadrature.
    #[error("plate state has {found} displacement vectors, the quadrature has {expected} points")]
    StateLength {
        /// The number of quadrature points, [`PlateQuadrature::len`].
        expected: usize,
        /// The length of the state slice given.
        found: usize,
    },
    /// A field of [`PlateInput`] is out of range: its name (`rotation`, `velocity`,
    /// `angular_velocity`, `pressure`, `dt`) and the offending value (a component, or
    /// |rotation| for a rotation that is not a unit vector).
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
}

/// How far |rotation| may be from 1 in [`PlateInput::rotation`].
const ROTATION_TOL: f64 = 1e-6;

impl PlateInput {
    /// Checks every field; the first bad one is reported.
    fn validate(&self) -> Result<(), InvalidValue> {
        const OWNER: &str = "PlateInput";
        InvalidValue::finite_vector(OWNER, "rotation", self.rotation)?;
        InvalidValue::finite_vector(OWNER, "velocity", self.velocity)?;
        let len = self.rotation.length();
        InvalidValue::require(
            OWNER,
            "rotation",
            len,
            (len - 1.0).abs() <= ROTATION_TOL,
            "must be a unit vector (cos φ, sin φ)",
        )?;
        InvalidValue::finite(OWNER, "angular_velocity", self.angular_velocity)?;
        InvalidValue::finite(OWNER, "pressure", self.pressure)?;
        InvalidValue::positive(OWNER, "dt", self.dt)?;
        Ok(())
    }
}

impl PlateFriction {
    const NAME: &'static str = "PlateFriction";

    /// The law with plate stiffness `stiffness` (E_b > 0, N/m³) and friction coefficient
    /// `friction` (μ_b ≥ 0).
    ///
    /// ```
    /// # use dem_contact::plate::PlateFriction;
    /// assert!(PlateFriction::new(8.4e8, 0.26).is_ok());
    /// assert_eq!(PlateFriction::new(0.0, 0.26).unwrap_err().name, "stiffness");
    /// assert_eq!(PlateFriction::new(8.4e8, f64::NAN).unwrap_err().name, "friction");
    /// ```
    pub fn new(stiffness: f64, friction: f64) -> Result<Self, InvalidValue> {
        Ok(Self {
            stiffness: InvalidValue::positive(Self::NAME, "stiffness", stiffness)?,
            friction: InvalidValue::non_negative(Self::NAME, "friction", friction)?,
        })
    }

    /// E_b.
    ///
    /// ```
    /// # use dem_contact::plate::PlateFriction;
    /// assert_eq!(PlateFriction::new(5.0, 0.1).unwrap().stiffness(), 5.0);
    /// ```
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// μ_b.
    ///
    /// ```
    /// # use dem_contact::plate::PlateFriction;
    /// assert_eq!(PlateFriction::new(5.0, 0.1).unwrap().friction(), 0.1);
    /// ```
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// Checks the parameters (for a value built some other way than [`new`](Self::new)).
    ///
    /// ```
    /// # use dem_contact::plate::PlateFriction;
    /// assert!(PlateFriction::new(5.0, 0.1).unwrap().validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<(), InvalidValue> {
        Self::new(self.stiffness, self.friction).map(|_| ())
    }

    /// The pressure σ_b = ρ·g·t of a particle of density `density` (ρ > 0) and thickness
    /// `thickness` (t > 0) lying flat on the plate under gravity `gravity` (g ≥ 0).
    ///
    /// ```
    /// # use dem_contact::plate::PlateFriction;
    /// // A steel nut 1 cm thick: 3300 kg/m³ · 9.81 m/s² · 0.01 m ≈ 324 Pa.
    /// let p = PlateFriction::gravity_pressure(3300.0, 9.81, 0.01).unwrap();
    /// assert!((p - 323.73).abs() < 1e-9);
    /// assert_eq!(PlateFriction::gravity_pressure(3300.0, -9.81, 0.01).unwrap_err().name,
    ///            "gravity");
    /// ```
    pub fn gravity_pressure(
        density: f64,
        gravity: f64,
        thickness: f64,
    ) -> Result<f64, InvalidValue> {
        const NAME: &str = "PlateFriction::gravity_pressure";
        let rho = InvalidValue::positive(NAME, "density", density)?;
        let g = InvalidValue::non_negative(NAME, "gravity", gravity)?;
        let t = InvalidValue::positive(NAME, "thickness", thickness)?;
        Ok(rho * g * t)
    }

    /// The force and torque of the plate on one particle for one step (eq. 10, integrated
    /// with `quadrature`), advancing the point displacements `state` (one world-frame
    /// vector per quadrature point, [`PlateQuadrature::zero_state`] for a particle just put
    /// down). See the [module docs](self) for the algorithm. Allocates nothing.
    ///
    /// Returns an error, leaving `state` untouched, if `state` is not
    /// [`quadrature.len()`](PlateQuadrature::len) long or a field of `input` is out of
    /// range.
    ///
    /// ```
    /// use dem_contact::plate::{PlateFriction, PlateInput, PlateQuadrature};
    /// use dem_geom::{ConvexPolygon, glam::DVec2};
    /// let plate = PlateFriction::new(1e6, 0.5).unwrap();
    /// let square = ConvexPolygon::rectangle(1.0, 1.0).unwrap();
    /// let q = PlateQuadrature::new(&square);
    /// let mut u = q.zero_state();
    /// // One step of 1 mm along x: every point spring stretches by 1 mm (sticking, since
    /// // E_b·u = 1000 Pa < μ_b·σ_b = 5000 Pa).
    /// let input = PlateInput { rotation: DVec2::X, velocity: DVec2::new(1.0, 0.0),
    ///                          angular_velocity: 0.0, pressure: 1e4, dt: 1e-3 };
    /// let f = plate.force(&q, &input, &mut u).unwrap();
    /// assert!((f.force - DVec2::new(-1000.0, 0.0)).length() < 1e-9);  // −E_b·A·Δx
    /// assert!((f.energy - 0.5).abs() < 1e-12);                        // ½·E_b·A·Δx²
    /// assert_eq!(f.friction_power, 0.0);
    /// assert!(u.iter().all(|u| (*u - DVec2::new(1e-3, 0.0)).length() < 1e-15));
    /// ```
    pub fn force(
        &self,
        quadrature: &PlateQuadrature,
        input: &PlateInput,
        state: &mut [DVec2],
    ) -> Result<PlateForce, PlateInputError> {
        if state.len() != quadrature.len() {
            return Err(PlateInputError::StateLength {
                expected: quadrature.len(),
                found: state.len(),
            });
        }
        input.validate()?;
        let e = self.stiffness;
        let cap = self.friction * input.pressure.abs();
        let dt = input.dt;
        let mut out = PlateForce::default();
        let mut slip_work = 0.0;
        for ((p, w), u) in quadrature
            .points
            .iter()
            .zip(&quadrature.weights)
            .zip(state.iter_mut())
        {
            let r = input.rotation.rotate(*p);
            let v = input.velocity + input.angular_velocity * r.perp();
            let trial = *u + v * dt;
            let trial_tau = -e * trial;
            let magnitude = trial_tau.length();
            let tau = if magnitude <= cap {
                *u = trial;
                trial_tau
            } else {
                // Return to the cap along the trial direction (magnitude > cap ≥ 0).
                let keep = cap / magnitude;
                *u = trial * keep;
                // |slip| = |trial|·(1 − keep) = (|τ_trial| − cap)/E_b.
                slip_work += w * cap * (magnitude - cap) / e;
                trial_tau * keep
            };
            out.force += *w * tau;
            out.torque += w * r.perp_dot(tau);
            out.energy += w * 0.5 * e * u.length_squared();
        }
        out.friction_power = slip_work / dt;
        Ok(out)
    }
}

/// The quadrature points and weights of a particle's face, in the body frame about its
/// centroid; computed once per shape (see the [module docs](self) for the rule and why).
///
/// The points of triangle k of the fan (centroid, vertex k, vertex k+1) come before those
/// of triangle k+1; the order is fixed, so the per-particle state can be stored and
/// restored as a plain slice.
///
/// ```
/// use dem_contact::plate::PlateQuadrature;
/// use dem_geom::ConvexPolygon;
/// let hex = ConvexPolygon::regular(6, 1.0).unwrap();
/// let q = PlateQuadrature::new(&hex);
/// assert_eq!(q.len(), 18);                                 // 3 points × 6 triangles
/// assert!((q.area() - hex.area()).abs() < 1e-14);
/// assert!((q.polar_moment() - hex.polar_moment()).abs() < 1e-14);
/// assert_eq!(PlateQuadrature::refined(&hex, 2).unwrap().len(), 18 * 16);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct PlateQuadrature {
    points: Vec<DVec2>,
    weights: Vec<f64>,
}

impl PlateQuadrature {
    /// The largest `levels` of [`refined`](Self::refined): 3·n·4⁴ = 768·n points for n
    /// vertices.
    pub const MAX_LEVELS: u32 = 4;

    /// Three points per triangle of the centroid fan (3·n points for n vertices).
    ///
    /// ```
    /// # use dem_contact::plate::PlateQuadrature;
    /// # use dem_geom::ConvexPolygon;
    /// let q = PlateQuadrature::new(&ConvexPolygon::rectangle(2.0, 1.0).unwrap());
    /// assert_eq!(q.len(), 12);
    /// assert!(q.weights().iter().all(|w| (*w - 2.0 / 12.0).abs() < 1e-15));
    /// ```
    pub fn new(polygon: &ConvexPolygon) -> Self {
        Self::build(polygon, 0)
    }

    /// The rule of [`new`](Self::new) on each triangle of the centroid fan split into 4^levels
    /// by repeated edge-midpoint subdivision: 3·n·4^levels points, the error on ∫|r| dA
    /// smaller by about 8 per level on compact shapes. `levels` ≤
    /// [`MAX_LEVELS`](Self::MAX_LEVELS).
    ///
    /// ```
    /// # use dem_contact::plate::PlateQuadrature;
    /// # use dem_geom::ConvexPolygon;
    /// let tri = ConvexPolygon::regular(3, 1.0).unwrap();
    /// assert_eq!(PlateQuadrature::refined(&tri, 1).unwrap().len(), 36);
    /// assert_eq!(PlateQuadrature::refined(&tri, 0).unwrap(), PlateQuadrature::new(&tri));
    /// assert_eq!(PlateQuadrature::refined(&tri, 5).unwrap_err().name, "levels");
    /// ```
    pub fn refined(polygon: &ConvexPolygon, levels: u32) -> Result<Self, InvalidValue> {
        if levels > Self::MAX_LEVELS {
            return Err(InvalidValue {
                owner: "PlateQuadrature",
                name: "levels",
                value: f64::from(levels),
                reason: "must be at most PlateQuadrature::MAX_LEVELS = 4",
            });
        }
        Ok(Self::build(polygon, levels))
    }

    fn build(polygon: &ConvexPolygon, levels: u32) -> Self {
        let v = polygon.vertices();
        let n = v.len();
        let per_triangle = 3 * 4usize.pow(levels);
        let mut points = Vec::with_capacity(n * per_triangle);
        let mut weights = Vec::with_capacity(n * per_triangle);
        let mut triangles: Vec<[DVec2; 3]> = Vec::with_capacity(4usize.pow(levels));
        let mut next: Vec<[DVec2; 3]> = Vec::with_capacity(4usize.pow(levels));
        for k in 0..n {
            triangles.clear();
            triangles.push([DVec2::ZERO, v[k], v[(k + 1) % n]]);
            for _ in 0..levels {
                next.clear();
                for &[a, b, c] in &triangles {
                    let (ab, bc, ca) = ((a + b) * 0.5, (b + c) * 0.5, (c + a) * 0.5);
                    next.extend_from_slice(&[[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
                }
                std::mem::swap(&mut triangles, &mut next);
            }
            for &[a, b, c] in &triangles {
                let w = 0.5 * (b - a).perp_dot(c - a) / 3.0;
                for (x, y, z) in [(a, b, c), (b, c, a), (c, a, b)] {
                    points.push((4.0 * x + y + z) / 6.0);
                    weights.push(w);
                }
            }
        }
        Self { points, weights }
    }

    /// The number of points (the length of a particle's state).
    ///
    /// ```
    /// # use dem_contact::plate::PlateQuadrature;
    /// # use dem_geom::ConvexPolygon;
    /// assert_eq!(PlateQuadrature::new(&ConvexPolygon::regular(5, 1.0).unwrap()).len(), 15);
    /// ```
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Always `false`: a polygon has at least three triangles.
    ///
    /// ```
    /// # use dem_contact::plate::PlateQuadrature;
    /// # use dem_geom::ConvexPolygon;
    /// assert!(!PlateQuadrature::new(&ConvexPolygon::regular(3, 1.0).unwrap()).is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The points p_q in the body frame, about the centroid.
    ///
    /// ```
    /// # use dem_contact::plate::PlateQuadrature;
    /// # use dem_geom::{ConvexPolygon, glam::DVec2};
    /// let q = PlateQuadrature::new(&ConvexPolygon::regular(4, 1.0).unwrap());
    /// // The first lies on the bisector of the first triangle, a sixth of the way out.
    /// assert!((q.points()[0] - DVec2::new(1.0, 1.0) / 6.0).length() < 1e-15);
    /// ```
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }

    /// The weights w_q (areas), all positive.
    ///
    /// ```
    /// # use dem_contact::plate::PlateQuadrature;
    /// # use dem_geom::ConvexPolygon;
    /// let q = PlateQuadrature::new(&ConvexPolygon::regular(4, 1.0).unwrap());
    /// assert!(q.weights().iter().all(|w| *w > 0.0));
    /// ```
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// A state with every point spring relaxed: `len()` zero vectors. For a simulation
    /// keeping all particles in one array, `vec![DVec2::ZERO; Σ len]` does the same.
    ///
    /// ```
    /// # use dem_contact::plate::PlateQuadrature;
    /// # use dem_geom::{ConvexPolygon, glam::DVec2};
    /// let q = PlateQuadrature::new(&ConvexPolygon::regular(4, 1.0).unwrap());
    /// assert_eq!(q.zero_state(), vec![DVec2::ZERO; 12]);
    /// ```
    pub fn zero_state(&self) -> Vec<DVec2> {
        vec![DVec2::ZERO; self.points.len()]
    }

    /// Σ w_q = A, exactly up to rounding.
    ///
    /// ```
    /// # use dem_contact::plate::PlateQuadrature;
    /// # use dem_geom::ConvexPolygon;
    /// let q = PlateQuadrature::new(&ConvexPolygon::rectangle(3.0, 2.0).unwrap());
    /// assert!((q.area() - 6.0).abs() < 1e-14);
    /// ```
    pub fn area(&self) -> f64 {
        self.weights.iter().sum()
    }

    /// Σ w_q |p_q|² = J = ∫|r|² dA, exactly up to rounding: the plate's rotational stiffness
    /// is E_b·J.
    ///
    /// ```
    /// # use dem_contact::plate::PlateQuadrature;
    /// # use dem_geom::ConvexPolygon;
    /// let r = ConvexPolygon::rectangle(3.0, 2.0).unwrap();
    /// let q = PlateQuadrature::new(&r);
    /// assert!((q.polar_moment() - r.polar_moment()).abs() < 1e-14);
    /// ```
    pub fn polar_moment(&self) -> f64 {
        self.points
            .iter()
            .zip(&self.weights)
            .map(|(p, w)| w * p.length_squared())
            .sum()
    }

    /// Σ w_q |p_q| ≈ ∫|r| dA: the friction torque of a particle spinning about its centroid
    /// is μ_b·|σ_b| times this. Not exact (see the table in the [module docs](self)).
    ///
    /// ```
    /// # use dem_contact::plate::PlateQuadrature;
    /// # use dem_geom::ConvexPolygon;
    /// // ∫|r| dA over the square [−1, 1]² is (4/3)(√2 + ln(1 + √2)).
    /// let exact = 4.0 / 3.0 * (2f64.sqrt() + (1.0 + 2f64.sqrt()).ln());
    /// let q = PlateQuadrature::new(&ConvexPolygon::rectangle(2.0, 2.0).unwrap());
    /// assert!((q.radial_moment() / exact - 1.0).abs() < 0.01);
    /// ```
    pub fn radial_moment(&self) -> f64 {
        self.points
            .iter()
            .zip(&self.weights)
            .map(|(p, w)| w * p.length())
            .sum()
    }
}
