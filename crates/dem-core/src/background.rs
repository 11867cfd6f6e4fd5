//! Friction of the particles on a background plate (paper Section 3.3, eq. 10): the
//! specimen lies on a plate, as the steel nuts of Section 6.1 lie on a table.

use dem_contact::{PlateForce, PlateFriction, PlateInput, PlateQuadrature};
use dem_geom::{InvalidValue, glam::DVec2};
use dem_integrate::Dof;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::Particle;

/// The pressure σ_b between the particles and the background plate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum PlatePressure {
    /// The particles' own weight under an out-of-plane gravity g: σ_b = ρ·g·t for each
    /// particle.
    Weight {
        /// Gravitational acceleration normal to the plate (m/s² in SI), ≥ 0.
        gravity: f64,
    },
    /// The same pressure under every particle (Pa in SI), ≥ 0.
    Uniform(f64),
}

/// Friction on a background plate: the law of eq. 10 and the pressure it is capped by.
///
/// ```
/// use dem_core::prelude::*;
/// // The steel nuts on their table: E_b = 8.4e2 N/cm³, μ_b = 0.26, their weight.
/// let plate = BackgroundPlate {
///     friction: PlateFriction::new(8.4e8, 0.26).unwrap(),
///     pressure: PlatePressure::Weight { gravity: 9.81 },
/// };
/// let hex = ConvexPolygon::regular(6, 0.0085).unwrap();
/// let mut sim = Simulation::builder(Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless))
///     .particle(Particle::new(hex, Pose::default(), 3300.0).with_thickness(0.005)
///         .with_velocity(DVec2::new(0.05, 0.0), 0.0))
///     .background_plate(plate)
///     .dt(1e-5)
///     .build()
///     .unwrap();
/// sim.run(5_000, &mut ()).unwrap();
/// // Stopped after v₀²/(2 μ_b g) = 0.49 mm.
/// assert!(sim.velocity(0).length() < 1e-3);
/// assert!((sim.position(0).x - 0.05f64.powi(2) / (2.0 * 0.26 * 9.81)).abs() < 2e-5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BackgroundPlate {
    /// The shear stiffness E_b and friction coefficient μ_b of eq. 10.
    pub friction: PlateFriction,
    /// The normal pressure the friction is capped by.
    pub pressure: PlatePressure,
}

impl BackgroundPlate {
    /// Checks the friction law and the pressure.
    pub(crate) fn validate(&self) -> Result<(), InvalidValue> {
        const OWNER: &str = "BackgroundPlate";
        self.friction.validate()?;
        match self.pressure {
            PlatePressure::Weight { gravity } => {
                InvalidValue::non_negative(OWNER, "plate gravity", gravity)?;
            }
            PlatePressure::Uniform(p) => {
                InvalidValue::non_negative(OWNER, "plate pressure", p)?;
            }
        }
        Ok(())
    }
}

/// The per-particle data of the background plate, in contiguous arrays (empty when the
/// scene has none).
///
/// A checkpoint saves all but the quadrature, which loading rebuilds from the shapes.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub(crate) struct PlateContacts {
    pub plate: Option<BackgroundPlate>,
    #[serde(skip)]
    quadrature: Vec<PlateQuadrature>,
    /// Quadrature-point displacements, `stride` per particle.
    state: Vec<DVec2>,
    stride: usize,
    pressure: Vec<f64>,
    pub results: Vec<PlateForce>,
}

impl PlateContacts {
    /// The plate contacts of `particles` on `plate` (checked by the builder).
    pub fn new(plate: Option<BackgroundPlate>, particles: &[Particle]) -> Self {
        let Some(plate) = plate else {
            return Self::default();
        };
        let quadrature: Vec<PlateQuadrature> = particles
            .iter()
            .map(|p| PlateQuadrature::new(&p.shape))
            .collect();
        let stride = quadrature
            .iter()
            .map(PlateQuadrature::len)
            .max()
            .unwrap_or(0);
        let pressure = particles
            .iter()
            .map(|p| match plate.pressure {
                PlatePressure::Weight { gravity } => p.density * gravity * p.thickness,
                PlatePressure::Uniform(s) => s,
            })
            .collect();
        Self {
            plate: Some(plate),
            state: vec![DVec2::ZERO; stride * particles.len()],
            stride,
            pressure,
            results: vec![PlateForce::default(); particles.len()],
            quadrature,
        }
    }

    /// Computes every particle's plate force for the step (in parallel, one result per
    /// particle).
    pub fn update(&mut self, dofs: &[Dof], dt: f64, min_len: usize) {
        let Some(plate) = self.plate else { return };
        if self.stride == 0 {
            return;
        }
        let (quadrature, pressure) = (&self.quadrature, &self.pressure);
        self.results
            .par_iter_mut()
            .zip(self.state.par_chunks_mut(self.stride))
            .enumerate()
            .with_min_len(min_len)
            .for_each(|(i, (res, state))| {
                let d = &dofs[i];
                let (s, c) = d.q.z.sin_cos();
                let input = PlateInput {
                    rotation: DVec2::new(c, s),
                    velocity: d.v.truncate(),
                    angular_velocity: d.v.z,
                    pressure: pressure[i],
                    dt,
                };
                let q = &quadrature[i];
                // Input from a finite state is always valid; a non-finite state gives no
                // force here and is reported by the step's instability check.
                *res = plate
                    .friction
                    .force(q, &input, &mut state[..q.len()])
                    .unwrap_or_default();
            });
    }
}

impl PlateContacts {
    /// Releases particle `i`'s springs (a removal): no force and no energy from then on, as
    /// it stays at rest.
    pub fn release(&mut self, i: usize) {
        if self.plate.is_some() && self.stride > 0 {
            self.state[i * self.stride..(i + 1) * self.stride].fill(DVec2::ZERO);
            self.results[i] = PlateForce::default();
        }
    }

    /// Puts back the springs of `saved`, a copy taken before a force pass that must not
    /// advance them; the results stay.
    pub fn restore_springs(&mut self, saved: Self) {
        self.state = saved.state;
    }
}

impl PlateContacts {
    /// After loading the plate contacts of particles with `shapes`: rebuilds the
    /// quadrature and checks the rest against it (one spring per quadrature point, one
    /// pressure and one result per particle, all finite, pressures ≥ 0).
    pub(crate) fn restore(
        &mut self,
        shapes: &[dem_geom::ConvexPolygon],
    ) -> Result<(), InvalidValue> {
        use crate::checkpoint::{OWNER, finite, length};
        let Some(plate) = self.plate else {
            let empty = self.state.is_empty()
                && self.pressure.is_empty()
                && self.results.is_empty()
                && self.stride == 0;
            return InvalidValue::require(
                OWNER,
                "plate contacts",
                self.state.len() as f64,
                empty,
                "a scene without a plate has none",
            )
            .map(|_| ());
        };
        plate.validate()?;
        self.quadrature = shapes.iter().map(PlateQuadrature::new).collect();
        let stride = self
            .quadrature
            .iter()
            .map(PlateQuadrature::len)
            .max()
            .unwrap_or(0);
        length("plate quadrature stride", self.stride, stride)?;
        length("plate springs", self.state.len(), stride * shapes.len())?;
        length("plate pressures", self.pressure.len(), shapes.len())?;
        length("plate results", self.results.len(), shapes.len())?;
        finite("plate springs", self.state.iter().flat_map(|u| [u.x, u.y]))?;
        for &p in &self.pressure {
            InvalidValue::non_negative(OWNER, "plate pressures", p)?;
        }
        for r in &self.results {
            finite(
                "plate results",
                [r.force.x, r.force.y, r.torque, r.energy, r.friction_power],
            )?;
        }
        Ok(())
    }
}
