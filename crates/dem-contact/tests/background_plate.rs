//! The background plate of eq. 10 (`PlateFriction`, `PlateQuadrature`) on single
//! particles moved by a small integration loop of their own (symplectic Euler over the
//! three degrees of freedom): sliding to rest, spinning to rest, pushing below and above
//! the friction limit, the exact stiffness of rigid translations and rotations, the energy
//! ledger, and parameter validation.
//!
//! Data are those of the steel nuts of Section 6.1 in SI, with a thickness of 1 cm:
//! ρ = 3300 kg/m³, μ_b = 0.26, E_b = 8.4·10⁸ N/m³ (8.4·10² N/cm³), Δt = 10⁻⁵ s, g = 9.81.
//! Then σ_b = ρ·g·t = 323.7 Pa, the elastic pre-slide distance μ_b·σ_b/E_b = 1.0·10⁻⁷ m,
//! and the plate's angular frequency ω_b = √(E_b/(ρ·t)) = 5.0·10³ 1/s (period 1.25 ms,
//! ω_b·Δt = 0.05: 125 steps per period).

use dem_contact::InvalidValue;
use dem_contact::plate::{PlateForce, PlateFriction, PlateInput, PlateInputError, PlateQuadrature};
use dem_geom::{ConvexPolygon, Pose, glam::DVec2};

const RHO: f64 = 3300.0;
const G: f64 = 9.81;
const T: f64 = 0.01;
const MU: f64 = 0.26;
const E_B: f64 = 8.4e8;
const DT: f64 = 1e-5;

fn pressure() -> f64 {
    PlateFriction::gravity_pressure(RHO, G, T).unwrap()
}

fn plate() -> PlateFriction {
    PlateFriction::new(E_B, MU).unwrap()
}

/// A regular hexagon of circumradius 1 cm (a nut).
fn hexagon() -> ConvexPolygon {
    ConvexPolygon::regular(6, 0.01).unwrap()
}

/// An irregular pentagon about 1.5 cm across (no symmetry: ∫ r/|r| dA ≠ 0).
fn pentagon() -> ConvexPolygon {
    let v = [(0.0, 0.0), (1.0, -0.1), (1.4, 0.7), (0.6, 1.3), (-0.3, 0.8)];
    ConvexPolygon::new(&v.map(|(x, y)| DVec2::new(x, y) * 0.01)).unwrap()
}

/// ω_b = √(E_b/(ρ·t)).
fn plate_frequency() -> f64 {
    (E_B / (RHO * T)).sqrt()
}

/// One rigid particle on the plate, advanced by symplectic Euler: the plate force is
/// evaluated at (x_n, φ_n) with the velocity v_n that brought the particle there
/// (x_n = x_{n−1} + v_n·Δt), so `velocity·dt` is exactly the displacement the point
/// springs see; then v_{n+1} = v_n + a_n·Δt, x_{n+1} = x_n + v_{n+1}·Δt.
struct Particle {
    plate: PlateFriction,
    quadrature: PlateQuadrature,
    state: Vec<DVec2>,
    pressure: f64,
    dt: f64,
    mass: f64,
    inertia: f64,
    x: DVec2,
    phi: f64,
    v: DVec2,
    omega: f64,
    /// A constant external force on the centroid.
    push: DVec2,
    /// The centroid held in place (only the rotation is free).
    pinned: bool,
}

impl Particle {
    fn new(shape: &ConvexPolygon, quadrature: PlateQuadrature, dt: f64) -> Self {
        let (mass, inertia) = shape.mass_properties(RHO, T);
        Self {
            plate: plate(),
            state: quadrature.zero_state(),
            quadrature,
            pressure: pressure(),
            dt,
            mass,
            inertia,
            x: DVec2::ZERO,
            phi: 0.0,
            v: DVec2::ZERO,
            omega: 0.0,
            push: DVec2::ZERO,
            pinned: false,
        }
    }

    fn input(&self) -> PlateInput {
        PlateInput {
            rotation: DVec2::from_angle(self.phi),
            velocity: self.v,
            angular_velocity: self.omega,
            pressure: self.pressure,
            dt: self.dt,
        }
    }

    fn step(&mut self) -> PlateForce {
        let f = self
            .plate
            .force(&self.quadrature, &self.input(), &mut self.state)
            .unwrap();
        self.v += (f.force + self.push) / self.mass * self.dt;
        self.omega += f.torque / self.inertia * self.dt;
        if self.pinned {
            self.v = DVec2::ZERO;
        }
        self.x += self.v * self.dt;
        self.phi += self.omega * self.dt;
        f
    }

    fn kinetic_energy(&self) -> f64 {
        0.5 * self.mass * self.v.length_squared() + 0.5 * self.inertia * self.omega * self.omega
    }
}

/// ∫|r| dA over a polygon about its centroid, in closed form. |r| is homogeneous of degree
/// 1, so div(|r|·r) = 3|r| and ∫_T |r| dA = ⅓∮ |r| (r·n) ds over a fan triangle T; on the
/// two spokes r·n = 0, on the edge r·n = h (its distance from the centroid), leaving
/// (h/3)∫ √(h² + s²) ds along the edge.
fn exact_radial_moment(shape: &ConvexPolygon) -> f64 {
    let v = shape.vertices();
    let n = v.len();
    (0..n)
        .map(|k| {
            let (a, b) = (v[k], v[(k + 1) % n]);
            let t = (b - a).normalize();
            let h = a.perp_dot(t); // > 0: the centroid lies left of the CCW edge
            let f = |s: f64| 0.5 * (s * (h * h + s * s).sqrt() + h * h * (s / h).asinh());
            h / 3.0 * (f(b.dot(t)) - f(a.dot(t)))
        })
        .sum()
}

#[test]
fn closed_form_radial_moment_is_right() {
    // The square [−1, 1]²: ∫|r| dA = (4/3)(√2 + ln(1 + √2)), to rounding.
    let sq = ConvexPolygon::rectangle(2.0, 2.0).unwrap();
    let exact = 4.0 / 3.0 * (2f64.sqrt() + (1.0 + 2f64.sqrt()).ln());
    assert!((exact_radial_moment(&sq) - exact).abs() < 1e-14);
    // The irregular pentagon against a brute-force midpoint sum on an m × m grid over its
    // bounding box. A convex boundary cuts at most two cells per row and two per column,
    // ≤ 4m cells, each wrong by at most its area times max|r|; inside, the midpoint rule
    // errs by O(h²)·∫|∇²|r|| dA, far less. That bounds the relative difference by
    // 4m·Δx·Δy·max|r| / ∫|r| dA (2.8e-3 here): any slip in the closed form is O(1).
    let p = pentagon();
    let bb = p.aabb(&Pose::default());
    let m = 4000;
    let (dx, dy) = (
        (bb.max.x - bb.min.x) / m as f64,
        (bb.max.y - bb.min.y) / m as f64,
    );
    let mut sum = 0.0;
    for i in 0..m {
        for j in 0..m {
            let c = bb.min + DVec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy);
            if p.contains(&Pose::default(), c) {
                sum += c.length() * dx * dy;
            }
        }
    }
    let exact = exact_radial_moment(&p);
    let rel = sum / exact - 1.0;
    let bound = 4.0 * m as f64 * dx * dy * p.bounding_radius() / exact;
    println!("pentagon: grid sum / closed form − 1 = {rel:+.2e} (bound {bound:.1e})");
    assert!(rel.abs() < bound, "{rel}");
}

#[test]
fn quadrature_integrates_quadratics_exactly() {
    // Σw = A, Σw·r = 0 (about the centroid), Σw|r|² = J, all weights positive and all
    // points inside, for every rule level. Tolerance: rounding of sums of ≤ 10³ terms.
    for shape in [
        hexagon(),
        pentagon(),
        ConvexPolygon::regular(3, 0.02).unwrap(),
        ConvexPolygon::rectangle(0.1, 0.01).unwrap(),
    ] {
        let size = shape.bounding_radius();
        for levels in 0..=2 {
            let q = PlateQuadrature::refined(&shape, levels).unwrap();
            assert_eq!(q.len(), 3 * shape.vertex_count() * 4usize.pow(levels));
            assert_eq!(q.points().len(), q.weights().len());
            assert!(q.weights().iter().all(|w| *w > 0.0));
            assert!(
                q.points()
                    .iter()
                    .all(|p| shape.contains(&Pose::default(), *p))
            );
            assert!((q.area() / shape.area() - 1.0).abs() < 1e-13);
            let first: DVec2 = q
                .points()
                .iter()
                .zip(q.weights())
                .map(|(p, w)| *w * *p)
                .sum();
            assert!(first.length() < 1e-14 * shape.area() * size, "{first}");
            assert!((q.polar_moment() / shape.polar_moment() - 1.0).abs() < 1e-13);
        }
    }
}

#[test]
fn radial_moment_error_table() {
    // The table in the module docs: the relative error of Σ w|r| on ∫|r| dA, in %, to half
    // a unit of the last digit printed there.
    /// Name, shape, and (error in %, half a unit of its last digit) for levels 0, 1, 2.
    type Row = (&'static str, ConvexPolygon, [(f64, f64); 3]);
    let rows: [Row; 4] = [
        (
            "regular triangle",
            ConvexPolygon::regular(3, 1.0).unwrap(),
            [(-0.84, 0.005), (0.060, 0.0005), (0.0061, 0.00005)],
        ),
        (
            "square",
            ConvexPolygon::rectangle(1.0, 1.0).unwrap(),
            [(-0.81, 0.005), (-0.060, 0.0005), (-0.0069, 0.00005)],
        ),
        (
            "regular hexagon",
            ConvexPolygon::regular(6, 1.0).unwrap(),
            [(-0.43, 0.005), (-0.051, 0.0005), (-0.0063, 0.00005)],
        ),
        (
            "rectangle 10 x 1",
            ConvexPolygon::rectangle(10.0, 1.0).unwrap(),
            [(0.39, 0.005), (0.27, 0.005), (0.061, 0.0005)],
        ),
    ];
    for (name, shape, expected) in rows {
        let exact = exact_radial_moment(&shape);
        for (levels, (pct, half_unit)) in (0..).zip(expected) {
            let q = PlateQuadrature::refined(&shape, levels).unwrap();
            let err = 100.0 * (q.radial_moment() / exact - 1.0);
            println!("{name}, levels {levels}: {err:+.4} %");
            assert!(
                (err - pct).abs() <= half_unit,
                "{name} {levels}: {err} vs {pct}"
            );
        }
    }
}

#[test]
fn sliding_particle_stops_after_v0_squared_over_two_mu_g() {
    // Stiffness: the pre-slide distance μ_b σ_b/E_b = 1.0e-7 m is 5e-5 of the stopping
    // distance v0²/(2 μ_b g) = 1.96 mm; Δt resolves the point-spring period 1.25 ms with
    // 125 steps. The discrete stopping distance differs from v0²/(2μ_b g) by at most
    // v0·Δt (symplectic Euler under constant deceleration: −v0·Δt/2 + O(μ_b g Δt²)) plus
    // the elastic rest oscillation (≤ 2 pre-slide distances): 6e-4 relative, well inside
    // the 1 % asked for.
    let v0 = 0.1;
    let stop_distance = v0 * v0 / (2.0 * MU * G);
    let stop_time = v0 / (MU * G);
    let pre_slide = MU * pressure() / E_B;
    for (shape, heading, phi0) in [(hexagon(), 0.7, 0.3), (pentagon(), -2.0, 1.1)] {
        let dir = DVec2::from_angle(heading);
        let mut p = Particle::new(&shape, PlateQuadrature::new(&shape), DT);
        p.v = v0 * dir;
        p.phi = phi0;
        let mut stopped_at = None;
        let steps = (2.0 * stop_time / DT) as usize;
        for n in 0..steps {
            p.step();
            if stopped_at.is_none() && p.v.dot(dir) <= 0.0 {
                stopped_at = Some((n + 1) as f64 * DT);
            }
        }
        let distance = p.x.dot(dir);
        let rel = distance / stop_distance - 1.0;
        println!(
            "{} vertices: distance {distance:.6e} m (analytic {stop_distance:.6e}, {rel:+.2e}), \
             stopped at {:.5} s (analytic {stop_time:.5}), lateral {:.1e} m, rotation {:.1e}",
            shape.vertex_count(),
            stopped_at.unwrap(),
            p.x.perp_dot(dir),
            p.phi - phi0,
        );
        assert!(rel.abs() < 0.01);
        assert!((distance - stop_distance).abs() <= v0 * DT + 2.0 * pre_slide);
        // The velocity first reverses within a step or two of v0/(μ_b g).
        assert!((stopped_at.unwrap() - stop_time).abs() <= 2.0 * DT);
        // Sliding without spin: Σ w r = 0 makes the torque vanish (to rounding), so the
        // particle neither turns nor leaves its line, even the irregular pentagon.
        assert!(p.x.perp_dot(dir).abs() < 1e-9 * stop_distance);
        assert!((p.phi - phi0).abs() < 1e-9);
    }
}

#[test]
fn spinning_particle_stops_after_the_analytic_time() {
    // A particle spinning about its centroid with ω0 and every point sliding feels the
    // friction torque μ_b σ_b ∫|r| dA, so it stops after Θ ω0 / (μ_b σ_b ∫|r| dA). The
    // simulation integrates the torque μ_b σ_b Σ w|r| of its rule, whose relative error ε_q
    // on ∫|r| dA (computed here against the closed form) carries over to the stopping
    // time. Everything else is small: the stop is detected within one step, the springs
    // reach the cap within the first step (every point moves ω0|r|Δt ≥ 3e-7 m > 1.0e-7 m),
    // and the lag of the spring behind the sliding direction, ~ pre-slide/|r| ≤ 1e-4 rad,
    // changes the torque by ~1e-8. So: |t/T_rule − 1| ≤ 2Δt/T, with T_rule the stopping time
    // of the rule, and |t/T_exact − 1| ≤ |ε_q| + 2Δt/T with |ε_q| below the 1 % (level 0)
    // and 0.1 % (level 1) the module docs promise for compact shapes.
    //
    // The hexagon spins freely: by symmetry Σ w τ = 0 and its centre stays put. The
    // irregular pentagon is pinned at its centroid: for it the sliding stresses of a spin
    // add up to a net force (∫ r/|r| dA ≠ 0) that would set it moving and change the
    // torque, so "spinning in place" needs the pin.
    let omega0 = 50.0;
    let sigma = pressure();
    for (shape, pinned) in [(hexagon(), false), (pentagon(), true)] {
        let exact = exact_radial_moment(&shape);
        for (levels, promised) in [(0, 0.01), (1, 0.001)] {
            let q = PlateQuadrature::refined(&shape, levels).unwrap();
            let eps_q = q.radial_moment() / exact - 1.0;
            let mut p = Particle::new(&shape, q.clone(), DT);
            p.omega = omega0;
            p.pinned = pinned;
            let t_exact = p.inertia * omega0 / (MU * sigma * exact);
            let t_rule = p.inertia * omega0 / (MU * sigma * q.radial_moment());
            let mut n = 0;
            while p.omega > 0.0 {
                p.step();
                n += 1;
                assert!(n < (2.0 * t_exact / DT) as usize, "does not stop");
            }
            let t = n as f64 * DT;
            let slack = 2.0 * DT / t_exact;
            println!(
                "{} vertices, levels {levels}: stopped at {t:.6} s, analytic {t_exact:.6} s \
                 ({:+.3e}), rule's ε_q = {eps_q:+.3e}, vs the rule's {t_rule:.6} s ({:+.1e}); \
                 centre moved {:.1e} m",
                shape.vertex_count(),
                t / t_exact - 1.0,
                t / t_rule - 1.0,
                p.x.length(),
            );
            assert!(eps_q.abs() < promised);
            assert!((t / t_rule - 1.0).abs() <= slack);
            assert!((t / t_exact - 1.0).abs() <= eps_q.abs() + slack);
            if !pinned {
                assert!(p.x.length() < 1e-12);
            }
        }
    }
}

#[test]
fn push_below_the_friction_limit_holds_the_particle() {
    // F = 0.4 μ_b σ_b A, applied suddenly at rest: the particle swings on the point
    // springs (all equal: no rotation) about the static deflection δ = F/(E_b A), between 0
    // and 2δ (a step load on an undamped spring; symplectic Euler stretches the swing by
    // 1/√(1 − (ω_bΔt)²/4) − 1 ≈ 3e-4, allowed as (ω_bΔt)²). The peak spring force is
    // 0.8 μ_b σ_b A: nothing slides, nothing is dissipated. Over 20 periods the mean
    // displacement is δ to 1/(ω_b T_run) = 0.8 % (the mean of a cosine over T_run).
    let shape = pentagon();
    let dir = DVec2::from_angle(1.1);
    let limit = MU * pressure() * shape.area();
    let push = 0.4 * limit;
    let delta = push / (E_B * shape.area());
    let mut p = Particle::new(&shape, PlateQuadrature::new(&shape), DT);
    p.phi = 0.5;
    p.push = push * dir;
    let omega_b = plate_frequency();
    let run = 20.0 * std::f64::consts::TAU / omega_b;
    let steps = (run / DT) as usize;
    let (mut max, mut mean) = (0.0f64, 0.0);
    for _ in 0..steps {
        let f = p.step();
        assert_eq!(f.friction_power, 0.0);
        max = max.max(p.x.length());
        mean += p.x.dot(dir) / steps as f64;
    }
    println!(
        "below the limit: max {:.4} δ, mean {:.4} δ (δ = {delta:.3e} m)",
        max / delta,
        mean / delta
    );
    assert!(max <= 2.0 * delta * (1.0 + (omega_b * DT).powi(2)));
    assert!(max >= 2.0 * delta * (1.0 - (omega_b * DT).powi(2)));
    assert!((mean / delta - 1.0).abs() <= 1.0 / (omega_b * run) + 1e-3);
    assert!(p.x.perp_dot(dir).abs() < 1e-9 * delta);
    assert!((p.phi - 0.5).abs() < 1e-9);
}

#[test]
fn push_above_the_friction_limit_accelerates_with_the_excess() {
    // F = 2 μ_b σ_b A: after the springs reach the cap (u_cap = 1e-7 m, within ~20 steps)
    // every point slides along F, the plate force is exactly μ_b σ_b Σw = μ_b σ_b A
    // against it, and the acceleration is (F − μ_b σ_b A)/M. Symplectic Euler is exact
    // for a constant force, so only rounding remains: 1e-9 relative. The dissipated power
    // is μ_b σ_b A·|v| (each step every spring slips by |v|Δt).
    for shape in [hexagon(), pentagon()] {
        let dir = DVec2::from_angle(-0.4);
        let limit = MU * pressure() * shape.area();
        let push = 2.0 * limit;
        let mut p = Particle::new(&shape, PlateQuadrature::new(&shape), DT);
        p.phi = 0.2;
        p.push = push * dir;
        for _ in 0..1000 {
            p.step();
        }
        let v1 = p.v;
        let f = p.step(); // evaluated at v1, before the kick
        assert!((f.friction_power / (limit * v1.length()) - 1.0).abs() < 1e-9);
        for _ in 0..1999 {
            p.step();
        }
        let a = (p.v - v1) / (2000.0 * DT);
        let expected = (push - limit) / p.mass;
        println!(
            "{} vertices above the limit: a = {:.9} m/s² (expected {expected:.9})",
            shape.vertex_count(),
            a.length()
        );
        assert!((a - expected * dir).length() < 1e-9 * expected);
        assert!((f.force + limit * dir).length() < 1e-12 * limit);
    }
}

#[test]
fn rigid_translation_and_rotation_give_the_exact_stiffness() {
    // μ_b huge: every spring sticks. A translation Δx in one step stretches every spring by
    // Δx: f = −E_b A Δx, no torque, energy ½E_b A|Δx|². A rotation Δφ in one step (offsets
    // taken at the new rotation) stretches spring q by Δφ·e₃×r_q: torque −E_b Σw|r|² Δφ =
    // −E_b J Δφ and no force (Σ w r = 0), energy ½E_b J Δφ². In N steps of δ the springs
    // are Σ_k δ·e₃×r_q(φ_k), and the torque is −E_b J Σ_k δ cos(φ_N − φ_k) (still only
    // Σw|r|² = J enters), → −E_b J sin Δφ. All to rounding (1e-12): the rule integrates
    // 1, r and |r|² exactly.
    let sticky = PlateFriction::new(E_B, 1e9).unwrap();
    for shape in [hexagon(), pentagon()] {
        let (a, j, size) = (shape.area(), shape.polar_moment(), shape.bounding_radius());
        for levels in 0..=2 {
            let q = PlateQuadrature::refined(&shape, levels).unwrap();
            let phi0 = 0.4;
            let base = PlateInput {
                rotation: DVec2::from_angle(phi0),
                velocity: DVec2::ZERO,
                angular_velocity: 0.0,
                pressure: pressure(),
                dt: DT,
            };

            let dx = DVec2::new(3e-6, -2e-6);
            let mut state = q.zero_state();
            let input = PlateInput {
                velocity: dx / DT,
                ..base
            };
            let f = sticky.force(&q, &input, &mut state).unwrap();
            let expected = -E_B * a * dx;
            assert!((f.force - expected).length() < 1e-12 * expected.length());
            assert!(f.torque.abs() < 1e-12 * expected.length() * size);
            let energy = 0.5 * E_B * a * dx.length_squared();
            assert!((f.energy / energy - 1.0).abs() < 1e-12);
            assert_eq!(f.friction_power, 0.0);

            let dphi = 1e-4;
            let mut state = q.zero_state();
            let input = PlateInput {
                rotation: DVec2::from_angle(phi0 + dphi),
                angular_velocity: dphi / DT,
                ..base
            };
            let f = sticky.force(&q, &input, &mut state).unwrap();
            let expected = -E_B * j * dphi;
            assert!(
                (f.torque / expected - 1.0).abs() < 1e-12,
                "{levels}: {} vs {expected}",
                f.torque
            );
            assert!(f.force.length() < 1e-12 * expected.abs() / size);
            assert!((f.energy / (0.5 * E_B * j * dphi * dphi) - 1.0).abs() < 1e-12);

            let n = 50;
            let delta = 1e-3 / n as f64;
            let mut state = q.zero_state();
            let mut f = PlateForce::default();
            for k in 1..=n {
                let input = PlateInput {
                    rotation: DVec2::from_angle(phi0 + k as f64 * delta),
                    angular_velocity: delta / DT,
                    ..base
                };
                f = sticky.force(&q, &input, &mut state).unwrap();
            }
            let sum: f64 = (1..=n)
                .map(|k| delta * ((n - k) as f64 * delta).cos())
                .sum();
            let expected = -E_B * j * sum;
            assert!((f.torque / expected - 1.0).abs() < 1e-12);
            assert!((sum / 1e-3f64.sin() - 1.0).abs() < 1e-5); // δ/2·Δφ: the rectangle rule
            assert!(f.force.length() < 1e-12 * expected.abs() / size);
        }
    }
}

/// The energy ledger of a pentagon launched with (v0, ω0) and run until long after it has
/// stopped, all relative to KE0.
struct Ledger {
    /// KE lost − E_el − W over the whole run.
    imbalance: f64,
    /// The same predicted by the discrete identity (see the test).
    predicted: f64,
    /// Σ of the magnitudes of the two terms of the identity: a bound on |imbalance|.
    bound: f64,
    /// The spring term of the first step alone: the springs jump from 0 to (near) the cap.
    landing: f64,
    /// ½E_b A u_cap², the energy of springs at the cap: an upper bound of the landing.
    cap_energy: f64,
    /// The imbalance of the run after the first step.
    after_landing: f64,
}

fn energy_ledger(dt: f64) -> Ledger {
    let shape = pentagon();
    let q = PlateQuadrature::new(&shape);
    let weights = q.weights().to_vec();
    let mut p = Particle::new(&shape, q, dt);
    p.v = DVec2::new(0.06, 0.03);
    p.omega = 30.0;
    let ke0 = p.kinetic_energy();
    let u_cap = MU * pressure() / E_B;
    let (mut work, mut predicted, mut bound, mut landing) = (0.0, 0.0, 0.0, 0.0);
    let (mut energy, mut after_first) = (0.0, (0.0, 0.0, 0.0));
    let mut before = p.state.clone();
    // Sliding stops after ~0.03 s, spinning after ~0.06 s; then the particle rings on the
    // point springs (no damping in eq. 10).
    let steps = (0.12 / dt) as usize;
    for n in 0..steps {
        before.copy_from_slice(&p.state);
        let f = p.step();
        energy = f.energy;
        work += f.friction_power * dt;
        let spring: f64 = before
            .iter()
            .zip(&p.state)
            .zip(&weights)
            .map(|((a, b), w)| 0.5 * E_B * w * (*b - *a).length_squared())
            .sum();
        let kick = (f.force.length_squared() / (2.0 * p.mass)
            + f.torque * f.torque / (2.0 * p.inertia))
            * dt
            * dt;
        predicted += spring - kick;
        bound += spring + kick;
        if n == 0 {
            landing = spring;
            after_first = (p.kinetic_energy(), energy, work);
        }
    }
    assert!(
        p.v.length() < 1e-3 && p.omega.abs() < 1.0,
        "still moving: {} {}",
        p.v,
        p.omega
    );
    let ke = p.kinetic_energy();
    let (ke1, e1, w1) = after_first;
    Ledger {
        imbalance: (ke0 - ke - energy - work) / ke0,
        predicted: predicted / ke0,
        bound: bound / ke0,
        landing: landing / ke0,
        cap_energy: 0.5 * E_B * shape.area() * u_cap * u_cap / ke0,
        after_landing: (ke1 - ke - (energy - e1) - (work - w1)) / ke0,
    }
}

#[test]
fn energy_lost_is_stored_plus_dissipated() {
    // The plate's work on the particle in one step is Σ w τ·v Δt = −E_b Σ w u_new·(trial −
    // u_old) = −[ΔE_el + Σ w ½E_b|Δu|² + μ_b|σ_b|·|slip|] (the slip is parallel to u_new),
    // and symplectic Euler changes the kinetic energy by that work plus
    // (|f|²/2M + m²/2Θ)Δt². So, exactly,
    //     KE lost − E_el − W = Σ_steps [Σ_q w ½E_b|Δu_q|² − (|f|²/2M + m²/2Θ)Δt²],
    // checked here to rounding (1e-9 of KE0 over ≤ 5·10⁴ steps of terms ≤ 1e-4 KE0), and
    // bounded by the sum of the two terms' magnitudes.
    //
    // Both terms are O(Δt²) per step, so O(Δt) in total, but for one jump: the particle
    // lands on relaxed springs at a speed that carries every point past the pre-slide
    // distance in the first step, so the springs jump to the cap at once and the first
    // step books up to Σ w ½E_b u_cap² = ½E_b A u_cap² (9e-6 KE0, independent of Δt; a
    // little less at Δt/2, where the slowest points stay below the cap). After that step
    // the imbalance is O(Δt): halving Δt halves it (ratio 2 ± 5 %). (While the
    // particle rings after stopping the two terms cancel on average: symplectic Euler
    // keeps a modified energy of the oscillator, so ringing adds nothing secular.)
    let coarse = energy_ledger(DT);
    let fine = energy_ledger(DT / 2.0);
    for (l, dt) in [(&coarse, DT), (&fine, DT / 2.0)] {
        println!(
            "Δt = {dt:e}: imbalance / KE0 {:+.4e} (identity {:+.4e}, bound {:.3e}); \
             landing {:.4e} (½E_b A u_cap² = {:.4e}); after landing {:+.4e}",
            l.imbalance, l.predicted, l.bound, l.landing, l.cap_energy, l.after_landing
        );
        assert!((l.imbalance - l.predicted).abs() < 1e-9);
        assert!(l.imbalance.abs() <= l.bound);
        assert!(l.landing <= l.cap_energy * (1.0 + 1e-12) && l.landing > 0.9 * l.cap_energy);
    }
    let ratio = coarse.after_landing / fine.after_landing;
    println!("after landing, Δt / (Δt/2): ratio {ratio:.4}");
    assert!(coarse.imbalance.abs() < 1e-3);
    assert!((ratio - 2.0).abs() < 0.1);
}

#[test]
fn bad_parameters_are_named() {
    for (e, mu, name) in [
        (0.0, 0.26, "stiffness"),
        (-8.4e8, 0.26, "stiffness"),
        (f64::NAN, 0.26, "stiffness"),
        (f64::INFINITY, 0.26, "stiffness"),
        (8.4e8, -0.1, "friction"),
        (8.4e8, f64::NAN, "friction"),
    ] {
        let err: InvalidValue = PlateFriction::new(e, mu).unwrap_err();
        assert_eq!(err.owner, "PlateFriction");
        assert_eq!(err.name, name);
        assert!(err.to_string().contains(&format!("`{name}`")), "{err}");
    }
    assert!(PlateFriction::new(8.4e8, 0.0).is_ok()); // frictionless plate: allowed

    // Serde: round trip, and the same validation on the way in.
    let law = plate();
    let json = serde_json::to_string(&law).unwrap();
    assert_eq!(serde_json::from_str::<PlateFriction>(&json).unwrap(), law);
    let err = serde_json::from_str::<PlateFriction>(r#"{"stiffness": -1.0, "friction": 0.2}"#)
        .unwrap_err();
    assert!(err.to_string().contains("`stiffness` = -1"), "{err}");

    for (rho, g, t, name) in [
        (0.0, G, T, "density"),
        (RHO, -1.0, T, "gravity"),
        (RHO, G, f64::NAN, "thickness"),
    ] {
        let err = PlateFriction::gravity_pressure(rho, g, t).unwrap_err();
        assert_eq!(err.name, name);
    }
    assert_eq!(PlateFriction::gravity_pressure(RHO, 0.0, T), Ok(0.0));

    let hex = hexagon();
    assert_eq!(
        PlateQuadrature::refined(&hex, PlateQuadrature::MAX_LEVELS + 1)
            .unwrap_err()
            .name,
        "levels"
    );
}

#[test]
fn bad_input_is_rejected_and_leaves_the_state_alone() {
    let law = plate();
    let q = PlateQuadrature::new(&pentagon());
    let good = PlateInput {
        rotation: DVec2::from_angle(0.3),
        velocity: DVec2::new(0.01, -0.02),
        angular_velocity: 3.0,
        pressure: pressure(),
        dt: DT,
    };
    let mut state = q.zero_state();
    law.force(&q, &good, &mut state).unwrap();
    let saved = state.clone();
    let cases = [
        (PlateInput { dt: 0.0, ..good }, "dt"),
        (PlateInput { dt: -DT, ..good }, "dt"),
        (
            PlateInput {
                dt: f64::NAN,
                ..good
            },
            "dt",
        ),
        (
            PlateInput {
                pressure: f64::INFINITY,
                ..good
            },
            "pressure",
        ),
        (
            PlateInput {
                angular_velocity: f64::NAN,
                ..good
            },
            "angular_velocity",
        ),
        (
            PlateInput {
                velocity: DVec2::new(f64::NAN, 0.0),
                ..good
            },
            "velocity",
        ),
        (
            PlateInput {
                rotation: DVec2::new(0.0, f64::INFINITY),
                ..good
            },
            "rotation",
        ),
        (
            PlateInput {
                rotation: DVec2::ZERO,
                ..good
            },
            "rotation",
        ),
        (
            PlateInput {
                rotation: DVec2::new(1.0, 0.01),
                ..good
            },
            "rotation",
        ),
    ];
    for (input, name) in cases {
        match law.force(&q, &input, &mut state) {
            Err(PlateInputError::Invalid(e)) => assert_eq!(e.name, name),
            other => panic!("{name}: {other:?}"),
        }
        assert_eq!(state, saved);
    }
    let mut short = saved[..4].to_vec();
    assert_eq!(
        law.force(&q, &good, &mut short),
        Err(PlateInputError::StateLength {
            expected: 15,
            found: 4
        })
    );
    assert_eq!(short, saved[..4]);
    let mut long = vec![DVec2::ZERO; 16];
    assert!(law.force(&q, &good, &mut long).is_err());
}

#[test]
fn pressure_sign_is_ignored_and_zero_pressure_releases_the_springs() {
    // Only |σ_b| enters (eq. 10); off the plate (σ_b = 0) every spring lets go.
    let law = plate();
    let q = PlateQuadrature::new(&hexagon());
    let input = PlateInput {
        rotation: DVec2::X,
        velocity: DVec2::new(0.1, 0.0),
        angular_velocity: 10.0,
        pressure: pressure(),
        dt: DT,
    };
    let (mut a, mut b) = (q.zero_state(), q.zero_state());
    for _ in 0..3 {
        let fa = law.force(&q, &input, &mut a).unwrap();
        let neg = PlateInput {
            pressure: -pressure(),
            ..input
        };
        let fb = law.force(&q, &neg, &mut b).unwrap();
        assert_eq!(fa, fb);
    }
    let off = PlateInput {
        pressure: 0.0,
        ..input
    };
    let f = law.force(&q, &off, &mut a).unwrap();
    assert_eq!(f, PlateForce::default());
    assert!(a.iter().all(|u| *u == DVec2::ZERO));
}
