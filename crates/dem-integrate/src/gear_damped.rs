//! Gear's predictor–corrector with the force pass seeing the Euler velocity v + aΔt:
//! stable with strong damping.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::{Dof, GearPc5, GearState, Integrator};

/// Per-particle state of [`GearPc5Damped`]: the [`GearState`] of the corrector and, between
/// [`predict`](Integrator::predict) and [`correct`](Integrator::correct), the quintic
/// prediction of the velocity (the [`Dof`] then holds the Euler velocity the forces see).
///
/// ```
/// use dem_integrate::{Dof, GearDampedState, GearPc5Damped, Integrator};
/// use glam::DVec3;
///
/// let mut state = GearDampedState::default();
/// GearPc5Damped.initialize(&Dof::default(), &mut state, DVec3::Y);
/// assert_eq!(state.gear.a, DVec3::Y);
/// assert_eq!(state.predicted_v, DVec3::ZERO);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GearDampedState {
    /// The second to fifth derivatives, as for [`GearPc5`].
    pub gear: GearState,
    /// The quintic prediction of v(t + Δt), kept from `predict` to `correct`.
    pub predicted_v: DVec3,
}

/// [`GearPc5`] (α₀ = 3/16, one corrector step) whose force pass sees the Euler velocity
/// v(t) + a(t)Δt instead of the quintic prediction of v(t + Δt): stable with the strong
/// damping of the paper's dense packs, at the price of second-order accuracy for
/// velocity-dependent forces (fifth order, and bit for bit [`GearPc5`], for forces that
/// depend on positions only).
///
/// # Why
///
/// With the force at the predicted velocity, Gear's corrector is stable for damping alone
/// only while γΔt < 0.163 (γ the damping rate of the mode). A particle in a dense pack
/// carries about six contacts, each a dashpot M_eff·γₙ of eq. 5 or 7 (M_eff = m/2 for
/// equal particles), so its most damped mode has γ ≈ 6·γₙ/2 = 3γₙ: with the paper's
/// γₙ = 10⁵ 1/s and Δt = 10⁻⁶ s that is γΔt ≈ 0.30, beyond the limit (one pair alone,
/// γΔt = 0.10, is inside it). The quintic velocity prediction extrapolates the
/// higher derivatives, which the corrector has just filled with the damping force's
/// own jumps; the damping feeds on itself. Seeing a lower-order prediction of the
/// velocity removes that feedback.
///
/// # What the force pass sees, and what it costs
///
/// The one-step matrix of the test equation ẍ = −ω²x − γẋ with the force seeing the
/// velocity Σₖ wₖ rₖ/Δt (rₖ = Δtᵏ/k!·q⁽ᵏ⁾ at the start of the step) is
/// M = P + α(c_qᵀP − (γΔt/2)wᵀ) ([`gear_spectral_step_seeing`]). Its spectral radius
/// gives, for the candidates (`gear_velocity_candidates` in `tests/gear_damped.rs`
/// recomputes the table):
///
/// | velocity the force sees | w | order with damping | largest γΔt, damping alone | largest ωΔt at ζ = 0.1 / 0.5 / 1 |
/// | --- | --- | --- | --- | --- |
/// | quintic prediction ([`GearPc5`]) | (0, 1, 2, 3, 4, 5) | 5 | 0.163 | 0.499 / 0.157 / 0.081 |
/// | v + aΔt + jΔt²/2 | (0, 1, 2, 3, 0, 0) | 3 | 0.264 | 0.593 / 0.240 / 0.129 |
/// | **v + aΔt (this type)** | (0, 1, 2, 0, 0, 0) | 2 | **1.314** | 0.770 / 0.667 / 0.559 |
/// | v + aΔt/2 (Verlet's half step) | (0, 1, 1, 0, 0, 0) | 1 | 1.436 | 0.802 / 0.813 / 0.828 |
/// | v(t), the last corrected velocity | (0, 1, 0, 0, 0, 0) | 1 | 1.372 | 0.834 / 0.991 / 0.642 |
///
/// (ζ = γ/2ω; undamped every row is stable to ωΔt = 0.3130.) The Euler velocity is the
/// most accurate choice that keeps damping stable up to γΔt > 1: 8 times GearPc5's
/// limit, about 4 times the paper's densest mode. The next order (with the jerk) is
/// already back at 0.26.
///
/// Its error: the force sees v(t + Δt) − ½Δt²·x⃛ + O(Δt³), so the method integrates, to
/// O(Δt³), the modified equation ẍ = −ω²x − γ(ẋ − ½Δt²·x⃛). For a mode e^{λt} the root
/// moves by δλ = ½γΔt²·λ³/(2λ + γ): global order 2, with the error constant that
/// `damped_error_is_the_modified_equation` in `tests/gear_damped.rs` checks against the
/// runs (to 0.1 % of the error at ωΔt = 0.04). On ẍ = −x − 0.4ẋ (ζ = 0.2, ω = 1 1/s)
/// from x = 1 m, ẋ = 0.3 m/s, the largest error in x (m) over t = 10 s is
///
/// | Δt (s) | [`GearPc5`] | `GearPc5Damped` | [`VelocityVerlet`](crate::VelocityVerlet) |
/// | --- | --- | --- | --- |
/// | 0.04 | 1.3e-8 | 3.4e-4 | 8.7e-3 |
/// | 0.02 | 4.2e-10 | 8.5e-5 | 4.3e-3 |
/// | 0.01 | 1.3e-11 | 2.1e-5 | 2.2e-3 |
///
/// (`damped_accuracy_against_gear_and_verlet`): second order, between Gear's fifth and
/// Verlet's first (Verlet, too, sees a velocity half a step old). For DEM contacts, whose
/// onsets are not smooth anyway, that is usually enough; where damping does not
/// limit the step, [`GearPc5`] is the more accurate.
///
/// ```
/// use dem_integrate::{Dof, GearPc5, GearPc5Damped, Integrator};
/// use glam::DVec3;
///
/// // Damping alone at γΔt = 0.3, a pack's most damped mode at the paper's Δt:
/// // ẍ = −γẋ with γ = 0.3 1/s and Δt = 1 s.
/// let accel = |d: &Dof| -0.3 * d.v;
/// let start = Dof::new(DVec3::ZERO, DVec3::X);
/// let (mut damped, mut gear) = (start, start);
/// let (mut sd, mut sg) = (Default::default(), Default::default());
/// GearPc5Damped.initialize(&damped, &mut sd, accel(&damped));
/// GearPc5::new().initialize(&gear, &mut sg, accel(&gear));
/// for _ in 0..200 {
///     GearPc5Damped.step(&mut damped, &mut sd, 1.0, accel);
///     GearPc5::new().step(&mut gear, &mut sg, 1.0, accel);
/// }
/// assert!(damped.v.x.abs() < 1e-20); // e^{−60} ≈ 1e-26 in exact arithmetic
/// assert!(gear.v.x.abs() > 1.0); // GearPc5 grows
/// ```
///
/// # Stability
///
/// [`stable_step`](Integrator::stable_step) is the largest step with spectral radius ≤ 1
/// ([`gear_spectral_step_seeing`] with [`SEES_EULER_VELOCITY`]): ωΔt ≤ 0.3130 undamped
/// (the same matrix as [`GearPc5`]'s), γΔt ≤ 1.314 for damping alone. A simulation's step
/// estimate asks it for the scene's stiffest and most damped mode like any integrator.
///
/// # How it fits the two phases
///
/// `predict` runs [`GearPc5`]'s predictor, keeps its velocity in the state and leaves the
/// Euler velocity v + aΔt (with the acceleration of the last step) in the [`Dof`]: the
/// force pass sees it. `correct` puts the quintic prediction back and runs [`GearPc5`]'s
/// corrector. Between the two phases the [`Dof`]'s velocity is therefore not the predicted
/// one; prescribed components, which receive no acceleration, keep their velocity in
/// both.
///
/// [`gear_spectral_step_seeing`]: crate::stability::gear_spectral_step_seeing
/// [`SEES_EULER_VELOCITY`]: crate::stability::SEES_EULER_VELOCITY
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct GearPc5Damped;

impl Integrator for GearPc5Damped {
    type State = GearDampedState;

    /// Sets a = `accel` and j = s = c = 0, as [`GearPc5`].
    #[inline]
    fn initialize(&self, dof: &Dof, state: &mut GearDampedState, accel: DVec3) {
        GearPc5::new().initialize(dof, &mut state.gear, accel);
        state.predicted_v = dof.v;
    }

    /// [`GearPc5`]'s predictor; the [`Dof`] is left with the Euler velocity v + aΔt.
    #[inline]
    fn predict(&self, dof: &mut Dof, state: &mut GearDampedState, dt: f64) {
        let euler = dof.v + dt * state.gear.a;
        GearPc5::new().predict(dof, &mut state.gear, dt);
        state.predicted_v = dof.v;
        dof.v = euler;
    }

    /// The quintic velocity prediction restored, then [`GearPc5`]'s corrector.
    #[inline]
    fn correct(&self, dof: &mut Dof, state: &mut GearDampedState, accel: DVec3, dt: f64) {
        dof.v = state.predicted_v;
        GearPc5::new().correct(dof, &mut state.gear, accel, dt);
    }

    /// From the spectral radius of the one-step matrix
    /// ([`gear_spectral_step_seeing`](crate::stability::gear_spectral_step_seeing)).
    fn stable_step(&self, omega: f64, damping_rate: f64) -> f64 {
        crate::stability::gear_spectral_step_seeing(
            GearPc5::ALPHA_VELOCITY,
            crate::stability::SEES_EULER_VELOCITY,
            omega,
            damping_rate,
        )
    }

    #[inline]
    fn name(&self) -> &'static str {
        "GearPc5Damped"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn types_are_serde() {
        fn assert_serde<T: Serialize + for<'de> Deserialize<'de>>() {}
        assert_serde::<GearPc5Damped>();
        assert_serde::<GearDampedState>();
    }

    /// Forces of the positions alone do not see the velocity: the same bits as GearPc5.
    #[test]
    fn position_only_forces_are_gear_bit_for_bit() {
        let accel = |d: &Dof| -DVec3::new(1.0, 4.0, 9.0) * d.q;
        let start = Dof::new(DVec3::ONE, DVec3::new(0.5, -0.2, 0.0));
        let (mut a, mut b) = (start, start);
        let (mut sa, mut sb) = (GearState::default(), GearDampedState::default());
        GearPc5::new().initialize(&a, &mut sa, accel(&a));
        GearPc5Damped.initialize(&b, &mut sb, accel(&b));
        for _ in 0..1000 {
            GearPc5::new().step(&mut a, &mut sa, 0.01, accel);
            GearPc5Damped.step(&mut b, &mut sb, 0.01, accel);
        }
        assert_eq!(a, b);
        assert_eq!(sa, sb.gear);
    }

    /// Between the phases the Dof holds v + aΔt; after `correct`, Gear's velocity.
    #[test]
    fn the_force_pass_sees_the_euler_velocity() {
        let g = DVec3::new(0.0, -10.0, 2.0);
        let mut dof = Dof::new(DVec3::ZERO, DVec3::new(1.0, 2.0, 3.0));
        let mut state = GearDampedState::default();
        GearPc5Damped.initialize(&dof, &mut state, g);
        let dt = 0.1;
        GearPc5Damped.predict(&mut dof, &mut state, dt);
        assert_eq!(dof.v, DVec3::new(1.0, 2.0, 3.0) + dt * g);
        GearPc5Damped.correct(&mut dof, &mut state, g, dt);
        // A constant acceleration: Gear is exact, v = v₀ + gΔt as well.
        assert!((dof.v - (DVec3::new(1.0, 2.0, 3.0) + dt * g)).length() < 1e-14);
    }
}
