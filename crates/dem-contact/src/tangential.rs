//! Tangential contact laws (paper Section 3.2).

use serde::{Deserialize, Serialize};

use crate::params::validated_serde;

use crate::{ContactInput, InvalidValue, TangentialForce, TangentialLaw};

/// No tangential force at all.
///
/// ```
/// use dem_contact::{ContactInput, ContactPair, Frictionless, TangentialLaw};
/// # use dem_geom::{Overlap, glam::DVec2};
/// # let o = Overlap { normal: DVec2::X, ..Default::default() };
/// # let c = ContactInput { overlap: &o, relative_velocity: DVec2::Y, effective_mass: 1.0,
/// #   characteristic_length: 1.0, thickness: 1.0, dt: 1.0, pair: ContactPair::Particles(0, 1) };
/// assert_eq!(Frictionless.tangential_force(&c, 10.0, &mut ()).force, 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Frictionless;

impl TangentialLaw for Frictionless {
    type State = ();

    #[inline]
    fn tangential_force(&self, _: &ContactInput<'_>, _: f64, _: &mut ()) -> TangentialForce {
        TangentialForce::default()
    }
}

/// The viscous–Coulomb law of Tillemans & Herrmann (eq. 8):
/// `f_t = −sgn(v_t)·min(μ_t·f_n, M_eff·γ_t·|v_t|)`.
///
/// A regularised Coulomb friction without memory: the force vanishes with the sliding
/// velocity, so a loaded block on a slope creeps instead of sticking.
///
/// * `friction` μ_t ≥ 0; `damping` γ_t ≥ 0 (1/s).
///
/// ```
/// use dem_contact::{ContactInput, ContactPair, TangentialLaw, ViscousCoulomb};
/// # use dem_geom::{Overlap, glam::DVec2};
/// let law = ViscousCoulomb::new(0.5, 100.0).unwrap();
/// # let o = Overlap { normal: DVec2::X, ..Default::default() };
/// # let mk = |v: f64| ContactInput { overlap: &o, relative_velocity: DVec2::new(0.0, v),
/// #   effective_mass: 1.0, characteristic_length: 1.0, thickness: 1.0, dt: 1.0,
/// #   pair: ContactPair::Particles(0, 1) };
/// // Slow: viscous branch; fast: Coulomb branch.
/// assert!((law.tangential_force(&mk(0.01), 10.0, &mut ()).force + 1.0).abs() < 1e-12);
/// assert!((law.tangential_force(&mk(1.0), 10.0, &mut ()).force + 5.0).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "VcData", into = "VcData")]
pub struct ViscousCoulomb {
    friction: f64,
    damping: f64,
}

validated_serde!(ViscousCoulomb, VcData, friction, damping);

impl ViscousCoulomb {
    const NAME: &'static str = "ViscousCoulomb";

    /// The law with friction coefficient `friction` (μ_t) and damping rate `damping` (γ_t).
    ///
    /// ```
    /// # use dem_contact::ViscousCoulomb;
    /// assert_eq!(ViscousCoulomb::new(-0.1, 1.0).unwrap_err().name, "friction");
    /// ```
    pub fn new(friction: f64, damping: f64) -> Result<Self, InvalidValue> {
        Ok(Self {
            friction: InvalidValue::non_negative(Self::NAME, "friction", friction)?,
            damping: InvalidValue::non_negative(Self::NAME, "damping", damping)?,
        })
    }

    /// μ_t.
    ///
    /// ```
    /// # use dem_contact::ViscousCoulomb;
    /// assert_eq!(ViscousCoulomb::new(0.3, 1.0).unwrap().friction(), 0.3);
    /// ```
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// γ_t.
    ///
    /// ```
    /// # use dem_contact::ViscousCoulomb;
    /// assert_eq!(ViscousCoulomb::new(0.3, 1.0).unwrap().damping(), 1.0);
    /// ```
    pub fn damping(&self) -> f64 {
        self.damping
    }
}

impl TangentialLaw for ViscousCoulomb {
    type State = ();

    #[inline]
    fn tangential_force(&self, c: &ContactInput<'_>, normal: f64, _: &mut ()) -> TangentialForce {
        let v_t = c.tangential_velocity();
        let magnitude = (self.friction * normal).min(c.effective_mass * self.damping * v_t.abs());
        let force = if v_t > 0.0 {
            -magnitude
        } else if v_t < 0.0 {
            magnitude
        } else {
            0.0
        };
        TangentialForce {
            force,
            energy: 0.0,
            friction_power: -force * v_t,
        }
    }

    fn validate(&self) -> Result<(), InvalidValue> {
        Self::new(self.friction, self.damping).map(|_| ())
    }
}

/// The elasto-plastic Coulomb law (eq. 9), after Cundall & Strack: a tangential spring
/// `f_t = −t·E_t·u_t^el` with the yield condition `|f_t| ≤ μ_t·f_n`.
///
/// The history is the elastic tangential displacement u_t^el (m). Each step it grows by the
/// relative tangential displacement at the contact point, `v_t·Δt`; a trial force beyond the
/// Coulomb limit is returned to it (sliding) and the spring shortened to match. In 2-D the
/// tangent is fixed by the normal, so the scalar u_t^el stays in the current contact frame
/// as the contact rotates. It holds a block at rest on a slope below the friction angle.
///
/// * `stiffness` E_t (Pa in SI, the paper's N/cm²; force for thickness t: `t·E_t·u`);
/// * `friction` μ_t ≥ 0.
///
/// ```
/// use dem_contact::{ContactInput, ContactPair, CoulombSpring, TangentialLaw};
/// # use dem_geom::{Overlap, glam::DVec2};
/// let law = CoulombSpring::new(1000.0, 0.5).unwrap();
/// # let o = Overlap { normal: DVec2::X, ..Default::default() };
/// let c = ContactInput { overlap: &o, relative_velocity: DVec2::new(0.0, 1.0),
///     effective_mass: 1.0, characteristic_length: 1.0, thickness: 1.0, dt: 1e-3,
///     pair: ContactPair::Particles(0, 1) };
/// let mut u = 0.0;
/// // Sticking: the spring stretches by v_t·Δt.
/// assert!((law.tangential_force(&c, 10.0, &mut u).force + 1.0).abs() < 1e-12);
/// assert!((u - 1e-3).abs() < 1e-15);
/// // Sliding: capped at μ·f_n, the spring shortened to the cap.
/// for _ in 0..10 { law.tangential_force(&c, 10.0, &mut u); }
/// assert!((law.tangential_force(&c, 10.0, &mut u).force + 5.0).abs() < 1e-12);
/// assert!((u - 5e-3).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "CsData", into = "CsData")]
pub struct CoulombSpring {
    stiffness: f64,
    friction: f64,
}

validated_serde!(CoulombSpring, CsData, stiffness, friction);

impl CoulombSpring {
    const NAME: &'static str = "CoulombSpring";

    /// The law with spring stiffness `stiffness` (E_t > 0) and friction coefficient
    /// `friction` (μ_t ≥ 0).
    ///
    /// ```
    /// # use dem_contact::CoulombSpring;
    /// assert!(CoulombSpring::new(2.9e6, 0.29).is_ok());
    /// assert_eq!(CoulombSpring::new(2.9e6, -1.0).unwrap_err().name, "friction");
    /// ```
    pub fn new(stiffness: f64, friction: f64) -> Result<Self, InvalidValue> {
        Ok(Self {
            stiffness: InvalidValue::positive(Self::NAME, "stiffness", stiffness)?,
            friction: InvalidValue::non_negative(Self::NAME, "friction", friction)?,
        })
    }

    /// E_t.
    ///
    /// ```
    /// # use dem_contact::CoulombSpring;
    /// assert_eq!(CoulombSpring::new(5.0, 0.1).unwrap().stiffness(), 5.0);
    /// ```
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// μ_t.
    ///
    /// ```
    /// # use dem_contact::CoulombSpring;
    /// assert_eq!(CoulombSpring::new(5.0, 0.1).unwrap().friction(), 0.1);
    /// ```
    pub fn friction(&self) -> f64 {
        self.friction
    }
}

impl TangentialLaw for CoulombSpring {
    /// The elastic tangential displacement u_t^el.
    type State = f64;

    #[inline]
    fn tangential_force(&self, c: &ContactInput<'_>, normal: f64, u: &mut f64) -> TangentialForce {
        let k = c.thickness * self.stiffness;
        let trial = *u + c.tangential_velocity() * c.dt;
        let limit = self.friction * normal;
        let f_trial = -k * trial;
        let (force, friction_power) = if f_trial.abs() <= limit {
            *u = trial;
            (f_trial, 0.0)
        } else {
            let force = -limit * trial.signum();
            let kept = -force / k;
            let power = limit * (trial - kept).abs() / c.dt;
            *u = kept;
            (force, power)
        };
        TangentialForce {
            force,
            energy: 0.5 * k * *u * *u,
            friction_power,
        }
    }

    fn validate(&self) -> Result<(), InvalidValue> {
        Self::new(self.stiffness, self.friction).map(|_| ())
    }
}
