//! The law-independent part of a scene, as the builder collects it, and its checks.

use dem_contact::Levels;
use dem_geom::{InvalidValue, Wall, glam::DVec2};

use crate::external::validate_loads;
use crate::{
    BackgroundPlate, DemError, ExternalLoad, Motion, NumericalDamping, Particle, RunGuard,
    WallMotion,
};

/// Everything a scene holds besides its laws: particles, walls and their motion, the
/// background plate, gravity, the time step and the neighbour search.
#[derive(Clone, Debug)]
pub(crate) struct Scene {
    pub particles: Vec<Particle>,
    pub walls: Vec<Wall>,
    pub wall_motion: Vec<WallMotion>,
    pub background: Option<BackgroundPlate>,
    /// Motions set on groups of particles, applied at build time in order.
    pub motion_overrides: Vec<(Vec<u32>, Motion)>,
    /// Gravitational acceleration (m/s² in SI).
    pub gravity: DVec2,
    /// The time step Δt (s in SI); required.
    pub dt: Option<f64>,
    /// The Verlet skin (m in SI); by default 10 % of the mean equal-area diameter.
    pub skin: Option<f64>,
    pub levels: Levels,
    pub parallel: bool,
    /// Whether Δt is checked against the stable step.
    pub check_dt: bool,
    /// The run guard's limits (`None`: off).
    pub guard: Option<RunGuard>,
    /// External forces and torques on particles.
    pub loads: Vec<ExternalLoad>,
    /// Numerical damping of the free particles.
    pub damping: NumericalDamping,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            particles: Vec::new(),
            walls: Vec::new(),
            wall_motion: Vec::new(),
            background: None,
            motion_overrides: Vec::new(),
            gravity: DVec2::ZERO,
            dt: None,
            skin: None,
            levels: Levels::Single,
            parallel: true,
            check_dt: true,
            guard: Some(RunGuard::default()),
            loads: Vec::new(),
            damping: NumericalDamping::None,
        }
    }
}

/// The values a checked scene settles.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Settled {
    pub dt: f64,
    pub skin: f64,
}

/// The owner named in the scene's [`InvalidValue`]s.
const OWNER: &str = "Simulation";

impl Scene {
    /// Applies the motion overrides and checks every law-independent part of the scene;
    /// returns the time step and the skin it settles on.
    pub fn validate(&mut self) -> Result<Settled, DemError> {
        self.apply_motion_overrides()?;
        let dt = self.dt.ok_or(DemError::Missing {
            what: "time step",
            hint: "set it with SimulationBuilder::dt",
        })?;
        InvalidValue::positive(OWNER, "dt", dt)?;
        InvalidValue::finite_vector(OWNER, "gravity", self.gravity)?;
        for (index, wall) in self.walls.iter().enumerate() {
            wall.validate()
                .map_err(|source| DemError::InvalidWall { index, source })?;
        }
        for (w, m) in self.wall_motion.iter().enumerate() {
            m.validate(w, self.walls.len())?;
        }
        if let Some(plate) = &self.background {
            plate.validate()?;
        }
        if self.particles.is_empty() {
            return Err(DemError::Missing {
                what: "particles",
                hint: "add them with SimulationBuilder::particle or ::particles",
            });
        }
        let n = self.particles.len();
        if n > u32::MAX as usize {
            return Err(InvalidValue::new(
                OWNER,
                "particle count",
                n as f64,
                "must fit in 32 bits",
            )
            .into());
        }
        for (index, p) in self.particles.iter().enumerate() {
            validate_particle(p).map_err(|source| DemError::InvalidParticle { index, source })?;
        }
        validate_loads(&self.loads, n)?;
        self.damping.validate()?;
        let mean_diameter = self
            .particles
            .iter()
            .map(|p| p.shape.equal_area_diameter())
            .sum::<f64>()
            / n as f64;
        let skin = self.skin.unwrap_or(0.1 * mean_diameter);
        InvalidValue::positive(OWNER, "skin", skin)?;
        Ok(Settled { dt, skin })
    }

    /// Sets the motions of the groups given to the builder, in order.
    fn apply_motion_overrides(&mut self) -> Result<(), DemError> {
        for (ids, motion) in std::mem::take(&mut self.motion_overrides) {
            for i in ids {
                let p = self.particles.get_mut(i as usize).ok_or(InvalidValue::new(
                    OWNER,
                    "motion: particle index",
                    f64::from(i),
                    "no such particle",
                ))?;
                p.motion = motion;
            }
        }
        Ok(())
    }
}

/// Checks one particle's material, pose, velocity and prescribed motion.
fn validate_particle(p: &Particle) -> Result<(), InvalidValue> {
    const PARTICLE: &str = "Particle";
    InvalidValue::positive(PARTICLE, "density", p.density)?;
    InvalidValue::positive(PARTICLE, "thickness", p.thickness)?;
    for (name, v) in [
        ("position.x", p.pose.position.x),
        ("position.y", p.pose.position.y),
        ("angle", p.pose.angle),
        ("velocity.x", p.velocity.x),
        ("velocity.y", p.velocity.y),
        ("angular_velocity", p.angular_velocity),
    ] {
        InvalidValue::finite(PARTICLE, name, v)?;
    }
    // A shape so small (or a density so low) that its mass or polar moment underflows
    // would fail only at the first step, as a division by zero.
    InvalidValue::positive(PARTICLE, "mass", p.mass())?;
    InvalidValue::positive(PARTICLE, "inertia", p.inertia())?;
    p.motion.validate()
}
