//! Particles as given to the simulation builder.

use dem_geom::{
    ConvexPolygon, InvalidValue, Pose,
    glam::{DVec2, DVec3},
};
use serde::{Deserialize, Serialize};

/// How a particle moves.
///
/// A prescribed component moves with its given velocity whatever the forces on it; the
/// others are moved by the integrator. The work the constraints do on the rest of the
/// system is booked as driver work in the [`EnergyLedger`](crate::EnergyLedger).
///
/// ```
/// use dem_core::prelude::*;
/// // The loaded top row of the steel-nut test: pushed down, free sideways and in rotation.
/// let m = Motion::Partial { x: None, y: Some(-6.2e-4), rotation: None };
/// assert_ne!(m, Motion::Free);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Motion {
    /// Moved by the forces on it (the integrator).
    #[default]
    Free,
    /// Never moves.
    Fixed,
    /// Moves with a prescribed constant velocity whatever the forces on it.
    Prescribed {
        /// Velocity of the centre of mass.
        velocity: DVec2,
        /// Angular velocity (rad/s).
        angular_velocity: f64,
    },
    /// Some degrees of freedom prescribed (`Some(velocity)`), the others free (`None`).
    Partial {
        /// Velocity along x, if prescribed.
        x: Option<f64>,
        /// Velocity along y, if prescribed.
        y: Option<f64>,
        /// Angular velocity, if prescribed.
        rotation: Option<f64>,
    },
}

/// Bit of a prescribed x component in [`Motion::constraint`]'s mask.
pub(crate) const PRESCRIBED_X: u8 = 1;
/// Bit of a prescribed y component.
pub(crate) const PRESCRIBED_Y: u8 = 2;
/// Bit of a prescribed rotation.
pub(crate) const PRESCRIBED_ROTATION: u8 = 4;
/// All three components prescribed.
pub(crate) const PRESCRIBED_ALL: u8 = 7;

impl Motion {
    /// The prescribed components as a bit mask (x = 1, y = 2, rotation = 4) and their
    /// velocities (zero where free).
    pub(crate) fn constraint(&self) -> (u8, DVec3) {
        match *self {
            Motion::Free => (0, DVec3::ZERO),
            Motion::Fixed => (PRESCRIBED_ALL, DVec3::ZERO),
            Motion::Prescribed {
                velocity,
                angular_velocity,
            } => (PRESCRIBED_ALL, velocity.extend(angular_velocity)),
            Motion::Partial { x, y, rotation } => {
                let mut mask = 0;
                let mut v = DVec3::ZERO;
                for (bit, c, slot) in [
                    (PRESCRIBED_X, x, &mut v.x),
                    (PRESCRIBED_Y, y, &mut v.y),
                    (PRESCRIBED_ROTATION, rotation, &mut v.z),
                ] {
                    if let Some(c) = c {
                        mask |= bit;
                        *slot = c;
                    }
                }
                (mask, v)
            }
        }
    }
}

impl Motion {
    /// Checks that the prescribed velocities are finite.
    pub(crate) fn validate(&self) -> Result<(), InvalidValue> {
        let (_, prescribed) = self.constraint();
        for (name, v) in [
            ("prescribed velocity.x", prescribed.x),
            ("prescribed velocity.y", prescribed.y),
            ("prescribed angular_velocity", prescribed.z),
        ] {
            InvalidValue::finite("Motion", name, v)?;
        }
        Ok(())
    }
}

/// Zeroes the components of `a` that `mask` prescribes.
#[inline]
pub(crate) fn free_part(a: DVec3, mask: u8) -> DVec3 {
    DVec3::new(
        if mask & PRESCRIBED_X != 0 { 0.0 } else { a.x },
        if mask & PRESCRIBED_Y != 0 { 0.0 } else { a.y },
        if mask & PRESCRIBED_ROTATION != 0 {
            0.0
        } else {
            a.z
        },
    )
}

/// One particle: a rigid convex polygon with its material, pose and initial velocity.
///
/// Mass `M = ρ·A·t` and moment of inertia `Θ = ρ·t·J` follow from the shape, the density
/// ρ and the out-of-plane thickness t (default 1).
///
/// ```
/// use dem_core::prelude::*;
/// let p = Particle::new(ConvexPolygon::rectangle(0.02, 0.01).unwrap(),
///                       Pose::from_position(DVec2::new(0.0, 0.1)), 2500.0)
///     .with_velocity(DVec2::new(0.0, -1.0), 0.0)
///     .with_thickness(0.05);
/// assert!((p.mass() - 2500.0 * 0.02 * 0.01 * 0.05).abs() < 1e-15);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Particle {
    /// The shape, about its centroid.
    pub shape: ConvexPolygon,
    /// Position of the centroid and rotation.
    pub pose: Pose,
    /// Velocity of the centroid (m/s in SI).
    pub velocity: DVec2,
    /// Angular velocity (rad/s, counter-clockwise).
    pub angular_velocity: f64,
    /// Density ρ (kg/m³ in SI), > 0.
    pub density: f64,
    /// Out-of-plane thickness t (m in SI), > 0; the particle is a slab of this thickness.
    pub thickness: f64,
    /// How it moves.
    pub motion: Motion,
}

impl Particle {
    /// A free particle at rest with thickness 1.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 3300.0);
    /// assert_eq!(p.thickness, 1.0);
    /// assert_eq!(p.motion, Motion::Free);
    /// ```
    pub fn new(shape: ConvexPolygon, pose: Pose, density: f64) -> Self {
        Self {
            shape,
            pose,
            velocity: DVec2::ZERO,
            angular_velocity: 0.0,
            density,
            thickness: 1.0,
            motion: Motion::Free,
        }
    }

    /// The same particle with initial velocity `velocity` and angular velocity `omega`.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1.0)
    ///     .with_velocity(DVec2::X, 2.0);
    /// assert_eq!(p.angular_velocity, 2.0);
    /// ```
    pub fn with_velocity(mut self, velocity: DVec2, omega: f64) -> Self {
        self.velocity = velocity;
        self.angular_velocity = omega;
        self
    }

    /// The same particle with out-of-plane thickness `thickness`.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1.0)
    ///     .with_thickness(0.5);
    /// assert_eq!(p.thickness, 0.5);
    /// ```
    pub fn with_thickness(mut self, thickness: f64) -> Self {
        self.thickness = thickness;
        self
    }

    /// The same particle with the given motion.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let p = Particle::new(ConvexPolygon::regular(6, 0.01).unwrap(), Pose::default(), 1.0)
    ///     .with_motion(Motion::Fixed);
    /// assert_eq!(p.motion, Motion::Fixed);
    /// ```
    pub fn with_motion(mut self, motion: Motion) -> Self {
        self.motion = motion;
        self
    }

    /// Mass `ρ·A·t`.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let p = Particle::new(ConvexPolygon::rectangle(1.0, 2.0).unwrap(), Pose::default(), 3.0);
    /// assert_eq!(p.mass(), 6.0);
    /// ```
    pub fn mass(&self) -> f64 {
        self.density * self.thickness * self.shape.area()
    }

    /// Moment of inertia about the centroid, `ρ·t·J`.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// let p = Particle::new(ConvexPolygon::rectangle(1.0, 1.0).unwrap(), Pose::default(), 6.0);
    /// assert!((p.inertia() - 1.0).abs() < 1e-15);
    /// ```
    pub fn inertia(&self) -> f64 {
        self.density * self.thickness * self.shape.polar_moment()
    }
}
