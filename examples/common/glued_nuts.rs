//! The glued steel nuts of Section 6.2.2 as `examples/glued_nuts.rs` builds them: shared
//! with `tests/scene_pairs.rs`, which runs `scenes/glued_nuts.toml` through the `dem`
//! runner beside this builder and asks for the same bits.

use dem_core::SimulationBuilder;
use dem_core::bonds_from_adjacency;
use dem_core::cohesion::{DamageBeam, DamageBeamParameters};
use dem_core::mesh::{Specimen, glued_nut_specimen};
use dem_core::prelude::*;

/// Thickness of a nut (m): an M8 nut is 6.5 mm high.
pub const THICKNESS: f64 = 6.5e-3;
/// Density of the nuts (kg/m³), the paper's 3.3 g/cm³.
pub const DENSITY: f64 = 3300.0;
/// The paper's time step (s).
pub const DT: f64 = 1e-4;

/// Eq. 7 with eq. 9, the contact law of the nuts.
pub type Law = Composite<FengOwen, CoulombSpring>;

/// The specimen, its loaded groups and the simulation ready to build.
pub struct GluedNuts<I: Integrator> {
    /// The simulation with everything set but the checks of `build`.
    pub builder: SimulationBuilder<Law, DamageBeam, I>,
    /// The 22 nuts.
    pub specimen: Specimen,
    /// The upper row, pushed down.
    pub top: Vec<u32>,
    /// The lower row, held vertically.
    pub bottom: Vec<u32>,
}

/// The 22 glued nuts: eq. 7 with E_n = 1e10 N/m⁴ and damping `damping` (1/s), eq. 9 with
/// E_t = 2.9e6 Pa and μ_t = 0.29, damage beams with `glue` on every shared edge, the lower
/// row held vertically and the upper row pushed down at `speed` (m/s), both free sideways
/// and in rotation, no gravity, Δt = [`DT`].
pub fn glued_nuts<I: Integrator>(
    glue: DamageBeamParameters,
    damping: f64,
    speed: f64,
    integrator: I,
) -> Result<GluedNuts<I>, DemError> {
    let specimen = glued_nut_specimen()?;
    let model = DamageBeam::new(glue);
    let bonds = bonds_from_adjacency(&model, &specimen, THICKNESS)?;
    let top = specimen.require_group("top")?.to_vec();
    let bottom = specimen.require_group("bottom")?.to_vec();
    let law: Law = Composite::new(
        FengOwen::new(1e10, damping)?,
        CoulombSpring::new(2.9e6, 0.29)?,
    );
    let particles = specimen
        .cells()
        .iter()
        .map(|c| Particle::new(c.polygon.clone(), c.pose(), DENSITY).with_thickness(THICKNESS));
    let builder = Simulation::builder(law)
        .particles(particles)
        .motion(&bottom, push(0.0))
        .motion(&top, push(speed))
        .cohesion(model, bonds)
        .integrator(integrator)
        .dt(DT);
    Ok(GluedNuts {
        builder,
        specimen,
        top,
        bottom,
    })
}

/// A row's motion: down at `v` (m/s), sideways and rotation free.
pub fn push(v: f64) -> Motion {
    Motion::Partial {
        x: None,
        y: Some(-v),
        rotation: None,
    }
}
