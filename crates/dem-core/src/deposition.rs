//! Gravity deposition: pour a set of particles into a box and let them come to rest (the
//! porous specimens of the paper's Fig. 18 are made this way, then cut flat on top).

use dem_contact::ContactLaw;
use dem_geom::{InvalidValue, Wall, glam::DVec2};
use dem_integrate::GearPc5;

use crate::{DemError, Particle, Simulation, SimulationView};

/// A deposition run: particles fall under gravity between two side walls onto a floor
/// until they are at rest, then everything above `cut` is removed.
///
/// Rest is declared when the kinetic energy per particle falls below
/// `rest_fraction · M̄ g d̄` (M̄ and d̄ the mean mass and equal-area diameter: the energy of
/// a fall through the fraction `rest_fraction` of a diameter), checked every
/// `check_every` steps.
///
/// ```
/// use dem_core::prelude::*;
/// use dem_core::Deposition;
/// let law = Composite::new(TillemansHerrmann::new(1e7, 3e3).unwrap(), CoulombSpring::new(5e6, 0.5).unwrap());
/// let square = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
/// let falling: Vec<Particle> = (0..6)
///     .map(|k| Particle::new(square.clone(), Pose::from_position(DVec2::new(0.0, 0.012 * (k as f64 + 1.0))), 2500.0))
///     .collect();
/// let dep = Deposition { left: -0.0051, right: 0.0051, dt: 1e-5, max_time: 1.0, ..Deposition::default() };
/// let result = dep.run(falling, law).unwrap();
/// assert!(result.at_rest);
/// // Six 1 cm squares stacked in a 1.02 cm wide box.
/// let top = result.particles.iter().map(|p| p.pose.position.y).fold(0.0, f64::max);
/// assert!((top - 0.055).abs() < 1e-3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deposition {
    /// x of the left wall (its free side to the right).
    pub left: f64,
    /// x of the right wall.
    pub right: f64,
    /// y of the floor.
    pub floor: f64,
    /// Gravitational acceleration (pointing down), > 0.
    pub gravity: f64,
    /// Time step.
    pub dt: f64,
    /// Give up (with `at_rest = false`) after this much simulated time.
    pub max_time: f64,
    /// Kinetic energy per particle, as a fraction of M̄ g d̄, below which the set is at
    /// rest.
    pub rest_fraction: f64,
    /// Steps between rest checks.
    pub check_every: u64,
    /// Remove the particles that reach above this height (`None`: keep all).
    pub cut: Option<f64>,
}

impl Default for Deposition {
    fn default() -> Self {
        Self {
            left: -1.0,
            right: 1.0,
            floor: 0.0,
            gravity: 9.81,
            dt: 1e-6,
            max_time: 10.0,
            rest_fraction: 1e-6,
            check_every: 1000,
            cut: None,
        }
    }
}

/// What a [`Deposition`] returns.
#[derive(Clone, Debug)]
pub struct Deposited {
    /// The particles at rest (poses updated, velocities zeroed), those above the cut
    /// removed; in their original order.
    pub particles: Vec<Particle>,
    /// Indices (in the input) of the particles kept.
    pub kept: Vec<usize>,
    /// Simulated time taken.
    pub time: f64,
    /// Whether the rest criterion was met within `max_time`.
    pub at_rest: bool,
}

impl Deposition {
    /// Runs the deposition with contact law `law` (Gear predictor–corrector).
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// # use dem_core::Deposition;
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let dep = Deposition { left: 1.0, right: -1.0, ..Deposition::default() };
    /// assert!(dep.run(Vec::new(), law).is_err());
    /// ```
    pub fn run<C: ContactLaw>(
        &self,
        particles: Vec<Particle>,
        law: C,
    ) -> Result<Deposited, DemError> {
        self.validate(&particles)?;
        let threshold = self.rest_threshold(&particles);
        let mut sim = Simulation::builder(law)
            .particles(particles.iter().cloned())
            .wall(Wall::half_plane(DVec2::new(0.0, self.floor), DVec2::Y)?)
            .wall(Wall::half_plane(DVec2::new(self.left, 0.0), DVec2::X)?)
            .wall(Wall::half_plane(DVec2::new(self.right, 0.0), -DVec2::X)?)
            .gravity(DVec2::new(0.0, -self.gravity))
            .integrator(GearPc5::default())
            .dt(self.dt)
            .build()?;
        let mut at_rest = false;
        while sim.time() < self.max_time {
            sim.run(self.check_every, &mut ())?;
            if sim.energy().kinetic < threshold {
                at_rest = true;
                break;
            }
        }
        Ok(self.collect(particles, &sim, at_rest))
    }

    /// Checks the box, the gravity, the rest criterion and that there is something to pour.
    fn validate(&self, particles: &[Particle]) -> Result<(), DemError> {
        const OWNER: &str = "Deposition";
        InvalidValue::finite(OWNER, "floor", self.floor)?;
        InvalidValue::finite(OWNER, "left", self.left)?;
        InvalidValue::require(
            OWNER,
            "right",
            self.right,
            self.right > self.left,
            "must be finite and right of `left`",
        )?;
        InvalidValue::positive(OWNER, "gravity", self.gravity)?;
        InvalidValue::positive(OWNER, "max_time", self.max_time)?;
        InvalidValue::positive(OWNER, "rest_fraction", self.rest_fraction)?;
        if let Some(cut) = self.cut {
            InvalidValue::finite(OWNER, "cut", cut)?;
        }
        if self.check_every == 0 {
            return Err(InvalidValue::new(OWNER, "check_every", 0.0, "must be at least 1").into());
        }
        if particles.is_empty() {
            return Err(DemError::Missing {
                what: "particles",
                hint: "give the deposition at least one particle",
            });
        }
        Ok(())
    }

    /// The kinetic energy below which the set is at rest: `rest_fraction · M̄ g d̄` per
    /// particle.
    fn rest_threshold(&self, particles: &[Particle]) -> f64 {
        let n = particles.len() as f64;
        let mean_mass = particles.iter().map(Particle::mass).sum::<f64>() / n;
        let mean_d = particles
            .iter()
            .map(|p| p.shape.equal_area_diameter())
            .sum::<f64>()
            / n;
        self.rest_fraction * mean_mass * self.gravity * mean_d * n
    }

    /// The particles where the run left them, at rest, those reaching above the cut
    /// removed.
    fn collect<C: ContactLaw>(
        &self,
        particles: Vec<Particle>,
        sim: &Simulation<C>,
        at_rest: bool,
    ) -> Deposited {
        let mut kept = Vec::new();
        let mut out = Vec::new();
        for (i, p) in particles.into_iter().enumerate() {
            let pose = sim.pose(i);
            let top = p
                .shape
                .world_vertices(&pose)
                .map(|v| v.y)
                .fold(f64::NEG_INFINITY, f64::max);
            if self.cut.is_some_and(|c| top > c) {
                continue;
            }
            kept.push(i);
            out.push(Particle {
                pose,
                velocity: DVec2::ZERO,
                angular_velocity: 0.0,
                ..p
            });
        }
        Deposited {
            particles: out,
            kept,
            time: sim.time(),
            at_rest,
        }
    }
}
