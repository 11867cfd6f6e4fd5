//! The largest stable steps that `Integrator::stable_step` reports, checked against
//! independent numbers: Verlet's closed form against runs of the method itself, Gear's
//! spectral limits against runs of Gear and against the table in its docs (from the
//! amplification matrices of `harmonic_oscillator.rs`).

use dem_integrate::stability::{gear_spectral_step, probe_stable_step, verlet_stable_step};
use dem_integrate::{Dof, GearPc5, Integrator, VelocityVerlet};
use glam::DVec3;

/// Whether `integrator` keeps ẍ = −ω²x − γẋ bounded over `steps` steps of `dt` from
/// x = 1, v = max(ω, γ) (|x| ≤ 10 throughout).
fn bounded<I: Integrator>(integrator: &I, omega: f64, gamma: f64, dt: f64, steps: usize) -> bool {
    let accel = |d: &Dof| -omega * omega * d.q - gamma * d.v;
    let mut dof = Dof::new(DVec3::X, DVec3::X * omega.max(gamma));
    let mut state = I::State::default();
    integrator.initialize(&dof, &mut state, accel(&dof));
    for _ in 0..steps {
        integrator.step(&mut dof, &mut state, dt, accel);
        if dof.q.x.is_nan() || dof.q.x.abs() > 20.0 {
            return false;
        }
    }
    true
}

#[test]
fn verlet_closed_form_is_where_runs_start_to_grow() {
    for (omega, gamma) in [
        (1.0, 0.0),
        (1.0, 0.3),
        (1.0, 1.0),
        (1.0, 1.9),
        (0.0, 1.0),
        (3e5, 1e5),
    ] {
        let dt = verlet_stable_step(omega, gamma);
        assert_eq!(VelocityVerlet.stable_step(omega, gamma), dt);
        // 1 % inside: bounded for 10⁵ steps; 1 % beyond: grows past 10.
        assert!(
            bounded(&VelocityVerlet, omega, gamma, 0.99 * dt, 100_000),
            "{omega} {gamma}"
        );
        assert!(
            !bounded(&VelocityVerlet, omega, gamma, 1.01 * dt, 100_000),
            "{omega} {gamma}"
        );
    }
}

#[test]
fn gear_limits_are_the_documented_ones() {
    // ẍ = −x − 2ζẋ: the table of the GearPc5 docs.
    for (zeta, h) in [
        (0.0, 0.3130),
        (0.1, 0.4986),
        (0.3, 0.2463),
        (0.5, 0.1570),
        (1.0, 0.0808),
    ] {
        let got = GearPc5::new().stable_step(1.0, 2.0 * zeta);
        assert!((got - h).abs() < 1e-4, "ζ = {zeta}: {got} vs {h}");
    }
    // Damping alone: γΔt < 0.163 (measured from outside, see the stability issue).
    let g = GearPc5::new().stable_step(0.0, 1.0);
    assert!((g - 0.163).abs() < 1e-3, "{g}");
    // The limit scales with the mode: Δt·ω is a function of ζ only.
    let scaled = GearPc5::new().stable_step(1e5, 2.0 * 0.3 * 1e5) * 1e5;
    assert!((scaled - 0.2463).abs() < 1e-4, "{scaled}");
    // α₀ = 3/20 has no stable step without damping: ln ρ ≈ 0.07 h⁸ is resolved (above
    // 10⁻¹²) from h ≈ 0.044 on, far below 3/16's limit.
    let h = GearPc5::position_only().stable_step(1.0, 0.0);
    assert!((0.04..0.05).contains(&h), "{h}");
}

#[test]
fn gear_spectral_limit_is_where_damped_runs_start_to_grow() {
    for (omega, gamma) in [(1.0, 0.6), (1.0, 2.0), (0.0, 1.0)] {
        let dt = GearPc5::new().stable_step(omega, gamma);
        assert!(
            bounded(&GearPc5::new(), omega, gamma, 0.99 * dt, 100_000),
            "{omega} {gamma}"
        );
        assert!(
            !bounded(&GearPc5::new(), omega, gamma, 1.05 * dt, 100_000),
            "{omega} {gamma}"
        );
    }
}

#[test]
fn probe_finds_the_known_limits() {
    for (omega, gamma) in [(1.0, 0.0), (1.0, 0.5), (0.0, 1.0), (2.0, 3.0)] {
        let probed = probe_stable_step(&VelocityVerlet, omega, gamma);
        let exact = verlet_stable_step(omega, gamma);
        assert!(
            (probed - exact).abs() < 1e-3 * exact,
            "Verlet {omega} {gamma}: {probed} vs {exact}"
        );
    }
    for (omega, gamma) in [(1.0, 0.6), (1.0, 2.0), (0.0, 1.0)] {
        let probed = probe_stable_step(&GearPc5::new(), omega, gamma);
        let exact = gear_spectral_step(GearPc5::ALPHA_VELOCITY, omega, gamma);
        assert!(
            (probed - exact).abs() < 1e-2 * exact,
            "Gear {omega} {gamma}: {probed} vs {exact}"
        );
    }
    // Undamped Gear grows very slowly beyond 0.3130: the probe, which counts growth of
    // less than an e-fold in 10⁵ steps as bounded, credits it with a little more.
    let probed = probe_stable_step(&GearPc5::new(), 1.0, 0.0);
    assert!((0.3130..0.40).contains(&probed), "{probed}");
}

#[test]
fn degenerate_input() {
    assert!(VelocityVerlet.stable_step(0.0, 0.0).is_infinite());
    assert!(GearPc5::new().stable_step(0.0, 0.0).is_infinite());
    assert!(probe_stable_step(&VelocityVerlet, 0.0, 0.0).is_infinite());
    for (w, g) in [
        (-1.0, 0.0),
        (1.0, -1.0),
        (f64::NAN, 0.0),
        (f64::INFINITY, 1.0),
    ] {
        assert!(VelocityVerlet.stable_step(w, g).is_nan());
        assert!(GearPc5::new().stable_step(w, g).is_nan());
        assert!(probe_stable_step(&GearPc5::new(), w, g).is_nan());
    }
}
