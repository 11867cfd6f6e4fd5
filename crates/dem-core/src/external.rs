//! External forces and torques on particles: [`ExternalLoad`] and its time
//! [`Programme`].
//!
//! ## Overview
//! An [`ExternalLoad`] pushes each particle of a list with a force `F·f(t)` (N in SI) and a
//! torque `T·f(t)` (N·m in SI), where `f(t)` is the load's [`Programme`]: constant, or a
//! piecewise-linear table of (time, factor) pairs held constant past its ends. Loads are
//! given to the builder ([`SimulationBuilder::load`](crate::SimulationBuilder::load)) and
//! changed on a built simulation ([`Simulation::set_loads`], [`Simulation::add_load`]).
//!
//! ## How it fits
//! The force pass evaluates each programme once per step, at the time the step ends
//! (`t + Δt`, the time the predicted positions stand for; `t = 0` at build), and adds the
//! loads to the per-particle sums after the interactions, in the order of the loads and of
//! their particles: the same bits on any number of threads, no allocation. A prescribed
//! component receives nothing (the constraint would take it), so a load on a fixed particle
//! does nothing and one on a particle prescribed in y alone pushes it in x and rotation.
//!
//! Their work is booked in the [`EnergyLedger`](crate::EnergyLedger) as
//! [`load_work`](crate::EnergyLedger::load_work), part of the external work: the power
//! `F·f(t)·v + T·f(t)·ω` at the end of each step, integrated with the trapezoid rule like
//! the drivers' (exact for a constant load on a free particle, second order otherwise). A
//! load changed between steps acts from the next force pass on; the trapezoid of that step
//! starts from the old load's power, as the integrator's first phase still moves with the
//! old acceleration.
//!
//! ## Why a table and not a closure
//! A programme is plain data so that a [`Simulation`] stays `Clone` and `Debug`, a
//! [`Checkpoint`](crate::Checkpoint) holds it and a resumed run applies the same load bit
//! for bit; a closure would give up all three. A table with enough points follows any
//! smooth history; a load that depends on the state (a servo) belongs in an observer that
//! calls [`Simulation::set_loads`] between steps.
//!
//! ## Basic usage
//! ```
//! use dem_core::prelude::*;
//! let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
//! let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap(); // 0.1 kg at 1000 kg/m³
//! // 1 N along x, ramped up over the first millisecond.
//! let ramp = Programme::table(&[(0.0, 0.0), (1e-3, 1.0)]).unwrap();
//! let mut sim = Simulation::builder(law)
//!     .particle(Particle::new(sq, Pose::default(), 1000.0))
//!     .load(ExternalLoad::new(vec![0], DVec2::X, 0.0).with_programme(ramp))
//!     .integrator(VelocityVerlet)
//!     .dt(1e-5)
//!     .build()
//!     .unwrap();
//! sim.run(200, &mut ()).unwrap();
//! // v = (F/m)·∫f dt = 10 m/s² · (0.5 ms + 1 ms) = 0.015 m/s.
//! assert!((sim.velocity(0).x - 0.015).abs() < 1e-12);
//! // The work booked (trapezoid rule) is the kinetic energy to O(Δt²).
//! let e = sim.energy();
//! assert!((e.load_work - e.kinetic).abs() < 1e-4 * e.kinetic);
//! ```

use dem_cohesion::CohesionModel;
use dem_contact::ContactLaw;
use dem_geom::{
    InvalidValue,
    glam::{DVec2, DVec3},
};
use dem_integrate::{Dof, Integrator};
use serde::{Deserialize, Serialize};

use crate::particle::free_part;
use crate::{DemError, Simulation};

/// The owner named in the errors of a programme.
const PROGRAMME: &str = "Programme";
/// The owner named in the errors of a load.
const LOAD: &str = "ExternalLoad";

/// A factor that changes in time: constant 1, or piecewise linear through a table of
/// `(t, f)` pairs (t in s), held at the first factor before the first time and at the last
/// after the last.
///
/// Plain, checked data (times finite and strictly increasing, factors finite); its serde
/// form goes through the same check. See the [module docs](self) for why it is not a
/// closure.
///
/// ```
/// use dem_core::Programme;
/// // Ramp to 1 over 0.1 s, hold until 0.3 s, unload by 0.4 s.
/// let p = Programme::table(&[(0.0, 0.0), (0.1, 1.0), (0.3, 1.0), (0.4, 0.0)]).unwrap();
/// assert_eq!(p.factor(0.05), 0.5);
/// assert_eq!(p.factor(0.2), 1.0);
/// assert_eq!(p.factor(9.0), 0.0);
/// assert_eq!(Programme::constant().factor(-3.0), 1.0);
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ProgrammeData", into = "ProgrammeData")]
pub struct Programme {
    /// `(t, f)` with strictly increasing t; empty for the constant 1.
    points: Vec<(f64, f64)>,
}

/// The serde form of a [`Programme`], read through [`Programme::table`].
#[derive(Serialize, Deserialize)]
struct ProgrammeData {
    points: Vec<(f64, f64)>,
}

impl TryFrom<ProgrammeData> for Programme {
    type Error = InvalidValue;
    fn try_from(d: ProgrammeData) -> Result<Self, InvalidValue> {
        if d.points.is_empty() {
            Ok(Self::constant())
        } else {
            Self::table(&d.points)
        }
    }
}

impl From<Programme> for ProgrammeData {
    fn from(p: Programme) -> Self {
        Self { points: p.points }
    }
}

impl Programme {
    /// The constant factor 1 (the default).
    ///
    /// ```
    /// # use dem_core::Programme;
    /// assert_eq!(Programme::constant().factor(1e9), 1.0);
    /// assert_eq!(Programme::constant(), Programme::default());
    /// ```
    pub fn constant() -> Self {
        Self { points: Vec::new() }
    }

    /// The piecewise-linear factor through `points` `(t [s], factor)`, held constant before
    /// the first time and after the last.
    ///
    /// Errors name the bad time (`time`: not finite, or not after the one before it), the
    /// bad factor (`factor`: not finite), or an empty table (`points`).
    ///
    /// ```
    /// # use dem_core::Programme;
    /// assert_eq!(Programme::table(&[(1.0, 2.0)]).unwrap().factor(0.0), 2.0);
    /// let e = Programme::table(&[(0.0, 0.0), (0.0, 1.0)]).unwrap_err();
    /// assert_eq!((e.name, e.value), ("time", 0.0));
    /// let e = Programme::table(&[(0.0, f64::NAN)]).unwrap_err();
    /// assert_eq!(e.name, "factor");
    /// assert_eq!(Programme::table(&[]).unwrap_err().name, "points");
    /// ```
    pub fn table(points: &[(f64, f64)]) -> Result<Self, InvalidValue> {
        if points.is_empty() {
            let reason = "a table needs at least one (time, factor) pair";
            return Err(InvalidValue::new(PROGRAMME, "points", 0.0, reason));
        }
        let mut last = f64::NEG_INFINITY;
        for &(t, f) in points {
            let reason = "must be finite and later than the time before it";
            InvalidValue::require(PROGRAMME, "time", t, t > last, reason)?;
            InvalidValue::finite(PROGRAMME, "factor", f)?;
            last = t;
        }
        Ok(Self {
            points: points.to_vec(),
        })
    }

    /// The linear ramp from 0 at `start` to 1 at `end` (s in SI, `start < end`), then held.
    ///
    /// ```
    /// # use dem_core::Programme;
    /// let r = Programme::ramp(0.0, 2.0).unwrap();
    /// assert_eq!((r.factor(-1.0), r.factor(0.5), r.factor(3.0)), (0.0, 0.25, 1.0));
    /// assert!(Programme::ramp(1.0, 1.0).is_err());
    /// ```
    pub fn ramp(start: f64, end: f64) -> Result<Self, InvalidValue> {
        Self::table(&[(start, 0.0), (end, 1.0)])
    }

    /// The table's `(t, factor)` pairs; empty for the constant 1.
    ///
    /// ```
    /// # use dem_core::Programme;
    /// assert!(Programme::constant().points().is_empty());
    /// assert_eq!(Programme::ramp(0.0, 1.0).unwrap().points(), &[(0.0, 0.0), (1.0, 1.0)]);
    /// ```
    pub fn points(&self) -> &[(f64, f64)] {
        &self.points
    }

    /// The factor at time `t` (s in SI).
    ///
    /// ```
    /// # use dem_core::Programme;
    /// let p = Programme::table(&[(0.0, 1.0), (1.0, 3.0)]).unwrap();
    /// assert_eq!(p.factor(0.25), 1.5);
    /// ```
    pub fn factor(&self, t: f64) -> f64 {
        let p = &self.points;
        let Some(&(t_first, f_first)) = p.first() else {
            return 1.0;
        };
        if t <= t_first {
            return f_first;
        }
        // The first point later than t; 0 is excluded by the test above.
        let k = p.partition_point(|&(tk, _)| tk <= t);
        if k == p.len() {
            return p[k - 1].1;
        }
        let ((t0, f0), (t1, f1)) = (p[k - 1], p[k]);
        f0 + (f1 - f0) * ((t - t0) / (t1 - t0))
    }
}

/// A force (N in SI) and a torque (N·m in SI) on each of a list of particles, scaled in
/// time by a [`Programme`]: each particle receives `force·f(t)` at its centre of mass and
/// `torque·f(t)` (counter-clockwise positive), not a share of it. Prescribed components
/// receive nothing. See the [module docs](self).
///
/// ```
/// use dem_core::prelude::*;
/// // 2 N down on particles 0 and 3, forever.
/// let load = ExternalLoad::new(vec![0, 3], DVec2::new(0.0, -2.0), 0.0);
/// assert_eq!(load.programme, Programme::constant());
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExternalLoad {
    /// The loaded particles (indices in the order they were added), e.g. a group of
    /// [`dem_mesh::Specimen::groups`].
    pub particles: Vec<u32>,
    /// The force on each of them at factor 1 (N in SI).
    pub force: DVec2,
    /// The torque on each of them at factor 1 (N·m in SI).
    pub torque: f64,
    /// How the load changes in time.
    pub programme: Programme,
}

impl ExternalLoad {
    /// A constant load: `force` and `torque` on each of `particles`.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let top = [4u32, 5, 6];
    /// let load = ExternalLoad::new(top.to_vec(), DVec2::ZERO, 1e-3);
    /// assert_eq!(load.particles.len(), 3);
    /// ```
    pub fn new(particles: Vec<u32>, force: DVec2, torque: f64) -> Self {
        Self {
            particles,
            force,
            torque,
            programme: Programme::constant(),
        }
    }

    /// The same load with the programme `programme`.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let load = ExternalLoad::new(vec![0], DVec2::X, 0.0)
    ///     .with_programme(Programme::ramp(0.0, 0.1).unwrap());
    /// assert_eq!(load.programme.factor(0.05), 0.5);
    /// ```
    pub fn with_programme(mut self, programme: Programme) -> Self {
        self.programme = programme;
        self
    }

    /// The force and torque at time `t` (the programme's factor applied).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let load = ExternalLoad::new(vec![0], DVec2::X, 2.0)
    ///     .with_programme(Programme::ramp(0.0, 1.0).unwrap());
    /// assert_eq!(load.at(0.5), DVec3::new(0.5, 0.0, 1.0));
    /// ```
    pub fn at(&self, t: f64) -> DVec3 {
        self.force.extend(self.torque) * self.programme.factor(t)
    }

    /// Checks the load against a scene of `n` particles: force and torque finite, every
    /// particle index below `n`.
    fn validate(&self, n: usize) -> Result<(), InvalidValue> {
        InvalidValue::finite_vector(LOAD, "force", self.force)?;
        InvalidValue::finite(LOAD, "torque", self.torque)?;
        if let Some(&i) = self.particles.iter().find(|&&i| i as usize >= n) {
            return Err(InvalidValue::new(
                LOAD,
                "particle index",
                f64::from(i),
                "no such particle",
            ));
        }
        Ok(())
    }
}

/// Checks loads against a scene of `n` particles; the error names the load.
pub(crate) fn validate_loads(loads: &[ExternalLoad], n: usize) -> Result<(), DemError> {
    for (index, load) in loads.iter().enumerate() {
        load.validate(n)
            .map_err(|source| DemError::InvalidLoad { index, source })?;
    }
    Ok(())
}

/// Adds the loads at time `t` to the per-particle sums `forces`, in the order of the loads
/// and of their particles, free components only.
pub(crate) fn add_loads(loads: &[ExternalLoad], t: f64, prescribed: &[u8], forces: &mut [DVec3]) {
    for load in loads {
        let f = load.at(t);
        for &i in &load.particles {
            let i = i as usize;
            forces[i] += free_part(f, prescribed[i]);
        }
    }
}

/// The power of the loads at time `t` on the velocities of `dofs` (free components only).
pub(crate) fn load_power(loads: &[ExternalLoad], t: f64, prescribed: &[u8], dofs: &[Dof]) -> f64 {
    let mut power = 0.0;
    for load in loads {
        let f = load.at(t);
        for &i in &load.particles {
            let i = i as usize;
            power += free_part(f, prescribed[i]).dot(dofs[i].v);
        }
    }
    power
}

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// The external loads, in the order they were added.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let sim = Simulation::builder(law).particle(p)
    ///     .load(ExternalLoad::new(vec![0], DVec2::X, 0.0)).dt(1e-6).build().unwrap();
    /// assert_eq!(sim.loads()[0].force, DVec2::X);
    /// ```
    pub fn loads(&self) -> &[ExternalLoad] {
        &self.loads
    }

    /// Replaces the external loads from the next step on (an empty list removes them all).
    /// The energy ledger is left as it is: the new loads' work is booked from the next step.
    /// Errors name the load and its bad value; nothing is changed then.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).dt(1e-6).build().unwrap();
    /// sim.set_loads(vec![ExternalLoad::new(vec![0], DVec2::Y, 0.0)]).unwrap();
    /// let err = sim.set_loads(vec![ExternalLoad::new(vec![1], DVec2::Y, 0.0)]).unwrap_err();
    /// assert!(matches!(err, DemError::InvalidLoad { index: 0, .. }));
    /// assert_eq!(sim.loads().len(), 1);
    /// ```
    pub fn set_loads(&mut self, loads: Vec<ExternalLoad>) -> Result<(), DemError> {
        validate_loads(&loads, self.dofs.len())?;
        self.loads = loads;
        Ok(())
    }

    /// Adds an external load from the next step on and returns its index in
    /// [`loads`](Self::loads). An error names the bad value; nothing is changed then.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// # let p = Particle::new(ConvexPolygon::regular(5, 0.01).unwrap(), Pose::default(), 1000.0);
    /// let mut sim = Simulation::builder(law).particle(p).dt(1e-6).build().unwrap();
    /// assert_eq!(sim.add_load(ExternalLoad::new(vec![0], DVec2::ZERO, 1e-3)).unwrap(), 0);
    /// let bad = ExternalLoad::new(vec![0], DVec2::new(f64::NAN, 0.0), 0.0);
    /// assert!(matches!(sim.add_load(bad), Err(DemError::InvalidLoad { index: 1, .. })));
    /// ```
    pub fn add_load(&mut self, load: ExternalLoad) -> Result<usize, DemError> {
        let index = self.loads.len();
        load.validate(self.dofs.len())
            .map_err(|source| DemError::InvalidLoad { index, source })?;
        self.loads.push(load);
        Ok(index)
    }
}
