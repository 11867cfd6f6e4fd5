//! Velocity Verlet, the symplectic second-order reference method.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::{Dof, Integrator};

/// Per-particle state of [`VelocityVerlet`]: the acceleration of the last
/// completed step, needed for the first half kick of the next one.
///
/// ```
/// use dem_integrate::{Dof, Integrator, VelocityVerlet, VerletState};
/// use glam::DVec3;
///
/// let mut state = VerletState::default();
/// VelocityVerlet.initialize(&Dof::default(), &mut state, DVec3::Y);
/// assert_eq!(state, VerletState { a: DVec3::Y });
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VerletState {
    /// Acceleration at the end of the last step.
    pub a: DVec3,
}

/// Velocity Verlet (kick–drift–kick), symplectic and of order 2.
///
/// - `predict`: half kick and drift, v ← v + ½aΔt, q ← q + vΔt;
/// - force pass at the new q;
/// - `correct`: second half kick with the new acceleration, v ← v + ½a′Δt.
///
/// For forces that depend on positions only this is the Störmer–Verlet
/// method: time-reversible, symplectic, global order 2, no energy drift
/// (eq. 7 without damping conserves a modified energy to O(Δt²) for all
/// times).
///
/// **Velocity-dependent forces** (the damping of eq. 5 and 7, friction of
/// eq. 8) are evaluated at the velocity left by `predict`, the half-step
/// velocity v + ½aΔt, not at v(t + Δt). That error of O(Δt) in the force
/// makes the method first-order accurate for damped motion (measured 1.0 by
/// `velocity_verlet_damped_is_first_order` in `tests/harmonic_oscillator.rs`);
/// use [`GearPc5`](crate::GearPc5) where damping matters quantitatively.
///
/// ```
/// use dem_integrate::{Dof, Integrator, VelocityVerlet};
/// use glam::DVec3;
///
/// // One period of ẍ = −x: back to the start within O(Δt²).
/// let vv = VelocityVerlet;
/// let mut dof = Dof::at_rest(DVec3::ONE);
/// let mut state = Default::default();
/// vv.initialize(&dof, &mut state, -dof.q);
/// let n = 1000;
/// let dt = std::f64::consts::TAU / n as f64;
/// for _ in 0..n {
///     vv.step(&mut dof, &mut state, dt, |d| -d.q);
/// }
/// assert!((dof.q - DVec3::ONE).abs().max_element() < 1e-4);
/// ```
///
/// # Stability: ωΔt < 2
///
/// On ẍ = −ω²x, with h = ωΔt and u = v/ω, one step maps (x, u) to
///
/// ```text
/// x' = (1 − h²/2) x + h u
/// u' = −h (1 − h²/4) x + (1 − h²/2) u
/// ```
///
/// The amplification matrix has determinant (1 − h²/2)² + h²(1 − h²/4) = 1
/// (area-preserving: symplectic) and trace 2 − h², so its eigenvalues solve
/// λ² − (2 − h²)λ + 1 = 0. For |2 − h²| < 2, i.e. 0 < h < 2, they are a
/// complex pair on the unit circle, λ = e^{±iθ} with cos θ = 1 − h²/2: the
/// amplitude stays bounded for ever. At h = 2 both are −1 with a Jordan block
/// (linear growth) and for h > 2 one real root is below −1: the step is
/// stable exactly for **ωΔt < 2**. `largest_step_before_blow_up` and
/// `largest_stable_step_spectral` in `tests/harmonic_oscillator.rs` find
/// 2.0000 (to 10⁻⁵) by simulation and by the spectral radius.
///
/// # Stability with damping: ω²Δt² + 2γΔt ≤ 4
///
/// On ẍ = −ω²x − γẋ the force sees the half-step velocity u = v + ½aΔt that `predict`
/// leaves. Between two such half-step velocities one step is x' = x + Δt·u,
/// u' = u + Δt·(−ω²x' − γu); with X = ωx, h = ωΔt and g = γΔt:
///
/// ```text
/// X' = X + h u
/// u' = −h X + (1 − g − h²) u
/// ```
///
/// The matrix has determinant 1 − g and trace 2 − g − h². Both roots of
/// λ² − (2 − g − h²)λ + (1 − g) lie in the unit disc exactly when |1 − g| ≤ 1 and
/// |2 − g − h²| ≤ 2 − g, that is for 0 ≤ g ≤ 2 and **h² + 2g ≤ 4**: without damping
/// ωΔt ≤ 2 as above, with damping alone γΔt ≤ 2, and in between the step
/// Δt = 4/(γ + √(γ² + 4ω²)) ([`stable_step`](Integrator::stable_step)). The stiffness and
/// the damping share one budget: a contact at ωΔt = 1 tolerates γΔt up to 1.5.
///
/// ```
/// use dem_integrate::{Dof, Integrator, VelocityVerlet};
/// use glam::DVec3;
///
/// let amplitude_after = |h: f64| {
///     let vv = VelocityVerlet;
///     let mut dof = Dof::at_rest(DVec3::X);
///     let mut state = Default::default();
///     vv.initialize(&dof, &mut state, -dof.q);
///     for _ in 0..1000 {
///         vv.step(&mut dof, &mut state, h, |d| -d.q);
///     }
///     dof.q.x.abs()
/// };
/// assert!(amplitude_after(1.99) <= 1.0 + 1e-9);
/// assert!(amplitude_after(2.01) > 1e10);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct VelocityVerlet;

impl Integrator for VelocityVerlet {
    type State = VerletState;

    /// Stores `accel` for the first half kick.
    #[inline]
    fn initialize(&self, _dof: &Dof, state: &mut VerletState, accel: DVec3) {
        state.a = accel;
    }

    /// Half kick and drift: v ← v + ½aΔt, q ← q + vΔt.
    #[inline]
    fn predict(&self, dof: &mut Dof, state: &mut VerletState, dt: f64) {
        dof.v += (0.5 * dt) * state.a;
        dof.q += dt * dof.v;
    }

    /// Second half kick v ← v + ½a′Δt; stores a′.
    #[inline]
    fn correct(&self, dof: &mut Dof, state: &mut VerletState, accel: DVec3, dt: f64) {
        dof.v += (0.5 * dt) * accel;
        state.a = accel;
    }

    /// ω²Δt² + 2γΔt ≤ 4 ([`verlet_stable_step`](crate::stability::verlet_stable_step);
    /// derivation in the type docs).
    fn stable_step(&self, omega: f64, damping_rate: f64) -> f64 {
        crate::stability::verlet_stable_step(omega, damping_rate)
    }

    #[inline]
    fn name(&self) -> &'static str {
        "VelocityVerlet"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn types_are_serde() {
        fn assert_serde<T: Serialize + for<'de> Deserialize<'de>>() {}
        assert_serde::<VelocityVerlet>();
        assert_serde::<VerletState>();
        assert_serde::<Dof>();
    }

    /// A quadratic q(t) is followed exactly.
    #[test]
    fn quadratic_is_exact() {
        let g = DVec3::new(0.3, -9.81, 2.0);
        let mut dof = Dof::new(DVec3::new(1.0, 2.0, 3.0), DVec3::new(-1.0, 0.5, 0.0));
        let start = dof;
        let mut state = VerletState::default();
        VelocityVerlet.initialize(&dof, &mut state, g);
        let mut t = 0.0;
        for dt in [0.1, 0.3, 0.01, 0.25] {
            VelocityVerlet.step(&mut dof, &mut state, dt, |_| g);
            t += dt;
            let q = start.q + start.v * t + 0.5 * g * t * t;
            assert!((dof.q - q).abs().max_element() < 1e-14);
            assert!((dof.v - (start.v + g * t)).abs().max_element() < 1e-14);
        }
    }
}
