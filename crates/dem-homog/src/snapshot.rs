//! The plain-data state a homogenization pass reads: [`Snapshot`].

use dem_geom::InvalidValue;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::HomogError;

/// The state of one particle: its current motion, its reference placement (at the start of
/// the analysed interval) and its size.
///
/// Positions are those of the centroid (the centre of mass), angles in radians
/// (counter-clockwise), all in one consistent unit system.
///
/// ```
/// use dem_homog::ParticleState;
/// use dem_homog::glam::DVec2;
/// let mut p = ParticleState::at_rest(DVec2::new(1.5, 2.0), 0.0, 0.5);
/// p.position += DVec2::new(0.25, 0.0);
/// assert_eq!(p.displacement(), DVec2::new(0.25, 0.0));
/// assert_eq!(p.rotation(), 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ParticleState {
    /// Current position of the centroid, **x**.
    pub position: DVec2,
    /// Current rotation angle φ.
    pub angle: f64,
    /// Current velocity of the centroid, **v**.
    pub velocity: DVec2,
    /// Current angular velocity ω.
    pub angular_velocity: f64,
    /// Position of the centroid at the start of the analysed interval, **X**. The RVE
    /// membership is computed from it once ([`RveSet::new`](crate::RveSet::new)); the
    /// displacements **u** = **x** − **X** of eq. 22 are measured from it.
    pub reference_position: DVec2,
    /// Rotation angle at the start of the analysed interval, Φ.
    pub reference_angle: f64,
    /// Equal-area diameter d = 2·√(A/π) of the particle's polygon
    /// (`ConvexPolygon::equal_area_diameter` of `dem-geom`); the mean d̄ sets the RVE size.
    pub diameter: f64,
}

impl ParticleState {
    /// A particle at rest whose reference placement is its current one.
    ///
    /// ```
    /// use dem_homog::ParticleState;
    /// use dem_homog::glam::DVec2;
    /// let p = ParticleState::at_rest(DVec2::X, 0.3, 1.0);
    /// assert_eq!(p.reference_position, DVec2::X);
    /// assert_eq!(p.reference_angle, 0.3);
    /// assert_eq!(p.velocity, DVec2::ZERO);
    /// ```
    pub fn at_rest(position: DVec2, angle: f64, diameter: f64) -> Self {
        Self {
            position,
            angle,
            velocity: DVec2::ZERO,
            angular_velocity: 0.0,
            reference_position: position,
            reference_angle: angle,
            diameter,
        }
    }

    /// The displacement **u** = **x** − **X** from the reference placement.
    ///
    /// ```
    /// use dem_homog::ParticleState;
    /// use dem_homog::glam::DVec2;
    /// let mut p = ParticleState::at_rest(DVec2::ZERO, 0.0, 1.0);
    /// p.position = DVec2::new(0.0, -0.1);
    /// assert_eq!(p.displacement(), DVec2::new(0.0, -0.1));
    /// ```
    pub fn displacement(&self) -> DVec2 {
        self.position - self.reference_position
    }

    /// The rotation φ − Φ from the reference placement.
    ///
    /// ```
    /// use dem_homog::ParticleState;
    /// use dem_homog::glam::DVec2;
    /// let mut p = ParticleState::at_rest(DVec2::ZERO, 0.25, 1.0);
    /// p.angle = 0.5;
    /// assert_eq!(p.rotation(), 0.25);
    /// ```
    pub fn rotation(&self) -> f64 {
        self.angle - self.reference_angle
    }
}

/// One active contact between two particles: the force acts at the contact point, on `j`
/// with `force_on_j` and on `i` with its opposite.
///
/// This is `dem-core`'s `ContactInfo` for a `ContactPair::Particles(i, j)`:
/// `pair: [i, j]`, `point`, `force_on_j: force`. The torque the contact exerts on particle
/// `k` about its centre is the lever (branch vector **l**, Fig. 1) times the force,
/// (**p** − **x**ₖ) × **f**ₖ; this crate computes it from the point.
///
/// ```
/// use dem_homog::ContactForce;
/// use dem_homog::glam::DVec2;
/// let c = ContactForce { pair: [0, 1], point: DVec2::new(0.5, 0.0), force_on_j: DVec2::new(1.0, 0.0) };
/// assert_eq!(c.pair[1], 1);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactForce {
    /// The two particles `[i, j]` (any order; `i ≠ j`).
    pub pair: [u32; 2],
    /// The contact point (world), where the force acts.
    pub point: DVec2,
    /// The force on `j`; `i` receives `-force_on_j`.
    pub force_on_j: DVec2,
}

/// One intact cohesive bond (beam or interface) between two particles.
///
/// This is `dem-cohesion`'s `BondResponse` with its pair: `force_on_j` and `torque`
/// unchanged. A beam's force acts at the centres; an interface's force acts along the
/// shared edge, with a lever about each centre: the torques about the centres include
/// both, so no point is needed. They are the moments **m**ᶜʰ of eq. 23.
///
/// ```
/// use dem_homog::BondForce;
/// use dem_homog::glam::DVec2;
/// // A beam bent by end moments: no force, equal torques.
/// let b = BondForce { pair: [3, 4], force_on_j: DVec2::ZERO, torque: [0.1, 0.1] };
/// assert_eq!(b.torque[0], 0.1);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BondForce {
    /// The two particles `[i, j]` (any order; `i ≠ j`).
    pub pair: [u32; 2],
    /// The force on `j`; `i` receives `-force_on_j`.
    pub force_on_j: DVec2,
    /// Torques on `i` and on `j` about their own centres, levers of the force included.
    pub torque: [f64; 2],
}

/// A force on a particle from outside the specimen, acting at a point: a wall or plate
/// contact.
///
/// From `dem-core`'s `ContactInfo` for a `ContactPair::Wall { particle, .. }`:
/// `particle`, `point`, `force: -force` (the info's force is the one on the *wall*, the
/// second body of the pair).
///
/// Body forces (gravity) and the friction of the background plate (Section 3.3) act on
/// the volume of every particle; the averages of Section 5.3 neglect volume terms, so
/// leave them out.
///
/// ```
/// use dem_homog::ExternalForce;
/// use dem_homog::glam::DVec2;
/// // A platen pushing particle 7 down.
/// let w = ExternalForce { particle: 7, point: DVec2::new(0.0, 1.0), force: DVec2::new(0.0, -2.0) };
/// assert_eq!(w.particle, 7);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ExternalForce {
    /// The particle loaded.
    pub particle: u32,
    /// The point where the force acts (world).
    pub point: DVec2,
    /// The force on the particle.
    pub force: DVec2,
}

/// A plain-data snapshot of a simulation: what one homogenization pass reads.
///
/// Filling it from a running simulation is a copy of what `dem-core`'s `SimulationView`
/// reports, plus the reference placements recorded at the start of the analysed interval:
///
/// ```text
/// particles[i] = ParticleState {
///     position: view.position(i), angle: view.angle(i),
///     velocity: view.velocity(i), angular_velocity: view.angular_velocity(i),
///     reference_position: reference[i].0, reference_angle: reference[i].1,
///     diameter: view.shape(i).equal_area_diameter(),
/// };
/// for c in view.contacts() {
///     match c.pair {
///         ContactPair::Particles(i, j) => contacts.push(ContactForce {
///             pair: [i, j], point: c.point, force_on_j: c.force }),
///         ContactPair::Wall { particle, .. } => external.push(ExternalForce {
///             particle, point: c.point, force: -c.force }),
///     }
/// }
/// // and one BondForce { pair, force_on_j, torque } per intact bond.
/// ```
///
/// Forces are those of the simulated slab of out-of-plane
/// [`thickness`](Self::thickness) t; stresses are divided by V·t (force per area). With
/// t = 1 they are forces per length.
///
/// ```
/// use dem_homog::{ContactForce, ParticleState, Snapshot};
/// use dem_homog::glam::DVec2;
/// let mut s = Snapshot::default();
/// s.particles.push(ParticleState::at_rest(DVec2::ZERO, 0.0, 1.0));
/// s.particles.push(ParticleState::at_rest(DVec2::X, 0.0, 1.0));
/// s.contacts.push(ContactForce { pair: [0, 1], point: DVec2::new(0.5, 0.0), force_on_j: DVec2::X });
/// assert!(s.validate().is_ok());
/// assert_eq!(s.thickness, 1.0);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Snapshot {
    /// Simulated time of the snapshot (carried into the output).
    pub time: f64,
    /// Out-of-plane thickness t of the slab the forces were computed for (default 1).
    pub thickness: f64,
    /// Every particle, indexed as in the simulation.
    pub particles: Vec<ParticleState>,
    /// The active particle–particle contacts.
    pub contacts: Vec<ContactForce>,
    /// The intact bonds.
    pub bonds: Vec<BondForce>,
    /// Forces from outside the specimen on particles (wall and plate contacts).
    pub external: Vec<ExternalForce>,
}

impl Default for Snapshot {
    fn default() -> Self {
        Self {
            time: 0.0,
            thickness: 1.0,
            particles: Vec::new(),
            contacts: Vec::new(),
            bonds: Vec::new(),
            external: Vec::new(),
        }
    }
}

/// Whether both components of `v` are finite.
fn finite2(v: DVec2) -> bool {
    v.x.is_finite() && v.y.is_finite()
}

/// The error for a number that is not finite: `field` of entry `entry` of `list`.
fn non_finite(list: &'static str, entry: usize, field: &'static str) -> HomogError {
    HomogError::NonFinite { list, entry, field }
}

/// Checks that entry `entry` of `list` refers to one of the `n` particles.
fn check_index(
    list: &'static str,
    entry: usize,
    particle: u32,
    n: usize,
) -> Result<(), HomogError> {
    if particle as usize >= n {
        Err(HomogError::IndexOutOfRange {
            list,
            entry,
            particle,
            count: n,
        })
    } else {
        Ok(())
    }
}

/// Checks that entry `entry` of `list` joins two distinct ones of the `n` particles.
fn check_pair(
    list: &'static str,
    entry: usize,
    [i, j]: [u32; 2],
    n: usize,
) -> Result<(), HomogError> {
    check_index(list, entry, i, n)?;
    check_index(list, entry, j, n)?;
    if i == j {
        return Err(HomogError::SelfInteraction {
            list,
            entry,
            particle: i,
        });
    }
    Ok(())
}

impl Snapshot {
    /// A snapshot of these particles at rest in their reference placement, without
    /// interactions, for t = 1.
    ///
    /// ```
    /// use dem_homog::Snapshot;
    /// use dem_homog::glam::DVec2;
    /// let s = Snapshot::at_rest(&[DVec2::ZERO, DVec2::X], &[1.0, 1.0]).unwrap();
    /// assert_eq!(s.particles.len(), 2);
    /// // The two lists must have the same length.
    /// assert!(Snapshot::at_rest(&[DVec2::ZERO], &[1.0, 1.0]).is_err());
    /// ```
    pub fn at_rest(positions: &[DVec2], diameters: &[f64]) -> Result<Self, HomogError> {
        if positions.len() != diameters.len() {
            return Err(HomogError::LengthMismatch {
                parameter: "diameters",
                expected: positions.len(),
                found: diameters.len(),
            });
        }
        let s = Self {
            particles: positions
                .iter()
                .zip(diameters)
                .map(|(&p, &d)| ParticleState::at_rest(p, 0.0, d))
                .collect(),
            ..Self::default()
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks the snapshot: at least one particle, finite numbers, positive diameters and
    /// thickness, every interaction's particles in range and distinct.
    ///
    /// Every pass calls it first; it costs one sweep over the data.
    ///
    /// ```
    /// use dem_homog::{BondForce, HomogError, Snapshot};
    /// use dem_homog::glam::DVec2;
    /// let mut s = Snapshot::at_rest(&[DVec2::ZERO, DVec2::X], &[1.0, 1.0]).unwrap();
    /// s.bonds.push(BondForce { pair: [0, 5], ..Default::default() });
    /// assert_eq!(s.validate(), Err(HomogError::IndexOutOfRange {
    ///     list: "bonds", entry: 0, particle: 5, count: 2 }));
    /// ```
    pub fn validate(&self) -> Result<(), HomogError> {
        if self.particles.is_empty() {
            return Err(HomogError::EmptySnapshot);
        }
        InvalidValue::positive("Snapshot", "thickness", self.thickness)?;
        self.validate_particles()?;
        self.validate_interactions()
    }

    /// Checks every particle: finite numbers and a positive diameter.
    fn validate_particles(&self) -> Result<(), HomogError> {
        for (i, p) in self.particles.iter().enumerate() {
            let checks = [
                (finite2(p.position), "position"),
                (p.angle.is_finite(), "angle"),
                (finite2(p.velocity), "velocity"),
                (p.angular_velocity.is_finite(), "angular_velocity"),
                (finite2(p.reference_position), "reference_position"),
                (p.reference_angle.is_finite(), "reference_angle"),
            ];
            if let Some((_, field)) = checks.iter().find(|(ok, _)| !ok) {
                return Err(non_finite("particles", i, field));
            }
            if !(p.diameter.is_finite() && p.diameter > 0.0) {
                return Err(HomogError::InvalidDiameter {
                    particle: i,
                    value: p.diameter,
                });
            }
        }
        Ok(())
    }

    /// Checks the contacts, bonds and external forces, in this order: particles in range
    /// and distinct, finite numbers.
    fn validate_interactions(&self) -> Result<(), HomogError> {
        let n = self.particles.len();
        for (e, c) in self.contacts.iter().enumerate() {
            check_pair("contacts", e, c.pair, n)?;
            if !finite2(c.point) {
                return Err(non_finite("contacts", e, "point"));
            }
            if !finite2(c.force_on_j) {
                return Err(non_finite("contacts", e, "force_on_j"));
            }
        }
        for (e, b) in self.bonds.iter().enumerate() {
            check_pair("bonds", e, b.pair, n)?;
            if !finite2(b.force_on_j) {
                return Err(non_finite("bonds", e, "force_on_j"));
            }
            if !(b.torque[0].is_finite() && b.torque[1].is_finite()) {
                return Err(non_finite("bonds", e, "torque"));
            }
        }
        for (e, x) in self.external.iter().enumerate() {
            check_index("external", e, x.particle, n)?;
            if !finite2(x.point) {
                return Err(non_finite("external", e, "point"));
            }
            if !finite2(x.force) {
                return Err(non_finite("external", e, "force"));
            }
        }
        Ok(())
    }

    /// The mean equal-area diameter d̄ of the particles (0 for an empty snapshot).
    ///
    /// ```
    /// use dem_homog::Snapshot;
    /// use dem_homog::glam::DVec2;
    /// let s = Snapshot::at_rest(&[DVec2::ZERO, DVec2::X], &[1.0, 2.0]).unwrap();
    /// assert_eq!(s.mean_diameter(), 1.5);
    /// ```
    pub fn mean_diameter(&self) -> f64 {
        if self.particles.is_empty() {
            return 0.0;
        }
        self.particles.iter().map(|p| p.diameter).sum::<f64>() / self.particles.len() as f64
    }
}
