//! The contact laws against hand-worked numbers: the formulas of eqs. 5, 7, 8 and 9, the
//! no-tension clamp, the bookkeeping of energy and dissipation, and parameter validation.

use dem_contact::{
    Composite, ContactInput, ContactLaw, ContactPair, CoulombSpring, FengOwen, Frictionless,
    InvalidValue, NormalLaw, TangentialLaw, TillemansHerrmann, ViscousCoulomb,
};
use dem_geom::{Overlap, glam::DVec2};

fn overlap(area: f64, b0: f64) -> Overlap {
    Overlap {
        area,
        contact_line_length: b0,
        normal: DVec2::new(0.6, 0.8),
        ..Default::default()
    }
}

fn input(o: &Overlap, v: DVec2) -> ContactInput<'_> {
    ContactInput {
        overlap: o,
        relative_velocity: v,
        effective_mass: 0.25,
        characteristic_length: 0.02,
        thickness: 0.5,
        dt: 1e-4,
        pair: ContactPair::Particles(3, 7),
    }
}

#[test]
fn tillemans_herrmann_is_eq_5() {
    let law = TillemansHerrmann::new(1e8, 400.0).unwrap();
    let o = overlap(2e-6, 0.01);
    // Approaching at 0.1 m/s along n: v_n = −0.1.
    let v = -0.1 * o.normal;
    let f = law.normal_force(&input(&o, v), &mut ());
    // t·E·A₀/d_c = 0.5·1e8·2e-6/0.02 = 5000; M_eff·γ·|v_n| = 0.25·400·0.1 = 10.
    let at_rest = law.normal_force(&input(&o, DVec2::ZERO), &mut ());
    assert!((at_rest.total - 5000.0).abs() < 1e-9);
    assert!((f.total - 5010.0).abs() < 1e-9);
    // Dissipated power: viscous force 10 N times the approach speed 0.1 m/s.
    assert!((f.damping_power - 1.0).abs() < 1e-12);
    assert_eq!(f.energy, 0.0);
}

#[test]
fn feng_owen_is_eq_7_with_its_potential() {
    let law = FengOwen::new(1e12, 0.0).unwrap();
    let o = overlap(2e-6, 0.01);
    let f = law.normal_force(&input(&o, DVec2::ZERO), &mut ());
    // t·E·A₀·b₀ = 0.5·1e12·2e-6·0.01 = 1e4; W = ½·t·E·A₀² = 0.25·1e12·4e-12 = 1.
    assert!((f.total - 1e4).abs() < 1e-9);
    assert!((f.energy - 1.0).abs() < 1e-15);
    // dW/dA₀ · dA₀/dδ = t·E·A₀·b₀ (dA₀/dδ = b₀): check by a difference in A₀.
    let h = 1e-12;
    let w = |a: f64| {
        law.normal_force(&input(&overlap(a, 0.01), DVec2::ZERO), &mut ())
            .energy
    };
    let dw_da = (w(2e-6 + h) - w(2e-6 - h)) / (2.0 * h);
    assert!((dw_da * 0.01 - f.total).abs() < 1e-6 * f.total);
}

#[test]
fn normal_force_never_pulls() {
    // Separating fast: the dashpot would pull; the force is clamped at zero and the
    // dissipation books only the part applied.
    for law in [
        &TillemansHerrmann::new(1e8, 1e5).unwrap() as &dyn NormalLawDyn,
        &FengOwen::new(1e12, 1e5).unwrap(),
    ] {
        let o = overlap(1e-8, 1e-3);
        let f = law.force(&input(&o, 10.0 * o.normal));
        assert_eq!(f.total, 0.0);
        // The spring alone, at rest.
        let elastic = law.force(&input(&o, DVec2::ZERO)).total;
        assert!(elastic > 0.0);
        // The applied viscous part is −elastic, against a separation of 10 m/s.
        assert!((f.damping_power - elastic * 10.0).abs() < 1e-9 * elastic);
    }
}

/// Object-safe view of the normal laws above for the loop.
trait NormalLawDyn {
    fn force(&self, c: &ContactInput<'_>) -> dem_contact::NormalForce;
}
impl<L: NormalLaw<State = ()>> NormalLawDyn for L {
    fn force(&self, c: &ContactInput<'_>) -> dem_contact::NormalForce {
        self.normal_force(c, &mut ())
    }
}

#[test]
fn viscous_coulomb_is_eq_8() {
    let law = ViscousCoulomb::new(0.3, 200.0).unwrap();
    let o = overlap(1e-6, 0.01);
    let t = o.tangent();
    // Slow: the viscous branch, M_eff·γ_t·|v_t| = 0.25·200·0.01 = 0.5 < μ·f_n = 3.
    let f = law.tangential_force(&input(&o, 0.01 * t), 10.0, &mut ());
    assert!((f.force + 0.5).abs() < 1e-12);
    // Fast: the Coulomb branch, capped at μ·f_n = 3, opposing the motion.
    let f = law.tangential_force(&input(&o, -1.0 * t), 10.0, &mut ());
    assert!((f.force - 3.0).abs() < 1e-12);
    assert!((f.friction_power - 3.0).abs() < 1e-12);
    // At rest: nothing.
    assert_eq!(
        law.tangential_force(&input(&o, DVec2::ZERO), 10.0, &mut ())
            .force,
        0.0
    );
}

#[test]
fn coulomb_spring_sticks_slides_and_books_energy() {
    let law = CoulombSpring::new(2e5, 0.5).unwrap();
    let o = overlap(1e-6, 0.01);
    let v = 0.1 * o.tangent();
    let c = input(&o, v);
    let k = 0.5 * 2e5; // t·E_t
    let mut u = 0.0;
    // Work of the relative motion against the spring force (trapezoidal in the force,
    // exact for a piecewise-linear force history) and the dissipation booked by the law.
    let mut work_in = 0.0;
    let mut previous = 0.0;
    let mut dissipated = 0.0;
    let limit = 0.5 * 4.0;
    for step in 1..=400 {
        let f = law.tangential_force(&c, 4.0, &mut u);
        work_in += -0.5 * (previous + f.force) * 0.1 * c.dt;
        previous = f.force;
        dissipated += f.friction_power * c.dt;
        let trial = 0.1 * c.dt * step as f64;
        if k * trial <= limit {
            // Sticking: the spring stretches with the motion.
            assert!((u - trial).abs() < 1e-15, "step {step}");
            assert!((f.force + k * trial).abs() < 1e-9);
            assert_eq!(f.friction_power, 0.0);
        } else {
            // Sliding: on the Coulomb limit, the spring held at μ·f_n/k.
            assert!((f.force + limit).abs() < 1e-12, "step {step}");
            assert!((u - limit / k).abs() < 1e-15);
        }
        assert!((f.energy - 0.5 * k * u * u).abs() < 1e-15);
    }
    // Work in = stored + dissipated.
    let stored = 0.5 * k * u * u;
    assert!(
        (work_in - stored - dissipated).abs() < 1e-3 * stored,
        "{work_in} vs {stored} + {dissipated}"
    );
}

#[test]
fn composite_adds_the_parts() {
    let law = Composite::new(
        FengOwen::new(1e12, 0.0).unwrap(),
        CoulombSpring::new(2e5, 0.5).unwrap(),
    );
    let o = overlap(2e-6, 0.01);
    let c = input(&o, 0.1 * o.tangent());
    let mut s = Default::default();
    let f = law.force(&c, &mut s);
    assert!((f.normal - 1e4).abs() < 1e-9);
    assert!((f.tangential + 0.5 * 2e5 * 1e-5).abs() < 1e-9);
    assert!((f.energy - (1.0 + 0.5 * 1e5 * 1e-10)).abs() < 1e-12);
    let frictionless = Composite::new(FengOwen::new(1e12, 0.0).unwrap(), Frictionless);
    assert_eq!(frictionless.force(&c, &mut ((), ())).tangential, 0.0);
}

#[test]
fn bad_parameters_name_themselves() {
    let cases: [(Result<(), InvalidValue>, &str, f64); 7] = [
        (
            TillemansHerrmann::new(0.0, 1.0).map(|_| ()),
            "stiffness",
            0.0,
        ),
        (
            TillemansHerrmann::new(1.0, -1.0).map(|_| ()),
            "damping",
            -1.0,
        ),
        (
            FengOwen::new(f64::INFINITY, 0.0).map(|_| ()),
            "stiffness",
            f64::INFINITY,
        ),
        (ViscousCoulomb::new(-0.5, 0.0).map(|_| ()), "friction", -0.5),
        (ViscousCoulomb::new(0.5, -3.0).map(|_| ()), "damping", -3.0),
        (CoulombSpring::new(-2.0, 0.5).map(|_| ()), "stiffness", -2.0),
        (CoulombSpring::new(2.0, -0.1).map(|_| ()), "friction", -0.1),
    ];
    for (r, name, value) in cases {
        let e = r.unwrap_err();
        assert_eq!(e.name, name);
        assert_eq!(e.value, value);
        assert!(e.to_string().contains(name));
    }
    assert!(FengOwen::new(f64::NAN, 0.0).unwrap_err().value.is_nan());
}

#[test]
fn serde_round_trip_validates() {
    let law = Composite::new(
        TillemansHerrmann::new(1e9, 1e5).unwrap(),
        ViscousCoulomb::new(0.5, 10.0).unwrap(),
    );
    let json = serde_json::to_string(&law).unwrap();
    let back: Composite<TillemansHerrmann, ViscousCoulomb> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, law);
    // An invalid value in a file is refused with the parameter's name.
    let bad = r#"{"stiffness": -1e9, "damping": 1e5}"#;
    let err = serde_json::from_str::<TillemansHerrmann>(bad).unwrap_err();
    assert!(err.to_string().contains("stiffness"), "{err}");
}
