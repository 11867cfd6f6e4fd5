//! Numerical damping for quasi-static runs: Cundall's local non-viscous damping and global
//! viscous damping, [`NumericalDamping`].
//!
//! ## Overview
//! A quasi-static run (a specimen relaxed to equilibrium before it is loaded, a slow
//! compression) wants its kinetic energy gone without tuning the contact dashpots. Two
//! classical remedies act on each free particle, after every force of the step is summed:
//!
//! - **local non-viscous damping** (Cundall; YADE's `NewtonIntegrator.damping`): each
//!   component k of the force and torque receives `−α·|F_k|·sign(v_k)`, α in [0, 1). It
//!   takes a fraction α of the unbalanced force whenever the particle moves with it and
//!   adds it when the particle moves against it, independent of the mass, the stiffness and
//!   the frequency, and it vanishes at equilibrium (F = 0), so the state it relaxes to is
//!   the undamped one;
//! - **global viscous damping**: `−c·M·v` and `−c·Θ·ω`, c ≥ 0 (1/s in SI), a drag on the
//!   absolute velocity: a free particle slows as `v₀·e^{−c t}`. It also slows rigid-body
//!   motions a real specimen would make (a falling pack falls slower), so it suits
//!   relaxation more than dynamics.
//!
//! Default: none, at no cost (no per-particle storage, one test per step).
//!
//! ## Which velocity it reads, and the ledger
//! The force pass runs between the integrator's two phases, so the damping reads the
//! velocity the integrator predicted for the end of the step — the same velocity the
//! contact dashpots see: [`GearPc5`](crate::integrate::GearPc5)'s quintic prediction of
//! v(t + Δt), [`VelocityVerlet`](crate::integrate::VelocityVerlet)'s half-step velocity
//! v + ½aΔt, [`GearPc5Damped`](crate::integrate::GearPc5Damped)'s Euler velocity v + aΔt.
//! For global damping with velocity Verlet this gives exactly `u' = (1 − cΔt)·u` between
//! half-step velocities, first order in cΔt against `e^{−cΔt}`.
//!
//! The damping force of the step is part of the particle's total force
//! ([`SimulationView::force`](crate::SimulationView::force) includes it). Its dissipation is
//! booked in the [`EnergyLedger`](crate::EnergyLedger) as
//! [`numerical_damping`](crate::EnergyLedger::numerical_damping), part of
//! [`dissipated`](crate::EnergyLedger::dissipated): the power `−F_d·v` taken, like the
//! dashpots', at the end-of-step velocity (the force of the step times the velocity after
//! the correction) and integrated with the trapezoid rule, so that it agrees with the
//! kinetic energy the integrator takes out to the integrator's order. Because the force was
//! set by the predicted velocity, a step in which a velocity component changes sign may book
//! a small negative rate for local damping; summed over the run it is the energy taken out.
//!
//! The step estimate ([`Simulation::stable_dt`](crate::Simulation::stable_dt)) does not
//! include numerical damping. Global damping adds the rate c to every mode (velocity Verlet
//! needs cΔt ≤ 2 on its own; keep cΔt ≪ 1 for accuracy); local damping scales a decelerating
//! force by up to 1 + α, so a step chosen close to the limit may need a margin of √(1 + α).
//!
//! ```
//! use dem_core::prelude::*;
//! let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
//! let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1000.0)
//!     .with_velocity(DVec2::new(1.0, 0.0), 0.0);
//! let mut sim = Simulation::builder(law).particle(p)
//!     .damping(NumericalDamping::viscous(10.0).unwrap())
//!     .dt(1e-5).build().unwrap();
//! let start = sim.energy().kinetic;
//! sim.run(10_000, &mut ()).unwrap(); // 0.1 s: v = e^{−c t} = e^{−1}
//! assert!((sim.velocity(0).x - (-1.0f64).exp()).abs() < 1e-6);
//! // What the particle lost is booked as numerical damping.
//! let e = sim.energy();
//! assert!((e.kinetic + e.numerical_damping - start).abs() < 1e-6 * start);
//! ```

use dem_cohesion::CohesionModel;
use dem_contact::ContactLaw;
use dem_geom::{InvalidValue, glam::DVec3};
use dem_integrate::{Dof, Integrator};
use serde::{Deserialize, Serialize};

use crate::bodies::Bodies;
use crate::particle::{PRESCRIBED_ALL, free_part};
use crate::{DemError, Simulation};

/// The owner named in the errors of the damping's parameters.
const OWNER: &str = "NumericalDamping";

/// Numerical damping of the free particles' motion (see the [module docs](self)): none,
/// Cundall's local non-viscous damping, or global viscous damping.
///
/// ```
/// use dem_core::prelude::*;
/// assert_eq!(NumericalDamping::default(), NumericalDamping::None);
/// assert_eq!(NumericalDamping::local(0.7).unwrap(), NumericalDamping::Local { alpha: 0.7 });
/// let e = NumericalDamping::local(1.0).unwrap_err();
/// assert_eq!((e.name, e.value), ("alpha", 1.0));
/// assert_eq!(NumericalDamping::viscous(-1.0).unwrap_err().name, "rate");
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum NumericalDamping {
    /// No numerical damping.
    #[default]
    None,
    /// Cundall's local non-viscous damping: `−α·|F_k|·sign(v_k)` on each component k of
    /// the force and torque.
    Local {
        /// The fraction α of the unbalanced force, in [0, 1) (YADE's default is 0.2).
        alpha: f64,
    },
    /// Global viscous damping: `−c·M·v` on the force, `−c·Θ·ω` on the torque.
    Viscous {
        /// The damping rate c (1/s in SI), ≥ 0: a free particle slows as `e^{−c t}`.
        rate: f64,
    },
}

impl NumericalDamping {
    /// Local non-viscous damping with fraction `alpha` in [0, 1).
    ///
    /// ```
    /// # use dem_core::NumericalDamping;
    /// assert!(NumericalDamping::local(0.0).is_ok());
    /// assert!(NumericalDamping::local(-0.1).is_err());
    /// assert!(NumericalDamping::local(f64::NAN).is_err());
    /// ```
    pub fn local(alpha: f64) -> Result<Self, InvalidValue> {
        let model = Self::Local { alpha };
        model.validate()?;
        Ok(model)
    }

    /// Global viscous damping with rate `rate` (1/s in SI), ≥ 0.
    ///
    /// ```
    /// # use dem_core::NumericalDamping;
    /// assert_eq!(NumericalDamping::viscous(5.0).unwrap(), NumericalDamping::Viscous { rate: 5.0 });
    /// assert!(NumericalDamping::viscous(f64::INFINITY).is_err());
    /// ```
    pub fn viscous(rate: f64) -> Result<Self, InvalidValue> {
        let model = Self::Viscous { rate };
        model.validate()?;
        Ok(model)
    }

    /// Checks the parameter: α in [0, 1), c ≥ 0 and finite.
    ///
    /// ```
    /// # use dem_core::NumericalDamping;
    /// assert!(NumericalDamping::Local { alpha: 1.5 }.validate().is_err());
    /// assert!(NumericalDamping::None.validate().is_ok());
    /// ```
    pub fn validate(&self) -> Result<(), InvalidValue> {
        match *self {
            Self::None => Ok(()),
            Self::Local { alpha } => {
                let ok = (0.0..1.0).contains(&alpha);
                InvalidValue::require(OWNER, "alpha", alpha, ok, "must be in [0, 1)").map(drop)
            }
            Self::Viscous { rate } => InvalidValue::non_negative(OWNER, "rate", rate).map(drop),
        }
    }

    /// The damping force and torque on a particle of mass `mass` and moment of inertia
    /// `inertia` whose summed force and torque are `f` and velocity `v` (all components).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let local = NumericalDamping::Local { alpha: 0.5 };
    /// let d = local.force(DVec3::new(2.0, -2.0, 4.0), DVec3::new(1.0, 1.0, 0.0), 1.0, 1.0);
    /// assert_eq!(d, DVec3::new(-1.0, -1.0, 0.0)); // no rotation: no torque
    /// let viscous = NumericalDamping::Viscous { rate: 3.0 };
    /// assert_eq!(viscous.force(DVec3::ZERO, DVec3::new(1.0, 0.0, 2.0), 2.0, 0.5),
    ///            DVec3::new(-6.0, 0.0, -3.0));
    /// ```
    #[inline]
    pub fn force(&self, f: DVec3, v: DVec3, mass: f64, inertia: f64) -> DVec3 {
        match *self {
            Self::None => DVec3::ZERO,
            Self::Local { alpha } => -alpha * f.abs() * sign(v),
            Self::Viscous { rate } => -rate * v * DVec3::new(mass, mass, inertia),
        }
    }
}

/// The sign of each component, 0 for ±0 (`f64::signum` gives ±1 there).
#[inline]
fn sign(v: DVec3) -> DVec3 {
    let s = |x: f64| {
        if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    DVec3::new(s(v.x), s(v.y), s(v.z))
}

/// The damping of a simulation: the model and the force it applied to each particle at the
/// last force pass (empty when the model is [`NumericalDamping::None`]), which the ledger
/// books at the end-of-step velocities.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct Damping {
    pub model: NumericalDamping,
    forces: Vec<DVec3>,
}

impl Damping {
    /// `model` for `n` particles.
    pub fn new(model: NumericalDamping, n: usize) -> Self {
        let forces = match model {
            NumericalDamping::None => Vec::new(),
            _ => vec![DVec3::ZERO; n],
        };
        Self { model, forces }
    }

    /// Adds the damping to the summed forces of the free components, reading the velocities
    /// at the force pass.
    pub fn apply(&mut self, bodies: &Bodies, dofs: &[Dof], forces: &mut [DVec3]) {
        if self.model == NumericalDamping::None {
            return;
        }
        for (i, (f, d)) in forces.iter_mut().zip(&mut self.forces).enumerate() {
            let mask = bodies.prescribed[i];
            *d = if mask == PRESCRIBED_ALL {
                DVec3::ZERO
            } else {
                let v = dofs[i].v;
                let full = self.model.force(*f, v, bodies.mass[i], bodies.inertia[i]);
                free_part(full, mask)
            };
            *f += *d;
        }
    }

    /// The rate of dissipation `−Σ F_d·v` of the last force pass's damping at the
    /// velocities of `dofs`.
    pub fn dissipation_rate(&self, dofs: &[Dof]) -> f64 {
        -self
            .forces
            .iter()
            .zip(dofs)
            .map(|(f, d)| f.dot(d.v))
            .sum::<f64>()
    }

    /// Checks loaded damping against `n` particles: the parameter in range, one finite
    /// force per particle (none when off).
    pub fn check_loaded(&self, n: usize) -> Result<(), DemError> {
        self.model.validate()?;
        let expected = if self.model == NumericalDamping::None {
            0
        } else {
            n
        };
        crate::checkpoint::length("damping forces", self.forces.len(), expected)?;
        crate::checkpoint::finite(
            "damping forces",
            self.forces.iter().flat_map(|f| f.to_array()),
        )?;
        Ok(())
    }
}

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// The numerical damping ([`NumericalDamping::None`] unless chosen).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p).dt(1e-6).build().unwrap();
    /// assert_eq!(sim.damping(), NumericalDamping::None);
    /// ```
    pub fn damping(&self) -> NumericalDamping {
        self.damping.model
    }

    /// Changes the numerical damping from the next step on (e.g. off once a specimen is
    /// relaxed). What it has dissipated stays in the ledger. An error names the bad
    /// parameter; nothing is changed then.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p)
    ///     .damping(NumericalDamping::Local { alpha: 0.7 }).dt(1e-6).build().unwrap();
    /// sim.set_damping(NumericalDamping::None).unwrap();
    /// assert_eq!(sim.damping(), NumericalDamping::None);
    /// assert!(sim.set_damping(NumericalDamping::Local { alpha: 2.0 }).is_err());
    /// ```
    pub fn set_damping(&mut self, model: NumericalDamping) -> Result<(), DemError> {
        model.validate()?;
        let n = self.dofs.len();
        if (self.damping.model == NumericalDamping::None) != (model == NumericalDamping::None) {
            self.damping = Damping::new(model, n);
        } else {
            self.damping.model = model;
        }
        Ok(())
    }
}
