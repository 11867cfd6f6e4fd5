//! Every bad scene is refused with a message naming the key, and its line where the file
//! has it; nothing is built or run.

use dem_cli::{SceneError, SceneFile};

/// A valid scene; the lines matter (counted from 1).
const BASE: &str = r#"title = "base"
gravity = [0.0, -9.81]
[specimen.random_lattice]
width = 0.05
height = 0.05
spacing = 0.01
seed = 3
[material]
density = 2500.0
[contact.normal.tillemans_herrmann]
stiffness = 1e8
damping = 1e3
[contact.tangential.coulomb_spring]
stiffness = 1e6
friction = 0.3
[[walls]]
half_plane = { point = [0.0, 0.0], normal = [0.0, 1.0] }
[[walls]]
half_plane = { point = [0.05, 0.0], normal = [-1.0, 0.0] }
motion = { velocity = [-0.01, 0.0] }
[run]
integrator = "verlet"
dt = "estimate"
steps = 10
"#;

/// BASE with `from` replaced by `to` (which must be there).
fn with(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from}");
    BASE.replacen(from, to, 1)
}

/// The error of parsing and checking `text`.
fn error(text: &str) -> SceneError {
    match SceneFile::parse(text, None) {
        Err(e) => e,
        Ok(file) => file.check().expect_err("the scene should be refused"),
    }
}

#[test]
fn the_base_scene_is_valid() {
    let report = SceneFile::parse(BASE, None).unwrap().check().unwrap();
    assert!(report.particles > 10);
}

#[test]
fn an_unknown_key_is_named_with_its_line() {
    let e = error(&with(
        "density = 2500.0",
        "density = 2500.0\ncolour = \"red\"",
    ));
    let msg = e.to_string();
    assert!(matches!(e, SceneError::Syntax { .. }), "{msg}");
    assert_eq!(e.line(), Some(10), "{msg}");
    assert!(msg.contains("unknown field `colour`"), "{msg}");
    assert!(msg.contains("line 10"), "{msg}");
}

#[test]
fn an_unknown_table_is_named_with_its_line() {
    let e = error(&with("[run]", "[plates]\nstiffness = 1.0\n[run]"));
    let msg = e.to_string();
    assert!(msg.contains("plates") && msg.contains("line 21"), "{msg}");
}

#[test]
fn a_misspelled_key_is_named_with_its_line_and_the_right_spelling() {
    let e = error(&with("stiffness = 1e8", "stifness = 1e8"));
    let msg = e.to_string();
    assert_eq!(e.line(), Some(11), "{msg}");
    // toml lists the keys the table takes.
    assert!(
        msg.contains("stifness") && msg.contains("available keys: stiffness"),
        "{msg}"
    );
}

#[test]
fn a_misspelled_choice_is_named_with_its_line() {
    let e = error(&with(
        "[contact.normal.tillemans_herrmann]",
        "[contact.normal.tillemans_hermann]",
    ));
    let msg = e.to_string();
    assert_eq!(e.line(), Some(10), "{msg}");
    assert!(
        msg.contains("tillemans_hermann") && msg.contains("feng_owen"),
        "{msg}"
    );
    let e = error(&with(
        "integrator = \"verlet\"",
        "integrator = \"leapfrog\"",
    ));
    assert_eq!(e.line(), Some(22), "{e}");
    assert!(e.to_string().contains("leapfrog"), "{e}");
}

#[test]
fn a_missing_required_key_is_named() {
    let e = error(&with("density = 2500.0\n", ""));
    let msg = e.to_string();
    assert!(matches!(e, SceneError::Syntax { .. }), "{msg}");
    assert!(msg.contains("missing field `density`"), "{msg}");
    assert!(msg.contains("line 8"), "{msg}"); // the [material] table
    let e = error(&with("steps = 10\n", ""));
    assert_eq!(e.key(), Some("run.steps"), "{e}");
    assert!(e.to_string().contains("`steps` or `time`"), "{e}");
}

#[test]
fn a_negative_stiffness_is_named_with_its_key_and_line() {
    let e = error(&with("stiffness = 1e8", "stiffness = -1e8"));
    assert_eq!(
        e.key(),
        Some("contact.normal.tillemans_herrmann.stiffness"),
        "{e}"
    );
    assert_eq!(e.line(), Some(11), "{e}");
    assert_eq!(
        e.to_string(),
        "line 11: `contact.normal.tillemans_herrmann.stiffness` = -100000000: \
         must be positive and finite (TillemansHerrmann)"
    );
    let e = error(&with("friction = 0.3", "friction = -0.3"));
    assert_eq!(
        e.key(),
        Some("contact.tangential.coulomb_spring.friction"),
        "{e}"
    );
    assert_eq!(e.line(), Some(15), "{e}");
}

#[test]
fn a_wrong_type_is_named_with_its_line() {
    let e = error(&with("stiffness = 1e8", "stiffness = \"hard\""));
    let msg = e.to_string();
    assert!(matches!(e, SceneError::Syntax { .. }), "{msg}");
    assert_eq!(e.line(), Some(11), "{msg}");
    assert!(
        msg.contains("stiffness = \"hard\"") && msg.contains("invalid type"),
        "{msg}"
    );
    let e = error(&with("seed = 3", "seed = 3.5"));
    assert_eq!(e.line(), Some(7), "{e}");
    let e = error(&with("dt = \"estimate\"", "dt = \"small\""));
    assert_eq!(e.line(), Some(23), "{e}");
    assert!(e.to_string().contains("\"estimate\""), "{e}");
}

#[test]
fn a_syntax_error_shows_its_line() {
    let e = error(&with("density = 2500.0", "density = = 2500.0"));
    assert_eq!(e.line(), Some(9), "{e}");
    assert!(e.to_string().contains("line 9"), "{e}");
}

#[test]
fn out_of_range_numbers_of_every_table_are_named() {
    for (from, to, key, line) in [
        (
            "density = 2500.0",
            "density = 0.0",
            "material.density",
            Some(9),
        ),
        (
            "spacing = 0.01",
            "spacing = -0.01",
            "specimen.random_lattice.spacing",
            Some(6),
        ),
        (
            "seed = 3",
            "seed = 3\njitter = 1.5",
            "specimen.random_lattice.jitter",
            Some(8),
        ),
        (
            "width = 0.05",
            "width = 0.0",
            "specimen.random_lattice.width",
            Some(4),
        ),
        (
            "damping = 1e3",
            "damping = -1.0",
            "contact.normal.tillemans_herrmann.damping",
            Some(12),
        ),
        (
            "steps = 10",
            "steps = 10\nfraction = 1.5",
            "run.fraction",
            Some(25),
        ),
        ("steps = 10", "time = -1.0", "run.time", Some(24)),
        (
            "velocity = [-0.01, 0.0]",
            "velocity = [nan, 0.0]",
            "walls[1].motion.velocity",
            Some(20),
        ),
        (
            "normal = [-1.0, 0.0]",
            "normal = [0.0, 0.0]",
            "walls[1].half_plane.normal",
            Some(19),
        ),
        (
            "gravity = [0.0, -9.81]",
            "gravity = [0.0, inf]",
            "gravity",
            Some(2),
        ),
    ] {
        let e = error(&with(from, to));
        assert_eq!(e.key(), Some(key), "{to}: {e}");
        assert_eq!(e.line(), line, "{to}: {e}");
        assert!(e.to_string().contains(key), "{e}");
    }
}

#[test]
fn contradictions_are_named() {
    let e = error(&with("dt = \"estimate\"", "dt = 1e-7\nfraction = 0.5"));
    assert_eq!(e.key(), Some("run.fraction"), "{e}");
    let e = error(&with(
        "half_plane = { point = [0.0, 0.0], normal = [0.0, 1.0] }",
        "half_plane = { point = [0.0, 0.0], normal = [0.0, 1.0] }\nsegment = { start = [0.0, 0.0], end = [1.0, 0.0] }",
    ));
    assert_eq!(e.key(), Some("walls[0]"), "{e}");
    assert_eq!(e.line(), Some(16), "{e}");
    let servo = "motion.servo = { pressure = 1e5, between = [0, 7], gain = 1e-7, max_speed = 0.1 }";
    let e = error(&with("motion = { velocity = [-0.01, 0.0] }", servo));
    assert_eq!(e.key(), Some("walls[1].motion.servo.between"), "{e}");
    let servo = "motion.servo = { pressure = 1e5, between = [0, 1], gain = 1e-7, max_speed = 0.1 }";
    let e = error(&with("motion = { velocity = [-0.01, 0.0] }", servo));
    assert_eq!(e.key(), Some("walls[1].motion.servo.between"), "{e}"); // wall 1 itself
    let servo = "motion.servo = { force = 1e3, gain = 0.0, max_speed = 0.1 }";
    let e = error(&with("motion = { velocity = [-0.01, 0.0] }", servo));
    assert_eq!(e.key(), Some("walls[1].motion.servo.gain"), "{e}");
    assert_eq!(e.line(), Some(20), "{e}");
    let servo = "motion.servo = { pressure = 1e5, gain = 1e-7, max_speed = 0.1 }";
    let e = error(&with("motion = { velocity = [-0.01, 0.0] }", servo));
    assert_eq!(e.key(), Some("walls[1].motion.servo.between"), "{e}");
}

#[test]
fn cohesion_keys_are_checked() {
    let beam = "[cohesion.damage_beam]\nyoungs_modulus = 1e6\npoisson_ratio = 0.2\ndamage_strain = 0.01\nfailure_strain = 0.005\n[[walls]]";
    let e = error(&with("[[walls]]", beam));
    assert_eq!(e.key(), Some("cohesion.damage_beam.failure_strain"), "{e}");
    assert_eq!(e.line(), Some(20), "{e}");
    assert!(e.to_string().contains("must exceed damage_strain"), "{e}");
    let beam = "[cohesion.brittle_beam]\nyoungs_modulus = 1e6\nmax_strain = 0.01\nmax_rotation = 0.05\n[[walls]]";
    let e = error(&with("[[walls]]", beam));
    assert_eq!(e.key(), Some("cohesion.brittle_beam.shear_modulus"), "{e}");
    let beam = "[cohesion.brittle_beam]\nyoungs_modulus = 1e6\npoisson_ratio = 0.7\nmax_strain = 0.01\nmax_rotation = 0.05\n[[walls]]";
    let e = error(&with("[[walls]]", beam));
    assert_eq!(e.key(), Some("cohesion.brittle_beam.poisson_ratio"), "{e}");
    assert_eq!(e.line(), Some(18), "{e}");
}

#[test]
fn the_library_checks_of_the_built_scene_name_their_key() {
    // A time step beyond the estimate.
    let e = error(&with("dt = \"estimate\"", "dt = 1e-2"));
    let msg = e.to_string();
    assert!(matches!(e, SceneError::Simulation { .. }), "{msg}");
    assert!(
        msg.starts_with("line 23: `run.dt`: Δt = 1e-2 s exceeds the largest stable step"),
        "{msg}"
    );
    // A group the specimen does not have.
    let e = error(&with(
        "[run]",
        "[[motion]]\ngroup = \"middle\"\ny = 0.0\n[run]",
    ));
    assert_eq!(e.key(), Some("motion[0].group"), "{e}");
    assert!(e.to_string().contains("top"), "{e}");
}
