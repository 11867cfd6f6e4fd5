//! The run guard: a run stops with an error as soon as its state is no longer physical.
//!
//! A time step beyond the stable limit does not always end in NaN. A mode that runs away
//! can be capped by the no-pull clamp of the contact laws and go on at a bounded but
//! absurd amplitude; a particle can be shot through a wall and fall forever. Checking for
//! non-finite values (which [`Simulation::step`](crate::Simulation::step) always does)
//! catches none of this. The [`RunGuard`] checks four signs of a state that cannot be
//! trusted, each against a tolerance relative to the scene itself (never an absolute
//! number in one unit system):
//!
//! | reason | measured as | default limit |
//! | --- | --- | --- |
//! | energy without a source | residual of the [`EnergyLedger`] balance, over the energy that has passed through the system | 0.5 |
//! | deep overlap | overlap area A₀, over the area of the smaller particle (the particle's own for a wall) | 0.2 |
//! | step too long | distance a vertex moves in one step, (‖v‖ + ‖ω‖·r)·Δt, over the particle's bounding radius r | 0.1 |
//! | leaving the domain | centre outside the domain box: the box around the initial particles and walls, grown by ten times its larger side on each side | — |
//!
//! **Leaving.** By default a particle that leaves the domain stops the run
//! ([`Leaving::Stop`]); with [`RunGuard::with_leaving`]`(`[`Leaving::Remove`]`)` it is
//! removed instead, at the end of the step in which its centre left, and the run goes on
//! (see the [`removal`](crate::removal) module: the record it leaves, what the ledger
//! books). Removed particles, whether they left or the user removed them
//! ([`Simulation::remove_particles`](crate::Simulation::remove_particles)), are skipped by
//! every check. With the guard off there is no domain: nothing is removed.
//!
//! **Energy.** The ledger's balance `kinetic + elastic + dissipated − external work` is
//! constant when every law accounts for its energy, up to the integrator's error; its
//! growth since the start, the residual, is energy that came from nowhere. It is compared
//! with the largest energy that has passed through the system so far,
//! `kinetic + |elastic| + dissipated + |gravity work| + |driver work|` at its maximum over
//! the run: a run that blows up makes the residual the whole of it (the ratio tends to
//! one), while the integrator's error at a stable step stays a small fraction of it (a
//! pressed pack of hexagons without damping, the hardest case measured, reaches 0.25 at
//! half the stable step). The default 0.5 sits between. Laws without a potential
//! (Tillemans–Herrmann, [`ContactLaw::has_potential`](crate::contact::ContactLaw::has_potential)
//! `false`) store elastic energy the ledger does not see, and give it back when the
//! contacts open: for them the energy check is off, and the other three checks stand
//! alone. Below the energy of
//! every particle moving a millionth of its bounding radius per step, Σ ½M(10⁻⁶r/Δt)²,
//! nothing is judged: a scene at rest has a balance of round-off only.
//!
//! **Cost.** The checks read what the step has computed anyway: one pass over the
//! particles and one over the touching pairs, against a step that computes every contact;
//! `cargo run --release --example optional_parts` measures it against the bare step
//! (figures in `docs/performance.md`).
//!
//! The guard is on by default.
//! [`SimulationBuilder::guard`](crate::SimulationBuilder::guard) sets its limits,
//! [`SimulationBuilder::unguarded`](crate::SimulationBuilder::unguarded) turns it off. The
//! overlap check also runs when the simulation is built, so a scene that starts with deep
//! overlaps (two particles in the same place, a particle deep inside a wall) is refused
//! at build unless the guard allows it.
//!
//! ```
//! use dem_core::prelude::*;
//! use dem_core::{GuardTrip, TripReason};
//! let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
//! let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
//! // Two squares in the same place.
//! let twins = Simulation::builder(law)
//!     .particle(Particle::new(sq.clone(), Pose::default(), 1000.0))
//!     .particle(Particle::new(sq, Pose::from_position(DVec2::new(0.001, 0.0)), 1000.0))
//!     .integrator(VelocityVerlet)
//!     .dt(1e-6);
//! let err = twins.clone().build().unwrap_err();
//! let DemError::Guard(trip) = err else { panic!("{err}") };
//! assert!(matches!(trip.reason, TripReason::DeepOverlap { pair: [0, 1], wall: false, .. }));
//! // A scene that starts overlapped on purpose says so.
//! let guard = RunGuard::default().with_overlap_limit(1.0).unwrap();
//! assert!(twins.guard(guard).build().is_ok());
//! ```

use dem_geom::{
    InvalidValue, Wall,
    glam::{DVec2, DVec3},
};
use dem_integrate::Dof;
use serde::{Deserialize, Serialize};

use crate::contacts::PairResult;
use crate::particle::PRESCRIBED_ALL;
use crate::{EnergyLedger, Leaving};

/// The owner named in the guard's [`InvalidValue`]s.
const OWNER: &str = "RunGuard";

/// The region a particle's centre must stay in.
///
/// ```
/// use dem_core::{Domain, RunGuard, geom::glam::DVec2};
/// let boxed = Domain::Box { min: DVec2::splat(-1.0), max: DVec2::splat(1.0) };
/// assert!(RunGuard::default().with_domain(boxed).is_ok());
/// let inverted = Domain::Box { min: DVec2::splat(1.0), max: DVec2::splat(-1.0) };
/// assert!(RunGuard::default().with_domain(inverted).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Domain {
    /// The bounding box of the initial particles and of the walls' defining points, grown
    /// on every side by `margin` times its larger side (the default: `margin` = 10).
    Around {
        /// Growth of the box on each side, relative to its larger side (≥ 0).
        margin: f64,
    },
    /// A fixed box (m in SI).
    Box {
        /// Lower left corner.
        min: DVec2,
        /// Upper right corner.
        max: DVec2,
    },
    /// No bound: for scenes where particles leave on purpose (a projectile, an open
    /// outflow).
    Unbounded,
}

impl Domain {
    fn validate(&self) -> Result<(), InvalidValue> {
        match *self {
            Domain::Around { margin } => {
                InvalidValue::finite(OWNER, "domain margin", margin)?;
                if margin < 0.0 {
                    return Err(InvalidValue::new(
                        OWNER,
                        "domain margin",
                        margin,
                        "must not be negative",
                    ));
                }
            }
            Domain::Box { min, max } => {
                InvalidValue::finite_vector(OWNER, "domain min", min)?;
                InvalidValue::finite_vector(OWNER, "domain max", max)?;
                for (name, lo, hi) in [
                    ("domain max.x", min.x, max.x),
                    ("domain max.y", min.y, max.y),
                ] {
                    if hi <= lo {
                        return Err(InvalidValue::new(
                            OWNER,
                            name,
                            hi,
                            "must exceed the minimum",
                        ));
                    }
                }
            }
            Domain::Unbounded => {}
        }
        Ok(())
    }

    /// The box `[min, max]` for a scene whose initial content spans `bounds`.
    fn resolve(&self, bounds: (DVec2, DVec2)) -> Option<(DVec2, DVec2)> {
        match *self {
            Domain::Around { margin } => {
                let (lo, hi) = bounds;
                let grow = DVec2::splat(margin * (hi - lo).max_element());
                Some((lo - grow, hi + grow))
            }
            Domain::Box { min, max } => Some((min, max)),
            Domain::Unbounded => None,
        }
    }
}

/// The limits of the run guard (see the [module docs](self) for what each measures and
/// why the defaults are what they are). Every limit is relative to the scene.
///
/// ```
/// use dem_core::RunGuard;
/// let strict = RunGuard::default()
///     .with_energy_tolerance(0.1).unwrap()
///     .with_step_motion_limit(0.02).unwrap();
/// assert_eq!(strict.energy_tolerance(), 0.1);
/// let err = RunGuard::default().with_overlap_limit(-1.0).unwrap_err();
/// assert_eq!(err.name, "overlap limit");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RunGuardData", into = "RunGuardData")]
pub struct RunGuard {
    energy_tolerance: f64,
    overlap_limit: f64,
    step_motion_limit: f64,
    domain: Domain,
    leaving: Leaving,
}

impl Default for RunGuard {
    fn default() -> Self {
        Self {
            energy_tolerance: 0.5,
            overlap_limit: 0.2,
            step_motion_limit: 0.1,
            domain: Domain::Around { margin: 10.0 },
            leaving: Leaving::Stop,
        }
    }
}

impl RunGuard {
    /// Sets the largest energy gain without a source, relative to the energy that has
    /// passed through the system (positive; `f64::INFINITY` turns the check off).
    ///
    /// ```
    /// # use dem_core::RunGuard;
    /// assert!(RunGuard::default().with_energy_tolerance(f64::INFINITY).is_ok());
    /// assert!(RunGuard::default().with_energy_tolerance(0.0).is_err());
    /// ```
    pub fn with_energy_tolerance(mut self, tolerance: f64) -> Result<Self, InvalidValue> {
        self.energy_tolerance = positive_or_infinite("energy tolerance", tolerance)?;
        Ok(self)
    }

    /// Sets the largest overlap area relative to the smaller particle's area (positive;
    /// `f64::INFINITY` turns the check off).
    ///
    /// ```
    /// # use dem_core::RunGuard;
    /// assert_eq!(RunGuard::default().with_overlap_limit(0.5).unwrap().overlap_limit(), 0.5);
    /// ```
    pub fn with_overlap_limit(mut self, limit: f64) -> Result<Self, InvalidValue> {
        self.overlap_limit = positive_or_infinite("overlap limit", limit)?;
        Ok(self)
    }

    /// Sets the longest distance a vertex may move in one step, relative to the particle's
    /// bounding radius (positive; `f64::INFINITY` turns the check off).
    ///
    /// ```
    /// # use dem_core::RunGuard;
    /// assert!(RunGuard::default().with_step_motion_limit(f64::NAN).is_err());
    /// ```
    pub fn with_step_motion_limit(mut self, limit: f64) -> Result<Self, InvalidValue> {
        self.step_motion_limit = positive_or_infinite("step motion limit", limit)?;
        Ok(self)
    }

    /// Sets the domain the particles' centres must stay in.
    ///
    /// ```
    /// # use dem_core::{Domain, RunGuard};
    /// let open = RunGuard::default().with_domain(Domain::Unbounded).unwrap();
    /// assert_eq!(open.domain(), Domain::Unbounded);
    /// ```
    pub fn with_domain(mut self, domain: Domain) -> Result<Self, InvalidValue> {
        domain.validate()?;
        self.domain = domain;
        Ok(self)
    }

    /// Sets what happens to a particle whose centre leaves the domain: the run stops
    /// ([`Leaving::Stop`], the default) or the particle is removed ([`Leaving::Remove`]).
    ///
    /// ```
    /// # use dem_core::{Leaving, RunGuard};
    /// let outflow = RunGuard::default().with_leaving(Leaving::Remove);
    /// assert_eq!(outflow.leaving(), Leaving::Remove);
    /// ```
    pub fn with_leaving(mut self, leaving: Leaving) -> Self {
        self.leaving = leaving;
        self
    }

    /// What happens to a particle that leaves the domain.
    ///
    /// ```
    /// # use dem_core::{Leaving, RunGuard};
    /// assert_eq!(RunGuard::default().leaving(), Leaving::Stop);
    /// ```
    pub fn leaving(&self) -> Leaving {
        self.leaving
    }

    /// The largest energy gain without a source, relative to the energy through the system.
    ///
    /// ```
    /// # use dem_core::RunGuard;
    /// assert_eq!(RunGuard::default().energy_tolerance(), 0.5);
    /// ```
    pub fn energy_tolerance(&self) -> f64 {
        self.energy_tolerance
    }

    /// The largest overlap area relative to the smaller particle's area.
    ///
    /// ```
    /// # use dem_core::RunGuard;
    /// assert_eq!(RunGuard::default().overlap_limit(), 0.2);
    /// ```
    pub fn overlap_limit(&self) -> f64 {
        self.overlap_limit
    }

    /// The longest move of a vertex in one step, relative to the bounding radius.
    ///
    /// ```
    /// # use dem_core::RunGuard;
    /// assert_eq!(RunGuard::default().step_motion_limit(), 0.1);
    /// ```
    pub fn step_motion_limit(&self) -> f64 {
        self.step_motion_limit
    }

    /// The domain the centres must stay in.
    ///
    /// ```
    /// # use dem_core::{Domain, RunGuard};
    /// assert_eq!(RunGuard::default().domain(), Domain::Around { margin: 10.0 });
    /// ```
    pub fn domain(&self) -> Domain {
        self.domain
    }
}

fn positive_or_infinite(name: &'static str, v: f64) -> Result<f64, InvalidValue> {
    if v.is_nan() || v <= 0.0 {
        Err(InvalidValue::new(
            OWNER,
            name,
            v,
            "must be positive (infinite turns the check off)",
        ))
    } else {
        Ok(v)
    }
}

/// Why the guard stopped a run.
///
/// ```
/// use dem_core::TripReason;
/// let r = TripReason::LeftDomain { particle: 3, position: [2.0, 0.0].into() };
/// assert!(r.to_string().contains("particle 3"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TripReason {
    /// The energy balance grew: energy appeared that no source supplied.
    #[error(
        "energy appeared without a source: the ledger's balance grew by {residual:.4e} J, \
         {:.3} of the {scale:.4e} J that passed through the system (limit {limit}); particle \
         {fastest} has the largest kinetic energy",
        residual / scale
    )]
    EnergyWithoutSource {
        /// Growth of the balance since the start (J in SI).
        residual: f64,
        /// The largest energy that has passed through the system (J in SI).
        scale: f64,
        /// The tolerance it exceeded (relative).
        limit: f64,
        /// The particle with the largest kinetic energy.
        fastest: usize,
    },
    /// Two bodies overlap deeper than the limit.
    #[error(
        "{} {} overlap by {fraction:.3} of the smaller area (limit {limit})",
        if *wall { "particle and wall" } else { "particles" },
        format_args!("{} and {}", pair[0], pair[1])
    )]
    DeepOverlap {
        /// The particles, or the particle and the wall.
        pair: [usize; 2],
        /// Whether `pair[1]` is a wall.
        wall: bool,
        /// Overlap area over the smaller particle's area.
        fraction: f64,
        /// The limit it exceeded.
        limit: f64,
    },
    /// A particle moved too far in one step.
    #[error(
        "particle {particle} moved {fraction:.3} of its radius in one step (limit {limit}): \
         the time step is too large for its speed"
    )]
    StepTooLong {
        /// The particle.
        particle: usize,
        /// The move of its vertices over its bounding radius.
        fraction: f64,
        /// The limit it exceeded.
        limit: f64,
    },
    /// A particle's centre left the domain.
    #[error("particle {particle} left the domain at {position}")]
    LeftDomain {
        /// The particle.
        particle: usize,
        /// Its centre (m in SI).
        position: DVec2,
    },
}

/// Where and why the guard stopped a run.
///
/// ```
/// use dem_core::{GuardTrip, TripReason};
/// let trip = GuardTrip { step: 12, time: 1.2e-5,
///     reason: TripReason::StepTooLong { particle: 0, fraction: 0.4, limit: 0.1 } };
/// assert!(trip.to_string().starts_with("the run guard stopped the run at step 12"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "the run guard stopped the run at step {step} (t = {time:.6e} s): {reason}; reduce the time \
     step, or loosen the guard (SimulationBuilder::guard)"
)]
pub struct GuardTrip {
    /// The step after which the state was found non-physical (0: at build).
    pub step: u64,
    /// The simulated time (s in SI).
    pub time: f64,
    /// What was found.
    pub reason: TripReason,
}

/// What the guard keeps between steps: the limits, the resolved domain, the reference of
/// the energy balance and the largest energy seen.
///
/// A checkpoint saves the limits, the domain, the balance's reference and the largest
/// energy seen; the rest follows from the scene and is rebuilt on loading
/// ([`restore`](Self::restore)).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(crate) struct Guard {
    pub limits: RunGuard,
    domain: Option<(DVec2, DVec2)>,
    /// Particle areas (m² in SI).
    #[serde(skip)]
    areas: Vec<f64>,
    balance_start: f64,
    scale: f64,
    /// Σ ½M(10⁻⁶r)², the floor times Δt² (J·s² in SI).
    #[serde(skip)]
    floor: f64,
    /// Whether the ledger is complete (the contact law has a potential).
    #[serde(skip)]
    balances: bool,
}

/// What one check reads.
pub(crate) struct GuardInput<'a> {
    pub dt: f64,
    pub ledger: &'a EnergyLedger,
    pub dofs: &'a [Dof],
    pub radius: &'a [f64],
    pub mass: &'a [f64],
    pub inertia: &'a [f64],
    pub prescribed: &'a [u8],
    /// Per particle: removed (empty while none is); removed particles are not checked.
    pub gone: &'a [bool],
    /// Particle–particle pairs and their results.
    pub particle_contacts: (&'a [[u32; 2]], &'a [PairResult]),
    /// Particle–wall pairs and their results.
    pub wall_contacts: (&'a [[u32; 2]], &'a [PairResult]),
}

impl Guard {
    /// A guard for a scene of particles with `areas`, whose initial content (particles and
    /// walls) spans `bounds`, with the ledger `start` booked at t = 0.
    pub fn new(
        limits: RunGuard,
        areas: Vec<f64>,
        bounds: (DVec2, DVec2),
        start: &EnergyLedger,
        floor: f64,
        balances: bool,
    ) -> Self {
        Self {
            floor,
            balances,
            domain: limits.domain.resolve(bounds),
            limits,
            areas,
            balance_start: start.balance(),
            scale: throughput(start),
        }
    }

    /// The first reason found that the state is non-physical.
    pub fn check(&mut self, s: &GuardInput<'_>) -> Option<TripReason> {
        self.check_energy(s)
            .or_else(|| self.check_overlaps(s))
            .or_else(|| self.check_motion(s))
    }

    /// The overlap check alone (at build, when no step has been taken).
    pub fn check_overlaps(&self, s: &GuardInput<'_>) -> Option<TripReason> {
        let limit = self.limits.overlap_limit;
        if limit.is_infinite() {
            return None;
        }
        let a = &self.areas;
        for (wall, (pairs, results)) in [(false, s.particle_contacts), (true, s.wall_contacts)] {
            for (&[i, j], r) in pairs.iter().zip(results) {
                if !r.active {
                    continue;
                }
                let (i, j) = (i as usize, j as usize);
                let smaller = if wall { a[i] } else { a[i].min(a[j]) };
                if r.area > limit * smaller {
                    return Some(TripReason::DeepOverlap {
                        pair: [i, j],
                        wall,
                        fraction: r.area / smaller,
                        limit,
                    });
                }
            }
        }
        None
    }

    fn check_energy(&mut self, s: &GuardInput<'_>) -> Option<TripReason> {
        if !self.balances {
            return None;
        }
        let e = s.ledger;
        self.scale = self.scale.max(throughput(e));
        let residual = e.balance() - self.balance_start;
        let limit = self.limits.energy_tolerance;
        let floor = self.floor / (s.dt * s.dt);
        (residual > limit * self.scale.max(floor)).then(|| TripReason::EnergyWithoutSource {
            residual,
            scale: self.scale,
            limit,
            fastest: fastest(s),
        })
    }

    /// Whether the guard removes the particles that leave, rather than stopping the run.
    pub fn removes_leaving(&self) -> bool {
        self.domain.is_some() && self.limits.leaving == Leaving::Remove
    }

    /// Whether the centre `c` is outside the domain.
    #[inline]
    pub fn outside(&self, c: DVec2) -> bool {
        self.domain
            .is_some_and(|(lo, hi)| c.cmplt(lo).any() || c.cmpgt(hi).any())
    }

    /// One pass over the particles: the step's move and the domain (when leaving it stops
    /// the run).
    fn check_motion(&self, s: &GuardInput<'_>) -> Option<TripReason> {
        let limit = self.limits.step_motion_limit;
        let stop_leaving = self.limits.leaving == Leaving::Stop;
        for (i, d) in s.dofs.iter().enumerate() {
            if !s.gone.is_empty() && s.gone[i] {
                continue;
            }
            let r = s.radius[i];
            if s.prescribed[i] != PRESCRIBED_ALL {
                let reach = (d.v.truncate().length() + d.v.z.abs() * r) * s.dt;
                if reach > limit * r {
                    return Some(TripReason::StepTooLong {
                        particle: i,
                        fraction: reach / r,
                        limit,
                    });
                }
            }
            let c = d.q.truncate();
            if stop_leaving && self.outside(c) {
                return Some(TripReason::LeftDomain {
                    particle: i,
                    position: c,
                });
            }
        }
        None
    }
}

/// Σ ½M(10⁻⁶r)²: divided by Δt², the energy of every particle moving a millionth of its
/// bounding radius per step, the guard's floor.
pub(crate) fn energy_floor(mass: &[f64], radius: &[f64]) -> f64 {
    mass.iter()
        .zip(radius)
        .map(|(m, r)| 0.5 * m * (1e-6 * r).powi(2))
        .sum()
}

/// The energy that has passed through the system: every term of the balance, counted
/// positive.
fn throughput(e: &EnergyLedger) -> f64 {
    e.kinetic
        + e.elastic.abs()
        + e.dissipated().abs()
        + e.gravity_work.abs()
        + e.driver_work.abs()
        + e.load_work.abs()
        + e.removed.abs()
}

/// The particle with the largest kinetic energy.
fn fastest(s: &GuardInput<'_>) -> usize {
    let kinetic = |i: usize| {
        let v: DVec3 = s.dofs[i].v;
        s.mass[i] * v.truncate().length_squared() + s.inertia[i] * v.z * v.z
    };
    (0..s.dofs.len())
        .max_by(|&a, &b| kinetic(a).total_cmp(&kinetic(b)))
        .unwrap_or(0)
}

/// The bounding box of the particles (their centres and bounding radii) and the walls'
/// defining points.
pub(crate) fn scene_bounds(centres: &[DVec2], radius: &[f64], walls: &[Wall]) -> (DVec2, DVec2) {
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for (c, r) in centres.iter().zip(radius) {
        lo = lo.min(*c - DVec2::splat(*r));
        hi = hi.max(*c + DVec2::splat(*r));
    }
    for w in walls {
        let points = match *w {
            Wall::HalfPlane { point, .. } => [point, point],
            Wall::Segment { start, end } => [start, end],
        };
        for p in points {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    (lo, hi)
}

/// A [`RunGuard`] as it is saved, read back through the checks of its setters.
#[derive(Serialize, Deserialize)]
struct RunGuardData {
    energy_tolerance: f64,
    overlap_limit: f64,
    step_motion_limit: f64,
    domain: Domain,
    #[serde(default)]
    leaving: Leaving,
}

impl TryFrom<RunGuardData> for RunGuard {
    type Error = InvalidValue;
    fn try_from(d: RunGuardData) -> Result<Self, InvalidValue> {
        RunGuard::default()
            .with_energy_tolerance(d.energy_tolerance)?
            .with_overlap_limit(d.overlap_limit)?
            .with_step_motion_limit(d.step_motion_limit)?
            .with_domain(d.domain)
            .map(|g| g.with_leaving(d.leaving))
    }
}

impl From<RunGuard> for RunGuardData {
    fn from(g: RunGuard) -> Self {
        Self {
            energy_tolerance: g.energy_tolerance,
            overlap_limit: g.overlap_limit,
            step_motion_limit: g.step_motion_limit,
            domain: g.domain,
            leaving: g.leaving,
        }
    }
}

impl Guard {
    /// After loading: puts back what follows from the scene (as
    /// [`set_guard`](crate::Simulation::set_guard) computes it) and checks what was saved.
    pub(crate) fn restore(
        &mut self,
        areas: Vec<f64>,
        floor: f64,
        balances: bool,
    ) -> Result<(), InvalidValue> {
        let owner = crate::checkpoint::OWNER;
        if let Some((lo, hi)) = self.domain {
            // NaN fails the comparisons; an infinite side (a huge margin) is a box still.
            if !(lo.x <= hi.x && lo.y <= hi.y) {
                return Err(InvalidValue::new(
                    owner,
                    "guard domain",
                    lo.x,
                    "must be a box",
                ));
            }
        }
        InvalidValue::finite(owner, "guard balance reference", self.balance_start)?;
        InvalidValue::non_negative(owner, "guard energy scale", self.scale)?;
        self.areas = areas;
        self.floor = floor;
        self.balances = balances;
        Ok(())
    }
}
