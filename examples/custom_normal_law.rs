//! A normal contact law of one's own, written outside the library and run in a scene: a
//! linear spring–dashpot on the penetration depth δ = A₀/b₀.
//!
//! ```text
//! cargo run --release --example custom_normal_law
//! ```
//!
//! A [`NormalLaw`] is one struct and one `impl`: the force for this step from the overlap
//! (area A₀, contact line b₀, normal) and the pair (effective mass, thickness), and the
//! energy terms the ledger books. [`NormalForce::spring_dashpot`] applies the no-tension
//! clamp, so the law only says what its spring and its dashpot are. Composed with a
//! tangential law in a [`Composite`], it is a [`ContactLaw`] the simulation is generic
//! over: a missing method or a wrong type is a compile error, never a failure at run
//! time.
//!
//! The scene: a square dropped flat on a floor. For a face contact δ is the exact depth,
//! so the undamped contact lasts half a period of the spring, π·√(M/(t·k)), and gives the
//! energy back; with damping the square leaves slower. The example prints both against
//! the closed form, and its tests check them.

mod common;

use dem_core::contact::{ContactInput, NormalForce};
use dem_core::geom::InvalidValue;
use dem_core::prelude::*;

/// f_n = t·k·δ − c·v_n with δ = A₀/b₀ and c = 2ζ·√(t·k·M_eff): a linear spring of
/// stiffness `k` per unit thickness (N/m² in SI) and a dashpot of damping ratio `zeta`.
#[derive(Clone, Copy, Debug)]
struct DepthSpring {
    k: f64,
    zeta: f64,
}

impl DepthSpring {
    fn new(k: f64, zeta: f64) -> Result<Self, InvalidValue> {
        Ok(Self {
            k: InvalidValue::positive("DepthSpring", "k", k)?,
            zeta: InvalidValue::require(
                "DepthSpring",
                "zeta",
                zeta,
                (0.0..1.0).contains(&zeta),
                "must lie in [0, 1)",
            )?,
        })
    }
}

impl NormalLaw for DepthSpring {
    type State = ();

    fn normal_force(&self, c: &ContactInput<'_>, _: &mut ()) -> NormalForce {
        let b0 = c.overlap.contact_line_length;
        if b0 <= 0.0 {
            return NormalForce::default();
        }
        let depth = c.overlap.area / b0;
        let k = c.thickness * self.k;
        let damping = 2.0 * self.zeta * (k * c.effective_mass).sqrt();
        let v_n = c.normal_velocity();
        NormalForce::spring_dashpot(k * depth, -damping * v_n, v_n, 0.5 * k * depth * depth)
    }

    fn validate(&self) -> Result<(), InvalidValue> {
        Self::new(self.k, self.zeta).map(|_| ())
    }
}

/// Side of the square (m), its density (kg/m³: a mass of 0.1 kg) and the impact speed.
const SIDE: f64 = 0.01;
const DENSITY: f64 = 1000.0;
const SPEED: f64 = 0.1;
/// The spring: ω = √(k/M) = 1000 rad/s.
const K: f64 = 1e5;

/// What one drop gave: the contact duration and the speed after it.
struct Bounce {
    duration: f64,
    rebound: f64,
}

/// Drops the square on the floor with damping ratio `zeta` and measures the bounce.
fn bounce(zeta: f64, dt: f64) -> Result<Bounce, DemError> {
    let square = ConvexPolygon::rectangle(SIDE, SIDE)?;
    let start = Pose::from_position(DVec2::new(0.0, 0.5 * SIDE + 1e-4));
    let mut sim = Simulation::builder(Composite::new(DepthSpring::new(K, zeta)?, Frictionless))
        .particle(Particle::new(square, start, DENSITY).with_velocity(DVec2::new(0.0, -SPEED), 0.0))
        .wall(Wall::half_plane(DVec2::ZERO, DVec2::Y)?)
        .integrator(VelocityVerlet)
        .dt(dt)
        .build()?;
    let (mut first, mut last) = (None, None);
    sim.run(20_000, &mut |s: &Simulation<_, _, _>| {
        if s.contact_count() > 0 {
            first.get_or_insert(s.step_count());
            last = Some(s.step_count());
            Flow::Continue
        } else if last.is_some() {
            Flow::Stop // off the floor again
        } else {
            Flow::Continue
        }
    })?;
    let (first, last) = (first.unwrap_or(0), last.unwrap_or(0));
    Ok(Bounce {
        duration: (last + 1 - first) as f64 * dt,
        rebound: sim.velocity(0).y,
    })
}

fn main() {
    common::cli::main_with(
        "custom_normal_law",
        common::cli::no_options("usage: custom_normal_law"),
        |_: &()| report(),
    );
}

fn report() -> Result<(), DemError> {
    let omega = (K / (DENSITY * SIDE * SIDE)).sqrt();
    println!(
        "a 1 cm square dropped at {SPEED} m/s on a floor, linear spring on δ = A₀/b₀, ω = {omega} 1/s"
    );
    println!(
        "{:>6} {:>14} {:>14} {:>12}",
        "ζ", "contact (ms)", "π/ω (ms)", "e = v'/v"
    );
    for zeta in [0.0, 0.1, 0.3] {
        let b = bounce(zeta, 1e-6)?;
        println!(
            "{zeta:>6} {:>14.4} {:>14.4} {:>12.4}",
            b.duration * 1e3,
            std::f64::consts::PI / omega * 1e3,
            b.rebound / SPEED
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exit speed of the clamped linear spring–dashpot m·ẍ = −k·x − c·ẋ (x the
    /// depth), found independently with a fine RK4 integration: the contact ends when the
    /// total force reaches zero (the dashpot may not pull) or the depth does.
    fn clamped_rebound(zeta: f64) -> f64 {
        let m = DENSITY * SIDE * SIDE;
        let c = 2.0 * zeta * (K * m).sqrt();
        let acc = |x: f64, v: f64| (-K * x - c * v) / m;
        let (mut x, mut v, h) = (0.0f64, SPEED, 1e-9);
        loop {
            let (k1x, k1v) = (v, acc(x, v));
            let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
            let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
            let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            if x <= 0.0 || (v < 0.0 && K * x + c * v <= 0.0) {
                return -v;
            }
        }
    }

    #[test]
    fn undamped_contact_lasts_half_a_period_and_gives_the_energy_back() {
        let b = bounce(0.0, 1e-6).unwrap();
        let half_period = std::f64::consts::PI / (K / (DENSITY * SIDE * SIDE)).sqrt();
        // Measured to one step (1e-6 s of 3.1e-3 s); Verlet's phase error is (ωΔt)²/24.
        assert!(
            (b.duration - half_period).abs() < 2e-6,
            "{} vs {half_period}",
            b.duration
        );
        assert!((b.rebound - SPEED).abs() < 1e-6 * SPEED, "{}", b.rebound);
    }

    #[test]
    fn damped_rebound_matches_the_clamped_spring_dashpot() {
        for zeta in [0.1, 0.3] {
            let b = bounce(zeta, 1e-6).unwrap();
            let expected = clamped_rebound(zeta);
            // Verlet sees the dashpot at the half-step velocity: an O(ωΔt) = 1e-3 error.
            assert!(
                (b.rebound - expected).abs() < 3e-3 * SPEED,
                "ζ = {zeta}: {} vs {expected}",
                b.rebound
            );
            // Below the undamped rebound, above the naive e = exp(−πζ/√(1−ζ²)) that
            // lets the dashpot pull at the end.
            let naive = SPEED * (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
            assert!(
                b.rebound < SPEED && b.rebound > naive,
                "ζ = {zeta}: {}",
                b.rebound
            );
        }
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        assert_eq!(DepthSpring::new(-1.0, 0.0).unwrap_err().name, "k");
        assert_eq!(DepthSpring::new(1.0, 1.5).unwrap_err().name, "zeta");
    }
}
