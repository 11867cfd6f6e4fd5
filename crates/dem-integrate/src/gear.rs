//! Gear's fifth-order predictor–corrector for second-order equations.

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::{Dof, Integrator};

/// What the forces depend on; selects the corrector coefficient α₀ of
/// [`GearPc5`].
///
/// ```
/// use dem_integrate::{ForceDependence, GearPc5};
///
/// assert_eq!(ForceDependence::default(), ForceDependence::Velocity);
/// assert_eq!(GearPc5::with_dependence(ForceDependence::PositionOnly).alpha()[0], 3.0 / 20.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ForceDependence {
    /// Forces depend on positions and velocities (damping, friction: the DEM
    /// case). α₀ = 3/16.
    #[default]
    Velocity,
    /// Forces depend on positions only. α₀ = 3/20.
    PositionOnly,
}

/// Per-particle state of [`GearPc5`]: the unscaled second to fifth time
/// derivatives of the generalised coordinates (q and its first derivative v
/// live in the [`Dof`]).
///
/// Between steps the fields hold the corrected values at the current time;
/// between [`predict`](Integrator::predict) and
/// [`correct`](Integrator::correct) they hold the predicted ones. Storing
/// unscaled derivatives (rather than the scaled rₖ = Δtᵏ/k! dᵏq/dtᵏ) makes a
/// change of Δt between steps harmless.
///
/// [`Integrator::initialize`] sets `a` and zeroes the rest. When the higher
/// derivatives at t = 0 are known and not zero (the motion is smooth and the
/// start is not at rest or in free flight), set them directly: a wrong
/// initial jerk costs the method its order (see [`GearPc5`], "Starting
/// values").
///
/// ```
/// use dem_integrate::{Dof, GearPc5, GearState, Integrator};
/// use glam::DVec3;
///
/// // ẍ = −x from x = 1, ẋ = 0: a = −1, j = 0, s = 1, c = 0.
/// let state = GearState::new(-DVec3::X, DVec3::ZERO, DVec3::X, DVec3::ZERO);
/// let mut zeroed = GearState::default();
/// GearPc5::new().initialize(&Dof::at_rest(DVec3::X), &mut zeroed, -DVec3::X);
/// assert_eq!(zeroed.a, state.a);
/// assert_eq!(zeroed.s, DVec3::ZERO);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GearState {
    /// Acceleration d²q/dt².
    pub a: DVec3,
    /// Jerk d³q/dt³.
    pub j: DVec3,
    /// Snap d⁴q/dt⁴.
    pub s: DVec3,
    /// Crackle d⁵q/dt⁵.
    pub c: DVec3,
}

impl GearState {
    /// The state from the second to fifth derivatives.
    ///
    /// ```
    /// use dem_integrate::GearState;
    /// use glam::DVec3;
    ///
    /// let st = GearState::new(DVec3::X, DVec3::Y, DVec3::Z, DVec3::ONE);
    /// assert_eq!(st.c, DVec3::ONE);
    /// ```
    #[inline]
    pub const fn new(a: DVec3, j: DVec3, s: DVec3, c: DVec3) -> Self {
        Self { a, j, s, c }
    }
}

/// Gear's fifth-order predictor–corrector for second-order equations
/// ẍ = a(x, ẋ): six values per degree of freedom (q, v and the second to fifth
/// derivatives), a Taylor predictor and **one** corrector step, one force
/// evaluation per step.
///
/// # Algorithm
///
/// With the scaled derivatives rₖ = Δtᵏ/k! · dᵏq/dtᵏ, k = 0…5:
///
/// - predictor (Taylor polynomial of degree 5, the Pascal-triangle matrix):
///   rᵢᵖ = Σₖ₌ᵢ⁵ C(k, i) rₖ;
/// - force pass at the predicted q, v: a = M⁻¹(f + f̂);
/// - corrector: Δ = (a − aᵖ) Δt²/2 and rₖ = rₖᵖ + αₖ Δ, with
///
/// α = (α₀, 251/360, 1, 11/18, 1/6, 1/60), α₀ = 3/16 for velocity-dependent
/// forces (the DEM case and the default), α₀ = 3/20 for forces depending on
/// positions only.
///
/// These are the corrector coefficients for second-order equations with six
/// values ("q = 5") of M. P. Allen and D. J. Tildesley, *Computer Simulation
/// of Liquids*, Oxford 1987, Appendix E (Table E.2), after C. W. Gear,
/// *Numerical Initial Value Problems in Ordinary Differential Equations*,
/// Prentice-Hall 1971. The state keeps the unscaled derivatives
/// ([`GearState`]), so the update reads, with δa = a − aᵖ:
/// q += α₀ δa Δt²/2, v += α₁ δa Δt/2, a = aᵖ + δa, j += 3α₃ δa/Δt,
/// s += 12α₄ δa/Δt², c += 60α₅ δa/Δt³.
///
/// ```
/// use dem_integrate::{Dof, GearPc5, Integrator};
/// use glam::DVec3;
///
/// // ẍ = −ω²x with ω = (1, 2, 3): the third component is the rotation.
/// let omega2 = DVec3::new(1.0, 4.0, 9.0);
/// let gear = GearPc5::new();
/// let mut dof = Dof::at_rest(DVec3::ONE);
/// let mut state = Default::default();
/// gear.initialize(&dof, &mut state, -omega2 * dof.q);
/// let dt = 1.0e-3;
/// for _ in 0..1000 {
///     gear.step(&mut dof, &mut state, dt, |d| -omega2 * d.q);
/// }
/// let exact = DVec3::new(1.0f64.cos(), 2.0f64.cos(), 3.0f64.cos());
/// assert!((dof.q - exact).abs().max_element() < 1e-9);
/// ```
///
/// # Order of accuracy
///
/// The global error is O(Δt⁵): `convergence_order_undamped` and
/// `convergence_order_damped` in `tests/harmonic_oscillator.rs` measure
/// orders 5.00–5.10 (q and v, ωΔt from 0.01 to 0.09) on ẍ = −ω²x and on the
/// damped oscillator. Why:
///
/// 1. *Local error O(Δt⁶).* If q(t) is a polynomial of degree ≤ 5 and the six
///    values are exact, the Taylor predictor is exact, so aᵖ is the true
///    acceleration, Δ = 0 and the corrector keeps the exact values. For a
///    general smooth solution one step from exact values therefore errs by
///    O(Δt⁶) in every rₖ: for q⁽⁶⁾ ≠ 0 the error vector is
///    e = (15α₀ − 1, 107/24, 0, −65/6, −25/2, −23/4) · Δt⁶q⁽⁶⁾/720.
/// 2. *Accumulation.* For a second-order equation a local velocity error is
///    integrated once more into the position, which would cost two orders
///    instead of one. At Δt → 0 the one-step matrix M₀ = (I − α e₂ᵀ)P has the
///    characteristic polynomial λ⁴(λ − 1)²: the four parasitic roots are 0
///    (a perturbation of the higher derivatives is gone after four steps) and
///    the double root 1 is the free particle's drift. A perturbation δr leaves
///    behind a lasting velocity offset (ℓᵥ·δr)/Δt and position offset ℓ_q·δr
///    with ℓᵥ = (0, 1, 1, 1/2, 0, −1/6) and ℓ_q = (1, 0, −1/6, 0, 1/10, 9 − 60α₀).
///    For the local error, ℓᵥ·e = 0: the O(Δt⁶) error leaves no velocity
///    offset, so over N = T/Δt steps the position error is N·O(Δt⁶) from
///    ℓ_q·e plus N²·O(Δt⁷) from the velocity offsets of the next order, i.e.
///    O(Δt⁵).
/// 3. *Position-only forces.* ℓ_q·e = (360α₀ − 54)·Δt⁶q⁽⁶⁾/720 vanishes for
///    α₀ = 3/20: for ẍ = f(x) that choice is of order 6 in q (measured
///    5.99–6.00), its velocity stays of order 5 (measured 5.3–5.8 at
///    ωΔt = 0.02…0.18, falling towards 5). With velocity-dependent forces the
///    predicted velocity errs by O(Δt⁵), so Δ errs by O(Δt⁷) ∂a/∂v, whose
///    velocity offset ℓᵥ·α = 2 does not vanish for any α₀: both choices are of
///    order 5 (measured 5.0 for both).
///
/// 3/16 is **not** more accurate than 3/20 with velocity-dependent forces: on
/// the damped oscillator (`convergence_order_damped`) the errors of the two
/// differ by −2 … +7 % at ζ = 0.2 and 0.5, and those of 3/16 are up to 36 %
/// larger in q at ζ = 0.05 (near the undamped limit, where 3/20 gains an
/// order). What 3/16 buys is
/// stability without damping (next section): its spectral radius stays
/// below 1 at small steps, where 3/20's is above 1 — which matters for long
/// runs with weak or no damping, such as energy checks of eq. 7.
///
/// # Starting values
///
/// [`Integrator::initialize`] knows only a(0) and sets j = s = c = 0. By the
/// offsets above, a wrong initial jerk δj leaves a velocity error
/// δj Δt²/12 for the whole run (global order 2: `zero_start_costs_order`
/// checks the predicted offset), a wrong snap δs a position error δs Δt⁴/240,
/// a wrong crackle δc a velocity error −δc Δt⁴/720. The usual DEM starts —
/// at rest, or in free flight under gravity — have j = s = c = 0 exactly. If
/// a smooth start with known derivatives matters, fill the [`GearState`]
/// yourself. (Contact onsets are not smooth anyway: the damping force jumps
/// when a contact opens, and the order is recovered only between events.)
///
/// # Stability
///
/// On ẍ = −ω²x (h = ωΔt) the one-step matrix is M(h) = (I + α cᵀ)P with
/// cᵀ = (−h²/2, 0, −1, 0, 0, 0). Its largest roots are the principal pair
/// near e^{±ih}; `largest_stable_step_spectral` finds:
///
/// - α₀ = 3/16: |λ| − 1 ≈ −0.009 h⁶ at small h (a slight numerical damping),
///   |λ| = 1 at **h = 0.3130**, weak growth beyond (|λ| − 1 = 4·10⁻⁷ at
///   h = 0.32, 2·10⁻⁵ at h = 0.4), so over 10⁴ periods the amplitude grows 10×
///   only from h = 0.386 on;
/// - α₀ = 3/20: |λ| − 1 ≈ +0.07 h⁸ for every h > 0 (checked for h ≥ 0.1,
///   where f64 resolves it; the h⁸ law continues below), no stable step;
///   the growth is slow at small steps (an e-fold in about 1/(0.07 h⁸) steps:
///   10⁹ at h = 0.1), 10× within 10⁴ periods from h = 0.343 on.
///
/// With damping ẍ = −ω²x − 2ζωẋ (the force sees the predicted velocity) the
/// largest step with |λ| ≤ 1 is (`largest_stable_step_damped_spectral`):
///
/// | ζ | 0 | 0.01 | 0.1 | 0.3 | 0.5 | 1 |
/// | --- | --- | --- | --- | --- | --- | --- |
/// | α₀ = 3/16 | 0.3130 | 0.7608 | 0.4986 | 0.2463 | 0.1570 | 0.0808 |
/// | α₀ = 3/20 | — | 0.7981 | 0.5126 | 0.2484 | 0.1576 | 0.0809 |
///
/// For ζ ≥ 0.3 the limits are ζωΔt ≈ 0.074–0.081: strong damping, not the
/// stiffness, limits the step. The paper's γₙ = 10⁵ s⁻¹ (eq. 5, 2ζω = γₙ)
/// with Δt = 10⁻⁶ s gives ζωΔt = 0.05 for one pair, inside these limits; the most
/// damped mode of a dense pack, about six such contacts on a particle, has
/// γΔt ≈ 0.30 and is not. [`GearPc5Damped`](crate::GearPc5Damped) is stable there
/// (the crate docs, "Gear with strong damping").
///
/// # Changing Δt
///
/// The derivatives are stored unscaled, so a new Δt is a rescaling of the
/// scaled values rₖ by (Δt′/Δt)ᵏ, Gear's standard step-size change; no
/// restart is needed. A single change costs nothing measurable: halving Δt
/// half-way ends with the mean of the errors of the two constant-step runs,
/// within 3 % (`changing_step_keeps_gear_consistent`). Each change does leave
/// a velocity offset of O(Δt⁵), though, because the fixed-step values of the
/// higher derivatives carry an O(Δt⁶) bias that depends on Δt and does not
/// rescale into the new step's bias. Changing Δt on a fixed fraction of the
/// steps therefore lowers the global order to 4 (measured 3.97–4.00 with
/// the pattern Δt, Δt, Δt/2): adapt the step rarely, not every step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct GearPc5 {
    dependence: ForceDependence,
}

impl GearPc5 {
    /// Corrector coefficients α for velocity-dependent forces (α₀ = 3/16).
    pub const ALPHA_VELOCITY: [f64; 6] = [
        3.0 / 16.0,
        251.0 / 360.0,
        1.0,
        11.0 / 18.0,
        1.0 / 6.0,
        1.0 / 60.0,
    ];

    /// Corrector coefficients α for forces depending on positions only
    /// (α₀ = 3/20).
    pub const ALPHA_POSITION_ONLY: [f64; 6] = [
        3.0 / 20.0,
        251.0 / 360.0,
        1.0,
        11.0 / 18.0,
        1.0 / 6.0,
        1.0 / 60.0,
    ];

    /// The default: α₀ = 3/16, for velocity-dependent forces (the DEM case).
    ///
    /// ```
    /// use dem_integrate::GearPc5;
    ///
    /// assert_eq!(GearPc5::new(), GearPc5::default());
    /// assert_eq!(GearPc5::new().alpha()[0], 3.0 / 16.0);
    /// ```
    #[inline]
    pub const fn new() -> Self {
        Self::with_dependence(ForceDependence::Velocity)
    }

    /// α₀ = 3/20, for forces that depend on positions only (one order more
    /// accurate in q there, but without a stable step on the undamped
    /// oscillator; see the type docs).
    ///
    /// ```
    /// use dem_integrate::{ForceDependence, GearPc5};
    ///
    /// let gear = GearPc5::position_only();
    /// assert_eq!(gear.dependence(), ForceDependence::PositionOnly);
    /// assert_eq!(gear.alpha()[0], 3.0 / 20.0);
    /// ```
    #[inline]
    pub const fn position_only() -> Self {
        Self::with_dependence(ForceDependence::PositionOnly)
    }

    /// The variant for the given force dependence.
    ///
    /// ```
    /// use dem_integrate::{ForceDependence, GearPc5};
    ///
    /// assert_eq!(GearPc5::with_dependence(ForceDependence::Velocity), GearPc5::new());
    /// ```
    #[inline]
    pub const fn with_dependence(dependence: ForceDependence) -> Self {
        Self { dependence }
    }

    /// The force dependence this corrector is tuned for.
    ///
    /// ```
    /// use dem_integrate::{ForceDependence, GearPc5};
    ///
    /// assert_eq!(GearPc5::new().dependence(), ForceDependence::Velocity);
    /// ```
    #[inline]
    pub const fn dependence(&self) -> ForceDependence {
        self.dependence
    }

    /// The corrector coefficients (α₀, …, α₅) on the scaled derivatives.
    ///
    /// ```
    /// use dem_integrate::GearPc5;
    ///
    /// let alpha = GearPc5::new().alpha();
    /// assert_eq!(alpha[1], 251.0 / 360.0);
    /// assert_eq!(alpha[2], 1.0);
    /// ```
    #[inline]
    pub const fn alpha(&self) -> [f64; 6] {
        match self.dependence {
            ForceDependence::Velocity => Self::ALPHA_VELOCITY,
            ForceDependence::PositionOnly => Self::ALPHA_POSITION_ONLY,
        }
    }
}

impl Integrator for GearPc5 {
    type State = GearState;

    /// Sets a = `accel` and j = s = c = 0.
    #[inline]
    fn initialize(&self, _dof: &Dof, state: &mut GearState, accel: DVec3) {
        *state = GearState {
            a: accel,
            ..GearState::default()
        };
    }

    /// Taylor predictor of degree 5 for q, v, a, j, s (c is kept).
    #[inline]
    fn predict(&self, dof: &mut Dof, state: &mut GearState, dt: f64) {
        let h = dt;
        let GearState { a, j, s, c } = *state;
        // Horner forms of Σ hᵏ/k! dᵏ⁺ⁱq, the unscaled Pascal triangle.
        dof.q += h * (dof.v + h / 2.0 * (a + h / 3.0 * (j + h / 4.0 * (s + h / 5.0 * c))));
        dof.v += h * (a + h / 2.0 * (j + h / 3.0 * (s + h / 4.0 * c)));
        state.a = a + h * (j + h / 2.0 * (s + h / 3.0 * c));
        state.j = j + h * (s + h / 2.0 * c);
        state.s = s + h * c;
    }

    /// One corrector step with δa = `accel` − aᵖ.
    #[inline]
    fn correct(&self, dof: &mut Dof, state: &mut GearState, accel: DVec3, dt: f64) {
        let alpha = self.alpha();
        let h = dt;
        let da = accel - state.a;
        dof.q += (alpha[0] * h * h / 2.0) * da;
        dof.v += (alpha[1] * h / 2.0) * da;
        // α₂ = 1: the corrected acceleration is the computed one.
        state.a = accel;
        state.j += (3.0 * alpha[3] / h) * da;
        state.s += (12.0 * alpha[4] / (h * h)) * da;
        state.c += (60.0 * alpha[5] / (h * h * h)) * da;
    }

    /// From the spectral radius of the one-step matrix
    /// ([`gear_spectral_step`](crate::stability::gear_spectral_step)).
    fn stable_step(&self, omega: f64, damping_rate: f64) -> f64 {
        crate::stability::gear_spectral_step(self.alpha(), omega, damping_rate)
    }

    #[inline]
    fn name(&self) -> &'static str {
        "GearPc5"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A polynomial of degree 5 is followed exactly, whatever Δt: the
    /// predictor is exact and the corrector then sees no discrepancy.
    #[test]
    fn quintic_is_exact() {
        // q(t) = t⁵ in every component, started at t = 1.
        let p = |t: f64| DVec3::splat(t.powi(5));
        let dp = |t: f64| DVec3::splat(5.0 * t.powi(4));
        let d2 = |t: f64| 20.0 * t.powi(3);
        let d3 = |t: f64| 60.0 * t * t;
        let d4 = |t: f64| 120.0 * t;
        for gear in [GearPc5::new(), GearPc5::position_only()] {
            let mut t = 1.0;
            let mut dof = Dof::new(p(t), dp(t));
            let mut state = GearState::new(
                DVec3::splat(d2(t)),
                DVec3::splat(d3(t)),
                DVec3::splat(d4(t)),
                DVec3::splat(120.0),
            );
            // Decreasing steps: the round-off that the corrector amplifies by
            // 1/Δt³ in c then never meets a larger step.
            for dt in [0.3, 0.2, 0.1, 0.05, 0.01] {
                gear.predict(&mut dof, &mut state, dt);
                t += dt;
                gear.correct(&mut dof, &mut state, DVec3::splat(d2(t)), dt);
                let scale = p(t).x;
                assert!((dof.q - p(t)).abs().max_element() < 1e-13 * scale);
                assert!((dof.v - dp(t)).abs().max_element() < 1e-13 * scale);
                // The corrector divides the round-off of a (≈ 10⁻¹⁶|a|) by
                // Δt for j and by Δt³ for c.
                let round_off = 1e-14 * d2(t);
                assert!((state.j.x - d3(t)).abs() < round_off / dt);
                assert!((state.c.x - 120.0).abs() < round_off / (dt * dt * dt));
            }
        }
    }

    #[test]
    fn types_are_serde() {
        fn assert_serde<T: Serialize + for<'de> Deserialize<'de>>() {}
        assert_serde::<GearPc5>();
        assert_serde::<GearState>();
        assert_serde::<ForceDependence>();
    }
}
