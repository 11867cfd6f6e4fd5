//! How large a step an integrator takes before it becomes unstable.
//!
//! A DEM scene linearised about its current state is a set of coupled damped oscillators,
//! M ẍ = −K x − C ẋ. Each of its modes behaves like the scalar test equation
//!
//! ```text
//! ẍ = −ω² x − γ ẋ        (ω² = k/m, γ = c/m)
//! ```
//!
//! with the force evaluated where the integrator evaluates it (the predicted position and
//! velocity), so the largest stable step of a scene is set by the largest ω and γ among
//! its modes. [`Integrator::stable_step`] answers that for
//! one (ω, γ):
//!
//! * [`VelocityVerlet`](crate::VelocityVerlet) in closed form, **ω²Δt² + 2γΔt ≤ 4**
//!   (derived in its docs);
//! * [`GearPc5`](crate::GearPc5) from the spectral radius of its one-step matrix
//!   ([`gear_spectral_step`]), and [`GearPc5Damped`](crate::GearPc5Damped), whose force
//!   pass sees another velocity, likewise ([`gear_spectral_step_seeing`]);
//! * any other integrator by running it on the test equation ([`probe_stable_step`]), the
//!   trait's default.
//!
//! ```
//! use dem_integrate::{GearPc5, Integrator, VelocityVerlet};
//! // A contact of ω = 1e5 1/s damped at γ = 1e5 1/s.
//! let verlet = VelocityVerlet.stable_step(1e5, 1e5);
//! let gear = GearPc5::new().stable_step(1e5, 1e5);
//! assert!((verlet - 4.0 / (1e5 + (1e10f64 + 4e10).sqrt())).abs() < 1e-18);
//! assert!(gear < 0.3 * verlet); // Gear's stable step is much the smaller
//! ```

use glam::DVec3;

use crate::{Dof, Integrator};

/// Whether (ω, γ) describe a test equation at all: both finite and ≥ 0.
fn valid(omega: f64, damping_rate: f64) -> bool {
    omega.is_finite() && omega >= 0.0 && damping_rate.is_finite() && damping_rate >= 0.0
}

/// The largest Δt of velocity Verlet on ẍ = −ω²x − γẋ with the force at the half-step
/// velocity: the root of ω²Δt² + 2γΔt = 4, written so that it is accurate for either term
/// alone. Infinite when ω = γ = 0; NaN for a negative or non-finite input.
///
/// ```
/// use dem_integrate::stability::verlet_stable_step;
/// assert_eq!(verlet_stable_step(1.0, 0.0), 2.0);   // ωΔt < 2
/// assert_eq!(verlet_stable_step(0.0, 1.0), 2.0);   // γΔt < 2
/// assert!(verlet_stable_step(0.0, 0.0).is_infinite());
/// ```
pub fn verlet_stable_step(omega: f64, damping_rate: f64) -> f64 {
    if !valid(omega, damping_rate) {
        return f64::NAN;
    }
    let (w, g) = (omega, damping_rate);
    let root = (g * g + 4.0 * w * w).sqrt();
    if root.is_finite() {
        4.0 / (g + root)
    } else {
        // Rates beyond 1e154 overflow the squares: the same root without them.
        4.0 / (g + g.hypot(2.0 * w))
    }
}

/// A 6 × 6 matrix.
type Mat6 = [[f64; 6]; 6];

fn mat_mul(a: &Mat6, b: &Mat6) -> Mat6 {
    let mut c = [[0.0; 6]; 6];
    for i in 0..6 {
        for k in 0..6 {
            for j in 0..6 {
                c[i][j] += a[i][k] * b[k][j];
            }
        }
    }
    c
}

fn frobenius(a: &Mat6) -> f64 {
    a.iter().flatten().map(|x| x * x).sum::<f64>().sqrt()
}

/// ln ρ(M) without eigenvalues: ‖Mᵏ‖ ≈ C·ρᵏ up to a bounded factor, so with k = 2⁵⁰ the
/// difference of ln‖M²ᵏ‖ and ln‖Mᵏ‖ over k is ln ρ to about 10⁻¹⁴. The powers are formed
/// by repeated squaring and rescaled at every squaring to stay finite.
fn log_spectral_radius(m: &Mat6) -> f64 {
    const SQUARINGS: i32 = 50;
    let mut a = *m;
    let norm = frobenius(&a);
    if norm == 0.0 {
        return f64::NEG_INFINITY;
    }
    a.iter_mut().flatten().for_each(|x| *x /= norm);
    let mut log_norm = norm.ln();
    let mut previous = log_norm;
    for _ in 0..=SQUARINGS {
        a = mat_mul(&a, &a);
        let norm = frobenius(&a);
        if norm == 0.0 {
            return f64::NEG_INFINITY; // nilpotent: every perturbation dies out
        }
        a.iter_mut().flatten().for_each(|x| *x /= norm);
        previous = log_norm;
        log_norm = 2.0 * log_norm + norm.ln();
    }
    (log_norm - previous) / 2f64.powi(SQUARINGS)
}

/// The velocity [`GearPc5`](crate::GearPc5)'s force pass sees, as weights on the scaled
/// derivatives rₖ = Δtᵏ/k!·q⁽ᵏ⁾ at the start of the step: Δt·v_seen = Σₖ wₖ rₖ. This is
/// the full Taylor prediction v(t + Δt) ≈ Σₖ k rₖ/Δt.
///
/// ```
/// use dem_integrate::GearPc5;
/// use dem_integrate::stability::{gear_spectral_step, gear_spectral_step_seeing, SEES_PREDICTED_VELOCITY};
/// let alpha = GearPc5::ALPHA_VELOCITY;
/// assert_eq!(
///     gear_spectral_step_seeing(alpha, SEES_PREDICTED_VELOCITY, 1.0, 0.4),
///     gear_spectral_step(alpha, 1.0, 0.4),
/// );
/// ```
pub const SEES_PREDICTED_VELOCITY: [f64; 6] = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];

/// The velocity [`GearPc5Damped`](crate::GearPc5Damped)'s force pass sees, as weights on
/// the scaled derivatives (see [`SEES_PREDICTED_VELOCITY`]): the Euler prediction
/// v + aΔt = (r₁ + 2r₂)/Δt.
///
/// ```
/// use dem_integrate::{GearPc5, GearPc5Damped, Integrator};
/// use dem_integrate::stability::{gear_spectral_step_seeing, SEES_EULER_VELOCITY};
/// let alpha = GearPc5::ALPHA_VELOCITY;
/// assert_eq!(
///     gear_spectral_step_seeing(alpha, SEES_EULER_VELOCITY, 1.0, 0.4),
///     GearPc5Damped.stable_step(1.0, 0.4),
/// );
/// ```
pub const SEES_EULER_VELOCITY: [f64; 6] = [0.0, 1.0, 2.0, 0.0, 0.0, 0.0];

/// Gear's one-step matrix on the scaled derivatives rₖ = Δtᵏ/k!·q⁽ᵏ⁾ for
/// ẍ = −ω²x − γẋ, with h = ωΔt and g = γΔt, the force seeing the predicted position and
/// the velocity Σₖ wₖ rₖ/Δt (`seen` = w): M = P + α(c_qᵀP − (g/2)wᵀ), P the Pascal
/// triangle of the predictor, c_qᵀ = (−h²/2, 0, −1, 0, 0, 0) the elastic part and the
/// predicted acceleration of the corrector's error Δ = Δt²/2·a − r₂ᵖ. With w the
/// predicted velocity (P's second row) this is (I + αcᵀ)P with cᵀ = (−h²/2, −g/2, −1, 0,
/// 0, 0).
fn gear_matrix(alpha: [f64; 6], seen: [f64; 6], h: f64, g: f64) -> Mat6 {
    let mut p = [[0.0; 6]; 6];
    for (i, row) in p.iter_mut().enumerate() {
        for (k, x) in row.iter_mut().enumerate().skip(i) {
            *x = (0..i).fold(1.0, |acc, l| acc * (k - l) as f64 / (l + 1) as f64);
        }
    }
    let c_q = [-h * h / 2.0, 0.0, -1.0, 0.0, 0.0, 0.0];
    let c: [f64; 6] =
        std::array::from_fn(|j| (0..6).map(|i| c_q[i] * p[i][j]).sum::<f64>() - g / 2.0 * seen[j]);
    let mut m = p;
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x += alpha[i] * c[j];
        }
    }
    m
}

/// Below this |ln ρ| the spectral estimate cannot tell growth from decay.
const LOG_RHO_NOISE: f64 = 1e-12;

/// Largest x in (0, ∞) with `stable(x)`, found by doubling from `guess` until unstable and
/// then bisecting to a relative `1e-6`; infinite when nothing up to 1e12·guess is unstable.
/// The bisection also stops when the midpoint is no longer between its ends: at steps
/// near the bottom of the f64 range (a damping rate of 1e300 1/s, say) the relative
/// tolerance is below the spacing of the numbers, and it would never be met (the scene
/// fuzz test found that hang).
fn largest_stable(guess: f64, stable: impl Fn(f64) -> bool) -> f64 {
    if guess.is_nan() || guess <= 0.0 {
        // Below the smallest f64: no step to offer.
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, guess);
    while stable(hi) {
        lo = hi;
        hi *= 2.0;
        if hi > 1e12 * guess {
            return f64::INFINITY;
        }
    }
    while hi - lo > 1e-6 * hi {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if stable(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The largest Δt for which Gear's predictor–corrector with corrector coefficients `alpha`
/// is stable on ẍ = −ω²x − γẋ (the force at the predicted state, as the simulation
/// evaluates it): the largest step at which the spectral radius of its one-step matrix is
/// at most 1 (to 10⁻¹²), found by bisection to a relative 10⁻⁶. Infinite when ω = γ = 0;
/// NaN for a negative or non-finite input.
///
/// For α₀ = 3/20 without damping no step is strictly stable (see
/// [`GearPc5`](crate::GearPc5)): its growth ln ρ ≈ 0.07·(ωΔt)⁸ is below what f64 resolves
/// up to ωΔt ≈ 0.044, and the function returns that step, at which an e-fold takes about
/// 10¹² steps.
///
/// ```
/// use dem_integrate::{GearPc5, stability::gear_spectral_step};
/// // The documented limits: ωΔt = 0.3130 undamped, γΔt ≈ 0.163 for damping alone.
/// let h = gear_spectral_step(GearPc5::ALPHA_VELOCITY, 1.0, 0.0);
/// assert!((h - 0.3130).abs() < 1e-4);
/// let g = gear_spectral_step(GearPc5::ALPHA_VELOCITY, 0.0, 1.0);
/// assert!((g - 0.163).abs() < 1e-3);
/// // Absurd damping gives an absurdly small step, at once (not a hang).
/// let tiny = gear_spectral_step(GearPc5::ALPHA_VELOCITY, 1.0, 1e300);
/// assert!(tiny > 1e-302 && tiny < 1e-300, "{tiny}");
/// let below = gear_spectral_step(GearPc5::ALPHA_VELOCITY, 1.0, 1e308);
/// assert!(below >= 0.0 && below < 1e-307, "{below}");
/// ```
pub fn gear_spectral_step(alpha: [f64; 6], omega: f64, damping_rate: f64) -> f64 {
    gear_spectral_step_seeing(alpha, SEES_PREDICTED_VELOCITY, omega, damping_rate)
}

/// [`gear_spectral_step`] for a Gear corrector whose force pass sees the velocity
/// Σₖ wₖ rₖ/Δt (`seen` = w, weights on the scaled derivatives at the start of the step)
/// instead of the predicted one: [`SEES_PREDICTED_VELOCITY`] is [`GearPc5`](crate::GearPc5),
/// [`SEES_EULER_VELOCITY`] is [`GearPc5Damped`](crate::GearPc5Damped). Any w with
/// w₁ = 1 is consistent; the velocity error, and with it the method's order with
/// damping, is set by the first k where wₖ ≠ k. Infinite when ω = γ = 0; NaN for a
/// negative or non-finite input.
///
/// ```
/// use dem_integrate::GearPc5;
/// use dem_integrate::stability::{gear_spectral_step_seeing, SEES_EULER_VELOCITY};
/// // Damping alone: the Euler velocity is stable to γΔt ≈ 1.31, the previous step's
/// // velocity (w = e₁) to γΔt ≈ 1.37.
/// let euler = gear_spectral_step_seeing(GearPc5::ALPHA_VELOCITY, SEES_EULER_VELOCITY, 0.0, 1.0);
/// assert!((euler - 1.3137).abs() < 1e-3);
/// let lagged = [0.0, 1.0, 0.0, 0.0, 0.0, 0.0];
/// let lag = gear_spectral_step_seeing(GearPc5::ALPHA_VELOCITY, lagged, 0.0, 1.0);
/// assert!((lag - 1.3716).abs() < 1e-3);
/// ```
pub fn gear_spectral_step_seeing(
    alpha: [f64; 6],
    seen: [f64; 6],
    omega: f64,
    damping_rate: f64,
) -> f64 {
    if !valid(omega, damping_rate) {
        return f64::NAN;
    }
    if omega == 0.0 && damping_rate == 0.0 {
        return f64::INFINITY;
    }
    let stable = |dt: f64| {
        log_spectral_radius(&gear_matrix(alpha, seen, omega * dt, damping_rate * dt))
            <= LOG_RHO_NOISE
    };
    // Gear is stable at small steps unless it has no stable step at all (α₀ = 3/20,
    // undamped): check a step far below every documented limit first.
    let scale = verlet_stable_step(omega, damping_rate);
    if !stable(1e-3 * scale) {
        return 0.0;
    }
    largest_stable(1e-3 * scale, stable)
}

/// Steps a probe run takes at each trial Δt.
const PROBE_STEPS: usize = 4000;
/// Growth per step above which a probe run counts as unstable: an e-fold in 10⁵ steps.
const PROBE_GROWTH: f64 = 1e-5;

/// Whether `integrator` stays bounded on ẍ = −ω²x − γẋ at step `dt`: three independent
/// starts (one per component of a [`Dof`]) are run for [`PROBE_STEPS`] steps, and the run
/// is unstable when the largest energy-like norm x² + (v/s)² of the last quarter exceeds
/// that of the second quarter by more than [`PROBE_GROWTH`] per step, or is not finite.
fn probe_is_stable<I: Integrator>(integrator: &I, omega: f64, damping: f64, dt: f64) -> bool {
    let s = omega.max(damping);
    let accel = |d: &Dof| -omega * omega * d.q - damping * d.v;
    let mut dof = Dof::new(DVec3::new(1.0, 0.0, 1.0), DVec3::new(0.0, s, -0.3 * s));
    let mut state = I::State::default();
    integrator.initialize(&dof, &mut state, accel(&dof));
    let norm = |d: &Dof| (d.q * d.q + d.v * d.v / (s * s)).max_element();
    let (mut mid, mut late) = (0.0f64, 0.0f64);
    for k in 0..PROBE_STEPS {
        integrator.step(&mut dof, &mut state, dt, accel);
        let n = norm(&dof);
        if !n.is_finite() {
            return false;
        }
        if (PROBE_STEPS / 4..PROBE_STEPS / 2).contains(&k) {
            mid = mid.max(n);
        } else if k >= 3 * PROBE_STEPS / 4 {
            late = late.max(n);
        }
    }
    if mid == 0.0 {
        return late == 0.0;
    }
    (late / mid).ln() <= 2.0 * PROBE_GROWTH * (PROBE_STEPS / 2) as f64
}

/// The largest Δt for which `integrator` stays bounded on ẍ = −ω²x − γẋ, measured by
/// running it ([`Integrator::step`], the force at the predicted state): bisection to a
/// relative 10⁻⁶ on runs of 4000 steps, a step counting as unstable when the amplitude grows
/// by more than an e-fold in 10⁵ steps. A method whose growth beyond its limit is slower
/// than that is credited with a somewhat larger step than its spectral limit; methods with
/// a known limit override [`Integrator::stable_step`] with it. Infinite when ω = γ = 0; NaN
/// for a negative or non-finite input.
///
/// ```
/// use dem_integrate::{VelocityVerlet, stability::{probe_stable_step, verlet_stable_step}};
/// // The probe finds Verlet's closed form.
/// for (w, g) in [(1.0, 0.0), (1.0, 0.5), (0.0, 1.0)] {
///     let probed = probe_stable_step(&VelocityVerlet, w, g);
///     assert!((probed - verlet_stable_step(w, g)).abs() < 1e-3 * probed, "{w} {g}");
/// }
/// ```
pub fn probe_stable_step<I: Integrator>(integrator: &I, omega: f64, damping_rate: f64) -> f64 {
    if !valid(omega, damping_rate) {
        return f64::NAN;
    }
    if omega == 0.0 && damping_rate == 0.0 {
        return f64::INFINITY;
    }
    let guess = 1e-2 * verlet_stable_step(omega, damping_rate);
    if !probe_is_stable(integrator, omega, damping_rate, guess) {
        return 0.0;
    }
    largest_stable(guess, |dt| {
        probe_is_stable(integrator, omega, damping_rate, dt)
    })
}
