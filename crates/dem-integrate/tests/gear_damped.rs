//! `GearPc5Damped` on the damped oscillator ẍ = −ω²x − 2ζωẋ: its error against the
//! closed form of the modified equation it integrates, its order beside GearPc5 and
//! velocity Verlet, and its stability limit against runs of the method.
//!
//! Run with `--nocapture` to see the measured values.

use dem_integrate::stability::{
    SEES_EULER_VELOCITY, SEES_PREDICTED_VELOCITY, gear_spectral_step_seeing,
};
use dem_integrate::{
    Dof, GearDampedState, GearPc5, GearPc5Damped, GearState, Integrator, VelocityVerlet,
    VerletState,
};
use glam::DVec3;

/// A complex number, for the roots of the characteristic equation.
#[derive(Clone, Copy, Debug)]
struct C(f64, f64);

impl C {
    fn add(self, o: C) -> C {
        C(self.0 + o.0, self.1 + o.1)
    }
    fn scale(self, s: f64) -> C {
        C(self.0 * s, self.1 * s)
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
}

/// x(t), v(t) of ẍ + 2σẋ + (σ² + ω_d²)x = 0 from x₀, v₀: the under-damped closed form
/// with the roots −σ ± iω_d.
fn closed_form(sigma: f64, wd: f64, x0: f64, v0: f64, t: f64) -> (f64, f64) {
    let b = (v0 + sigma * x0) / wd;
    let (sn, cs) = (wd * t).sin_cos();
    let e = (-sigma * t).exp();
    (
        e * (x0 * cs + b * sn),
        e * (v0 * cs - (sigma * b + wd * x0) * sn),
    )
}

/// ẍ = −ω²x − γẋ with γ = 2ζω.
#[derive(Clone, Copy)]
struct Osc {
    omega: f64,
    gamma: f64,
}

impl Osc {
    fn accel(&self, q: DVec3, v: DVec3) -> DVec3 {
        -self.omega * self.omega * q - self.gamma * v
    }
    /// σ and ω_d of the exact roots.
    fn roots(&self) -> (f64, f64) {
        let sigma = self.gamma / 2.0;
        (sigma, (self.omega * self.omega - sigma * sigma).sqrt())
    }
    /// σ and ω_d of the roots of the modified equation that `GearPc5Damped` integrates:
    /// the force sees v + aΔt = v(t+Δt) − ½Δt²x⃛ + ⅓Δt³x⁗ + O(Δt⁴), so
    /// λ² + γλ + ω² = γ(½Δt²λ³ − ⅓Δt³λ⁴), whose roots move, to first order, by
    /// δλ = γ(½Δt²λ³ − ⅓Δt³λ⁴)/(2λ + γ).
    fn modified_roots(&self, dt: f64) -> (f64, f64) {
        let (sigma, wd) = self.roots();
        let l = C(-sigma, wd);
        let l3 = l.mul(l).mul(l);
        let l4 = l3.mul(l);
        let num = l3.scale(0.5 * dt * dt).add(l4.scale(-dt * dt * dt / 3.0));
        let d = num
            .scale(self.gamma)
            .div(l.scale(2.0).add(C(self.gamma, 0.0)));
        (sigma - d.0, wd + d.1)
    }
    /// The second to fifth derivatives at t = 0 of the solution x(t) = 2·Re(A e^{λt})
    /// through `start` with the roots −σ ± iω_d: 2·Re(Aλᵏ).
    fn start_on(sigma: f64, wd: f64, start: Dof) -> GearState {
        let (x0, v0) = (start.q.x, start.v.x);
        let l = C(-sigma, wd);
        let a = C(x0 / 2.0, (-sigma * x0 - v0) / (2.0 * wd));
        let mut power = l;
        let mut d = [0.0; 4];
        for dk in &mut d {
            power = power.mul(l);
            *dk = 2.0 * a.mul(power).0;
        }
        GearState::new(
            DVec3::X * d[0],
            DVec3::X * d[1],
            DVec3::X * d[2],
            DVec3::X * d[3],
        )
    }
    /// Exact derivatives a, j, s, c at (x, v).
    fn gear_start(&self, d: Dof) -> GearState {
        let a = self.accel(d.q, d.v);
        let j = self.accel(d.v, a);
        let s = self.accel(a, j);
        let c = self.accel(j, s);
        GearState::new(a, j, s, c)
    }
}

/// The x and v of a run of `integrator` from `state`, every step up to `t_end`.
fn trajectory<I: Integrator>(
    integrator: &I,
    osc: Osc,
    start: Dof,
    mut state: I::State,
    dt: f64,
    t_end: f64,
) -> Vec<(f64, f64, f64)> {
    let n = (t_end / dt).round() as usize;
    let mut dof = start;
    (1..=n)
        .map(|k| {
            integrator.step(&mut dof, &mut state, dt, |d| osc.accel(d.q, d.v));
            (k as f64 * dt, dof.q.x, dof.v.x)
        })
        .collect()
}

fn damped_start(osc: Osc, start: Dof) -> GearDampedState {
    GearDampedState {
        gear: osc.gear_start(start),
        predicted_v: start.v,
    }
}

/// Largest error in x over the trajectory, against the exact closed form.
fn max_error(run: &[(f64, f64, f64)], osc: Osc, start: Dof) -> f64 {
    let (sigma, wd) = osc.roots();
    run.iter()
        .map(|&(t, x, _)| (x - closed_form(sigma, wd, start.q.x, start.v.x, t).0).abs())
        .fold(0.0, f64::max)
}

/// The error of the runs is the error of the modified equation ẍ = −ω²x −
/// γ(ẋ − ½Δt²x⃛ + ⅓Δt³x⁗): its closed form minus the exact one, along the whole
/// trajectory. What is left over is of O(Δt⁴) (the next term of the velocity the force
/// sees, the square of the root shift, and Gear's own O(Δt⁵)), i.e. O((ωΔt)²) relative to
/// the O(Δt²) error. The check: at ωΔt ≤ 0.04 the misfit is below 0.01 of the error
/// (measured: ≤ 1.1e-3), and it falls like Δt² (a ratio above 3 on halving Δt, measured
/// 3.9–4.0); a wrong coefficient in the modified equation would leave a misfit of
/// O(Δt) relative, falling only by 2.
#[test]
fn damped_error_is_the_modified_equation() {
    let mut misfits = Vec::new();
    for (zeta, dt) in [(0.2, 0.04), (0.2, 0.02), (0.5, 0.04), (0.5, 0.02)] {
        let osc = Osc {
            omega: 1.0,
            gamma: 2.0 * zeta,
        };
        let start = Dof::new(DVec3::X, DVec3::new(0.3, 0.0, 0.0));
        let (sigma, wd) = osc.roots();
        let (ms, mw) = osc.modified_roots(dt);
        // Started on the modified solution: its acceleration differs from the exact one
        // by O(Δt²), which would leave a velocity offset of O(Δt³) (an acceleration error
        // δa leaves δa·Δt/2, see the GearPc5 docs).
        let state = GearDampedState {
            gear: Osc::start_on(ms, mw, start),
            predicted_v: start.v,
        };
        let run = trajectory(&GearPc5Damped, osc, start, state, dt, 10.0);
        let (mut worst_pred, mut worst_misfit) = (0.0f64, 0.0f64);
        for &(t, x, v) in &run {
            let exact = closed_form(sigma, wd, start.q.x, start.v.x, t);
            let modified = closed_form(ms, mw, start.q.x, start.v.x, t);
            let predicted = (modified.0 - exact.0, modified.1 - exact.1);
            let measured = (x - exact.0, v - exact.1);
            worst_pred = worst_pred.max(predicted.0.abs()).max(predicted.1.abs());
            worst_misfit = worst_misfit
                .max((measured.0 - predicted.0).abs())
                .max((measured.1 - predicted.1).abs());
        }
        let relative = worst_misfit / worst_pred;
        println!(
            "ζ = {zeta}, Δt = {dt}: predicted error {worst_pred:.3e}, misfit {relative:.2e} of it"
        );
        assert!(worst_pred > 1e-7, "the error is well above round-off");
        assert!(relative < 0.01, "ζ = {zeta}, Δt = {dt}: {relative}");
        misfits.push(relative);
    }
    for pair in misfits.chunks(2) {
        assert!(pair[0] / pair[1] > 3.0, "{misfits:?}");
    }
}

/// The orders beside each other: GearPc5 5, GearPc5Damped 2, Verlet 1 on the damped
/// oscillator, errors in x against the closed form over t = 10. The measured order
/// differs from the asymptotic one by the relative size of the next term, O(ωΔt) ≤ 0.04
/// here, i.e. by less than log₂(1.04) ≈ 0.06 (GearPc5Damped's next term is even smaller,
/// see the test above): hence ±0.15. The errors are printed for the table in the docs.
#[test]
fn damped_accuracy_against_gear_and_verlet() {
    let osc = Osc {
        omega: 1.0,
        gamma: 0.4,
    };
    let start = Dof::new(DVec3::X, DVec3::new(0.3, 0.0, 0.0));
    let steps = [0.04, 0.02, 0.01];
    let errors = |name: &str, f: &dyn Fn(f64) -> f64| -> Vec<f64> {
        let e: Vec<f64> = steps.iter().map(|&dt| f(dt)).collect();
        let shown: Vec<String> = e.iter().map(|x| format!("{x:.2e}")).collect();
        println!("{name}: {}", shown.join(", "));
        e
    };
    let damped = errors("GearPc5Damped", &|dt| {
        max_error(
            &trajectory(
                &GearPc5Damped,
                osc,
                start,
                damped_start(osc, start),
                dt,
                10.0,
            ),
            osc,
            start,
        )
    });
    let gear = errors("GearPc5", &|dt| {
        let run = trajectory(&GearPc5::new(), osc, start, osc.gear_start(start), dt, 10.0);
        max_error(&run, osc, start)
    });
    let verlet = errors("VelocityVerlet", &|dt| {
        let state = VerletState {
            a: osc.accel(start.q, start.v),
        };
        max_error(
            &trajectory(&VelocityVerlet, osc, start, state, dt, 10.0),
            osc,
            start,
        )
    });
    for (name, e, order) in [
        ("GearPc5Damped", &damped, 2.0),
        ("GearPc5", &gear, 5.0),
        ("VelocityVerlet", &verlet, 1.0),
    ] {
        for w in e.windows(2) {
            let p = (w[0] / w[1]).log2();
            assert!(
                (p - order).abs() < 0.15,
                "{name}: order {p}, expected {order}"
            );
        }
    }
    // Between the two: far more accurate than Verlet, far less than Gear.
    for k in 0..steps.len() {
        assert!(gear[k] < 1e-3 * damped[k] && damped[k] < 0.1 * verlet[k]);
    }
}

/// Whether the method keeps ẍ = −ω²x − γẋ bounded over `steps` steps of `dt`.
fn bounded(omega: f64, gamma: f64, dt: f64, steps: usize) -> bool {
    let accel = |d: &Dof| -omega * omega * d.q - gamma * d.v;
    let mut dof = Dof::new(DVec3::X, DVec3::X * omega.max(gamma));
    let mut state = GearDampedState::default();
    GearPc5Damped.initialize(&dof, &mut state, accel(&dof));
    for _ in 0..steps {
        GearPc5Damped.step(&mut dof, &mut state, dt, accel);
        if dof.q.x.is_nan() || dof.q.x.abs() > 20.0 {
            return false;
        }
    }
    true
}

/// The spectral limit is where runs of the method itself start to grow: 1 % inside it
/// they stay bounded over 10⁵ steps, 3 % beyond it they grow past 20 (the growth per
/// step beyond the limit is ≈ the distance to it, so 10⁵ steps at 3 % leave no doubt).
#[test]
fn spectral_limit_is_where_runs_start_to_grow() {
    for (omega, gamma) in [(0.0, 1.0), (1.0, 0.2), (1.0, 1.0), (1.0, 2.0), (1e5, 3e5)] {
        let dt = GearPc5Damped.stable_step(omega, gamma);
        println!(
            "ω = {omega}, γ = {gamma}: ωΔt = {:.4}, γΔt = {:.4}",
            omega * dt,
            gamma * dt
        );
        assert!(bounded(omega, gamma, 0.99 * dt, 100_000), "{omega} {gamma}");
        assert!(
            !bounded(omega, gamma, 1.03 * dt, 100_000),
            "{omega} {gamma}"
        );
    }
}

/// The figures of the `GearPc5Damped` docs: damping alone γΔt ≤ 1.314 (8 times
/// GearPc5's 0.163), the stiffness limit unchanged at ωΔt = 0.3130, and the table of
/// candidate velocities.
#[test]
fn gear_velocity_candidates() {
    let alpha = GearPc5::ALPHA_VELOCITY;
    // (weights, damping alone, ωΔt at ζ = 0.1, 0.5, 1) as in the table of the docs.
    let table: [([f64; 6], f64, [f64; 3]); 5] = [
        (SEES_PREDICTED_VELOCITY, 0.163, [0.499, 0.157, 0.081]),
        ([0.0, 1.0, 2.0, 3.0, 0.0, 0.0], 0.264, [0.593, 0.240, 0.129]),
        (SEES_EULER_VELOCITY, 1.314, [0.770, 0.667, 0.559]),
        ([0.0, 1.0, 1.0, 0.0, 0.0, 0.0], 1.436, [0.802, 0.813, 0.828]),
        ([0.0, 1.0, 0.0, 0.0, 0.0, 0.0], 1.372, [0.834, 0.991, 0.642]),
    ];
    for (w, alone, by_zeta) in table {
        let g = gear_spectral_step_seeing(alpha, w, 0.0, 1.0);
        assert!((g - alone).abs() < 1e-3, "{w:?}: {g}");
        let h = gear_spectral_step_seeing(alpha, w, 1.0, 0.0);
        assert!((h - 0.3130).abs() < 1e-4, "{w:?}: {h}");
        for (zeta, expected) in [0.1, 0.5, 1.0].into_iter().zip(by_zeta) {
            let h = gear_spectral_step_seeing(alpha, w, 1.0, 2.0 * zeta);
            assert!((h - expected).abs() < 1e-3, "{w:?}, ζ = {zeta}: {h}");
        }
    }
    // The predicted velocity is GearPc5 itself.
    assert_eq!(
        gear_spectral_step_seeing(alpha, SEES_PREDICTED_VELOCITY, 1.0, 0.6),
        GearPc5::new().stable_step(1.0, 0.6)
    );
    assert_eq!(
        GearPc5Damped.stable_step(1.0, 0.6),
        gear_spectral_step_seeing(alpha, SEES_EULER_VELOCITY, 1.0, 0.6)
    );
}
