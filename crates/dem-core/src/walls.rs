//! The walls of a scene and how they move: fixed, with a prescribed velocity, or held at a
//! force or pressure by a servo controller (the platens of a compression test).

use dem_geom::{InvalidValue, Wall, glam::DVec2};
use serde::{Deserialize, Serialize};

/// How a wall moves. Walls translate only (they do not rotate).
///
/// ```
/// use dem_core::prelude::*;
/// // A platen pressing down at 1 mm/s.
/// let m = WallMotion::Velocity(DVec2::new(0.0, -1e-3));
/// assert_ne!(m, WallMotion::Fixed);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum WallMotion {
    /// Does not move.
    #[default]
    Fixed,
    /// Moves with a prescribed velocity.
    Velocity(DVec2),
    /// Moves along its normal so that the force the particles exert on it approaches a
    /// target (a first-order servo).
    Servo(Servo),
}

/// A servo controller for a wall: each step the wall moves along its normal **n** (pointing
/// into the free space, towards the particles) with the velocity
///
/// `v = clamp(gain · (e + ∫e dt / integral_time), −max_speed, max_speed)`, `e = F_target − P`,
///
/// where `P = −R·n ≥ 0` is the push of the particles on the wall at the previous step (R
/// the reaction force on the wall). With a specimen of stiffness k against the wall the
/// force relaxes to the target with the time constant `1/(k·gain)`; keep it well above
/// the time a pressure wave needs to cross the specimen, or the loop rings.
///
/// The proportional part alone lags by `speed/gain` when the wall has to keep moving (a
/// side platen following a dilating specimen); the integral part, with `integral_time`
/// several times that time constant, removes the lag. `integral_time = ∞` switches it
/// off. The integral is not accumulated while the speed is clamped (no wind-up).
///
/// ```
/// use dem_core::prelude::*;
/// // The constant side pressure q = 1 kN/cm² of the biaxial test on a platen whose loaded
/// // length is the distance between walls 0 and 1, for a unit thickness.
/// let servo = Servo {
///     target: ServoTarget::Pressure { pressure: 1e7, between: [0, 1], thickness: 1.0 },
///     gain: 1e-8,
///     max_speed: 0.1,
///     integral_time: 0.02,
/// };
/// let _ = WallMotion::Servo(servo);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Servo {
    /// What the wall should feel.
    pub target: ServoTarget,
    /// Velocity per unit force error (m/(N·s) in SI), > 0.
    pub gain: f64,
    /// Largest speed of the wall, > 0.
    pub max_speed: f64,
    /// Integral time of the controller (s in SI), > 0; `f64::INFINITY` for none.
    pub integral_time: f64,
}

/// The target of a [`Servo`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum ServoTarget {
    /// A normal force (N in SI), ≥ 0.
    Force(f64),
    /// A pressure acting on the length between two other walls (e.g. the side platens of
    /// a biaxial test loaded over the current distance between top and bottom platens), times
    /// an out-of-plane thickness: `F = pressure · separation · thickness`.
    Pressure {
        /// The pressure (Pa in SI), ≥ 0.
        pressure: f64,
        /// The two walls whose separation is the loaded length (measured along the first
        /// one's normal).
        between: [usize; 2],
        /// Out-of-plane thickness, > 0.
        thickness: f64,
    },
}

impl WallMotion {
    /// Checks the parameters of a wall's motion in a scene of `walls` walls; `index` is the
    /// wall itself.
    pub(crate) fn validate(&self, index: usize, walls: usize) -> Result<(), InvalidValue> {
        const OWNER: &str = "WallMotion";
        match *self {
            WallMotion::Fixed => {}
            WallMotion::Velocity(v) => {
                InvalidValue::finite_vector(OWNER, "wall velocity", v)?;
            }
            WallMotion::Servo(s) => {
                InvalidValue::positive(OWNER, "servo gain", s.gain)?;
                InvalidValue::positive(OWNER, "servo max_speed", s.max_speed)?;
                // Infinite is allowed: no integral action (NaN is refused).
                if s.integral_time.is_nan() || s.integral_time <= 0.0 {
                    return Err(InvalidValue::new(
                        OWNER,
                        "servo integral_time",
                        s.integral_time,
                        "must be positive (infinite for no integral action)",
                    ));
                }
                match s.target {
                    ServoTarget::Force(f) => {
                        InvalidValue::non_negative(OWNER, "servo target force", f)?;
                    }
                    ServoTarget::Pressure {
                        pressure,
                        between,
                        thickness,
                    } => {
                        InvalidValue::non_negative(OWNER, "servo pressure", pressure)?;
                        InvalidValue::positive(OWNER, "servo thickness", thickness)?;
                        for b in between {
                            if b >= walls || b == index {
                                return Err(InvalidValue::new(
                                    OWNER,
                                    "servo wall index",
                                    b as f64,
                                    "must name another wall of the scene",
                                ));
                            }
                        }
                        if between[0] == between[1] {
                            return Err(InvalidValue::new(
                                OWNER,
                                "servo wall index",
                                between[1] as f64,
                                "the two walls must differ",
                            ));
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// The push of the particles on a wall of normal `n` whose reaction is `r`.
fn push_on(r: &DVec2, n: DVec2) -> f64 {
    -r.dot(n)
}

/// A point on the wall's face and its outward normal.
fn anchor(w: &Wall) -> (DVec2, DVec2) {
    match *w {
        Wall::HalfPlane { point, normal } => (point, normal),
        Wall::Segment { start, .. } => (start, w.normal()),
    }
}

/// The walls of a simulation and their motion.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct Walls {
    #[serde(with = "crate::checkpoint::exact_walls")]
    initial: Vec<Wall>,
    /// Geometry at the current step.
    #[serde(with = "crate::checkpoint::exact_walls")]
    pub current: Vec<Wall>,
    pub motion: Vec<WallMotion>,
    pub displacement: Vec<DVec2>,
    pub velocity: Vec<DVec2>,
    /// Force the particles exerted on each wall at the last step.
    pub reaction: Vec<DVec2>,
    /// The integral of the force error of each servo.
    integral: Vec<f64>,
    /// Displacements when the particle–wall candidate list was last built.
    listed_at: Vec<DVec2>,
}

impl Walls {
    pub fn new(walls: Vec<Wall>, motion: Vec<WallMotion>) -> Self {
        let n = walls.len();
        Self {
            current: walls.clone(),
            initial: walls,
            motion,
            displacement: vec![DVec2::ZERO; n],
            velocity: vec![DVec2::ZERO; n],
            reaction: vec![DVec2::ZERO; n],
            integral: vec![0.0; n],
            listed_at: vec![DVec2::ZERO; n],
        }
    }

    /// Changes wall `w`'s motion; a servo starts with a zero integral.
    pub fn set_motion(&mut self, w: usize, motion: WallMotion) {
        self.motion[w] = motion;
        self.integral[w] = 0.0;
    }

    pub fn len(&self) -> usize {
        self.current.len()
    }

    /// Distance between walls `a` and `b`, along `a`'s normal.
    pub fn separation(&self, a: usize, b: usize) -> f64 {
        let (pa, na) = anchor(&self.current[a]);
        let (pb, _) = anchor(&self.current[b]);
        (pb - pa).dot(na).abs()
    }

    /// Sets every wall's velocity for the coming step (servos from the last reaction) and
    /// moves the walls by it.
    pub fn advance(&mut self, dt: f64) {
        for w in 0..self.current.len() {
            let v = match self.motion[w] {
                WallMotion::Fixed => DVec2::ZERO,
                WallMotion::Velocity(v) => v,
                WallMotion::Servo(s) => {
                    let n = self.current[w].normal();
                    let target = match s.target {
                        ServoTarget::Force(f) => f,
                        ServoTarget::Pressure {
                            pressure,
                            between,
                            thickness,
                        } => pressure * self.separation(between[0], between[1]) * thickness,
                    };
                    let error = target - push_on(&self.reaction[w], n);
                    let integral = self.integral[w] + error * dt;
                    let raw = s.gain * (error + integral / s.integral_time);
                    let speed = raw.clamp(-s.max_speed, s.max_speed);
                    if speed == raw {
                        self.integral[w] = integral;
                    }
                    n * speed
                }
            };
            self.velocity[w] = v;
            if v != DVec2::ZERO {
                self.displacement[w] += v * dt;
                self.current[w] = self.initial[w].translated(self.displacement[w]);
            }
        }
    }

    /// Largest distance a wall moved since the candidate list was built.
    pub fn moved_since_listing(&self) -> f64 {
        self.displacement
            .iter()
            .zip(&self.listed_at)
            .map(|(d, l)| (*d - *l).length())
            .fold(0.0, f64::max)
    }

    /// Pushes, in order, every pair `[particle, wall]` where the particle's bounding
    /// circle (centre `centres[i]`, radius `radii[i]`) grown by `skin` reaches the wall.
    pub fn list_candidates(
        &self,
        centres: &[DVec2],
        radii: &[f64],
        skin: f64,
        out: &mut Vec<[u32; 2]>,
    ) {
        for (i, c) in centres.iter().enumerate() {
            for (w, wall) in self.current.iter().enumerate() {
                if wall.may_touch(*c, radii[i] + skin) {
                    out.push([i as u32, w as u32]);
                }
            }
        }
    }

    pub fn mark_listed(&mut self) {
        self.listed_at.copy_from_slice(&self.displacement);
    }
}

impl Walls {
    /// Checks loaded walls: every array one entry per wall, the motions as
    /// [`set_wall_motion`](crate::Simulation::set_wall_motion) checks them, the kinematics,
    /// reactions and servo integrals finite, the geometry as the builder checks it.
    pub(crate) fn check_loaded(&self) -> Result<(), crate::DemError> {
        use crate::checkpoint::{finite, length};
        let n = self.current.len();
        for (index, wall) in self.current.iter().chain(&self.initial).enumerate() {
            wall.validate()
                .map_err(|source| crate::DemError::InvalidWall {
                    index: index % n.max(1),
                    source,
                })?;
        }
        length("initial walls", self.initial.len(), n)?;
        length("wall motions", self.motion.len(), n)?;
        for v in [
            &self.displacement,
            &self.velocity,
            &self.reaction,
            &self.listed_at,
        ] {
            length("wall kinematics", v.len(), n)?;
            finite("wall kinematics", v.iter().flat_map(|d| [d.x, d.y]))?;
        }
        length("servo integrals", self.integral.len(), n)?;
        finite("servo integrals", self.integral.iter().copied())?;
        for (w, m) in self.motion.iter().enumerate() {
            m.validate(w, n)?;
        }
        Ok(())
    }
}
