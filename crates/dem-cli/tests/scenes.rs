//! The shipped scenes: each parses, checks and runs a few steps; a small scene runs to
//! completion and writes the energy CSV.

use std::path::{Path, PathBuf};

use dem_cli::{RunOptions, SceneFile};

fn scene(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("dem-cli")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Parses, checks, and runs `steps` steps into a scratch folder.
fn check_and_run(name: &str, steps: u64) -> dem_cli::RunReport {
    let file = SceneFile::read(scene(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    let report = file.check().unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(report.particles > 0, "{name}");
    assert!(report.dt <= report.estimate.dt, "{name}: {report}");
    assert!(
        report.steps > steps,
        "{name}: the scene is longer than the test's run"
    );
    let options = RunOptions {
        out: Some(scratch(name)),
        progress: false,
        announce: false,
    };
    let run = file
        .with_steps(steps)
        .run(&options)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(run.steps, steps);
    assert!(run.energy.kinetic.is_finite());
    run
}

#[test]
fn default_scene_checks_and_runs() {
    let file = SceneFile::default_scene();
    let report = file.check().unwrap();
    assert_eq!(report.particles, 120);
    // dt = "estimate" with fraction 0.5 (of the estimate made before the build; the
    // report's is made at the chosen Δt, which the Coulomb spring's stiffness depends on).
    let ratio = report.dt / report.estimate.dt;
    assert!((0.4..=1.0).contains(&ratio), "{report}");
    let path = scene("default.toml");
    assert_eq!(
        std::fs::read_to_string(path).unwrap(),
        dem_cli::DEFAULT_SCENE
    );
    check_and_run("default.toml", 20);
}

#[test]
fn settle_scene_checks_and_runs() {
    let run = check_and_run("settle.toml", 20);
    assert_eq!(run.check.particles, 300);
    assert_eq!(run.check.walls, 3);
    assert!(run.energy.gravity_work > 0.0);
}

#[test]
fn biaxial_scene_checks_and_runs() {
    let run = check_and_run("biaxial.toml", 20);
    assert!(
        (100..250).contains(&run.check.particles),
        "{}",
        run.check.particles
    );
    assert_eq!(run.check.walls, 4);
    assert!(
        run.check
            .model
            .contains("TillemansHerrmann, ViscousCoulomb>, NoCohesion, VelocityVerlet")
    );
}

#[test]
fn glued_nuts_scene_checks_and_runs() {
    let run = check_and_run("glued_nuts.toml", 20);
    assert_eq!(run.check.particles, 22);
    assert!(run.check.bonds > 40, "{}", run.check.bonds);
    assert!(run.check.model.contains("DamageBeam"));
    // The top row is driven: the drivers do work.
    assert!(run.energy.driver_work != 0.0);
}

/// Ten hexagons fall onto a floor for 250 steps; a row every 100 steps and one at the start.
const SMALL: &str = r#"
gravity = [0.0, -9.81]
[specimen.hexagons]
lines = 2
per_line = 5
across_flats = 0.01
gap = 0.001
[material]
density = 2500.0
[contact.normal.feng_owen]
stiffness = 1e10
[[walls]]
half_plane = { point = [0.0, -0.001], normal = [0.0, 1.0] }
[run]
integrator = "verlet"
dt = "estimate"
fraction = 0.2
steps = 250
[output]
every = 100
energy_csv = "ledger.csv"
"#;

#[test]
fn a_run_to_completion_writes_the_energy_csv() {
    let out = scratch("small");
    let file = SceneFile::parse(SMALL, None).unwrap();
    let report = file
        .run(&RunOptions {
            out: Some(out.clone()),
            progress: false,
            announce: false,
        })
        .unwrap();
    assert_eq!(report.steps, 250);
    let path = out.join("ledger.csv");
    assert_eq!(
        report.csv.as_ref().map(|(p, n)| (p.clone(), *n)),
        Some((path.clone(), 3))
    );
    let mut reader = csv::Reader::from_path(&path).unwrap();
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    // The dem-io series: the ledger's columns, then the floor's.
    assert_eq!(header, dem_io::CsvSeries::header(1));
    assert_eq!(header[2], "kinetic_J");
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 3);
    let steps: Vec<&str> = rows.iter().map(|r| &r[0]).collect();
    assert_eq!(steps, ["0", "100", "200"]);
    // The falling hexagons gained kinetic energy from gravity.
    let kinetic: f64 = rows[2][2].parse().unwrap();
    assert!(kinetic > 0.0);
    let time: f64 = rows[2][1].parse().unwrap();
    assert!((time - 200.0 * report.check.dt).abs() < 1e-12);
}

#[test]
fn a_scene_without_output_writes_nothing() {
    let out = scratch("no-output");
    let text = SMALL.split("[output]").next().unwrap();
    let report = SceneFile::parse(text, None)
        .unwrap()
        .with_steps(10)
        .run(&RunOptions {
            out: Some(out.clone()),
            progress: false,
            announce: false,
        })
        .unwrap();
    assert!(report.csv.is_none());
    assert!(!out.exists());
}

/// Every combination of normal law, tangential law, cohesion model and integrator builds
/// (each is its own monomorphised simulation) and takes a few steps.
#[test]
fn every_combination_of_laws_builds_and_steps() {
    let normals = [
        "[contact.normal.feng_owen]\nstiffness = 1e10\ndamping = 10.0",
        "[contact.normal.tillemans_herrmann]\nstiffness = 1e8\ndamping = 100.0",
    ];
    let tangentials = [
        "",
        "[contact.tangential.coulomb_spring]\nstiffness = 1e6\nfriction = 0.3",
        "[contact.tangential.viscous_coulomb]\nfriction = 0.3\ndamping = 100.0",
    ];
    let cohesions = [
        "",
        "[cohesion.brittle_beam]\nyoungs_modulus = 1e8\npoisson_ratio = 0.2\nmax_strain = 0.03\nmax_rotation = 0.05",
        "[cohesion.damage_beam]\nyoungs_modulus = 1e6\nshear_modulus = 4e5\ndamage_strain = 1e-3\nfailure_strain = 0.2",
        "[cohesion.softening_interface]\nnormal_stiffness = 2e12\ntangential_stiffness = 6e11\n\
         tensile_strength = 4e5\nshear_strength = 1.2e6\nnormal_fracture_energy = 50.0\n\
         shear_fracture_energy = 600.0\nfriction_angle = 0.464\ncutoff_angle = 0.1745",
    ];
    let mut models = std::collections::BTreeSet::new();
    for n in normals {
        for t in tangentials {
            for c in cohesions {
                for integrator in ["gear", "verlet"] {
                    let text = format!(
                        "[specimen.hexagons]\nlines = 2\nper_line = 3\nacross_flats = 0.01\n\
                         [material]\ndensity = 2500.0\n{n}\n{t}\n{c}\n\
                         [run]\nintegrator = \"{integrator}\"\ndt = \"estimate\"\nsteps = 5\n"
                    );
                    let file =
                        SceneFile::parse(&text, None).unwrap_or_else(|e| panic!("{text}\n{e}"));
                    let run = file
                        .run(&RunOptions::default())
                        .unwrap_or_else(|e| panic!("{text}\n{e}"));
                    assert_eq!(run.steps, 5);
                    assert_eq!(run.check.bonds > 0, !c.is_empty(), "{text}");
                    models.insert(run.check.model);
                }
            }
        }
    }
    assert_eq!(models.len(), 48);
}

#[test]
fn the_csv_has_a_position_a_displacement_and_a_force_per_wall() {
    let out = scratch("walls");
    let report = SceneFile::parse(SMALL, None)
        .unwrap()
        .run(&RunOptions {
            out: Some(out.clone()),
            progress: false,
            announce: false,
        })
        .unwrap();
    let mut reader = csv::Reader::from_path(out.join("ledger.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 3);
    // The floor does not move; by step 200 the hexagons stand on it.
    let value = |name: &str| rows[2][at(name)].parse::<f64>().unwrap();
    assert_eq!(value("wall0_y_m"), -0.001);
    assert_eq!(value("wall0_dy_m"), 0.0);
    let fy: f64 = rows[2][at("wall0_fy_N")].parse().unwrap();
    assert!(fy < 0.0, "{fy}");
    assert_eq!(report.steps, 250);
}

/// The small scene with every kind of output.
fn with_all_output() -> String {
    SMALL.replace(
        "every = 100\n",
        "csv_every = 50\nvtk_every = 100\ncheckpoint_every = 100\n",
    )
}

#[test]
fn a_resumed_run_ends_as_an_uninterrupted_one_bit_for_bit() {
    let quiet = RunOptions {
        out: None,
        progress: false,
        announce: false,
    };
    let (straight, stopped) = (scratch("straight"), scratch("stopped"));
    let file = SceneFile::parse(&with_all_output(), None).unwrap();
    let whole = file
        .run(&RunOptions {
            out: Some(straight.clone()),
            ..quiet.clone()
        })
        .unwrap();
    assert_eq!(whole.steps, 250);
    assert_eq!(whole.checkpoint, Some(straight.join("checkpoint.ckpt")));
    assert_eq!(whole.vtk.as_ref().map(|v| v.1), Some(3));

    // Stopped after 130 steps (its last checkpoint, at the end), then resumed to 250.
    let part = file
        .clone()
        .with_steps(130)
        .run(&RunOptions {
            out: Some(stopped.clone()),
            ..quiet.clone()
        })
        .unwrap();
    assert_eq!(part.steps, 130);
    let resumed = SceneFile::resume(stopped.join("checkpoint.ckpt"), Some(250), &quiet).unwrap();
    assert_eq!(resumed.resumed_at, Some(130));
    assert_eq!(resumed.steps, 120);
    assert_eq!(resumed.energy, whole.energy);

    // The final states are the same to the bit, and so is every output file.
    for name in ["checkpoint.ckpt", "ledger.csv", "vtk/series.pvd"] {
        let a = std::fs::read(straight.join(name)).unwrap();
        let b = std::fs::read(stopped.join(name)).unwrap();
        assert!(a == b, "{name} differs");
    }
    let frames = dem_io::vtk::read_pvd(straight.join("vtk/series.pvd")).unwrap();
    assert_eq!(frames.len(), 3 * 2); // steps 0, 100, 200: particles and walls
    for d in frames {
        let a = std::fs::read(straight.join("vtk").join(&d.file)).unwrap();
        let b = std::fs::read(stopped.join("vtk").join(&d.file)).unwrap();
        assert!(a == b, "{} differs", d.file);
    }
    // The run file now says 250 steps: resuming again has nothing left to do.
    let again = SceneFile::resume(stopped.join("checkpoint.ckpt"), None, &quiet).unwrap();
    assert_eq!(again.steps, 0);
}

#[test]
fn resuming_needs_the_run_file_and_the_scene_s_laws() {
    let quiet = RunOptions::default();
    let dir = scratch("resume-errors");
    let file = SceneFile::parse(&with_all_output(), None)
        .unwrap()
        .with_steps(20);
    file.run(&RunOptions {
        out: Some(dir.clone()),
        ..quiet.clone()
    })
    .unwrap();
    let checkpoint = dir.join("checkpoint.ckpt");
    // Another law in the run file: the checkpoint's types are named.
    let run_file = dem_cli::run_file(&checkpoint);
    let text = std::fs::read_to_string(&run_file).unwrap();
    std::fs::write(&run_file, text.replace("feng_owen", "tillemans_herrmann")).unwrap();
    let e = SceneFile::resume(&checkpoint, None, &quiet).unwrap_err();
    assert!(
        e.to_string().contains("TillemansHerrmann") && e.to_string().contains("FengOwen"),
        "{e}"
    );
    // No run file.
    std::fs::remove_file(&run_file).unwrap();
    let e = SceneFile::resume(&checkpoint, None, &quiet).unwrap_err();
    assert!(e.to_string().contains("checkpoint.toml"), "{e}");
}

#[test]
fn output_intervals_must_be_positive() {
    for key in ["csv_every", "vtk_every", "checkpoint_every"] {
        let text = SMALL.replace("every = 100\n", &format!("{key} = 0\n"));
        let e = SceneFile::parse(&text, None).unwrap().check().unwrap_err();
        assert_eq!(e.key(), Some(format!("output.{key}").as_str()), "{e}");
    }
}

#[test]
fn plots_are_written_at_the_end_of_a_run_and_named() {
    let out = scratch("plots");
    let scene = SMALL.replace(
        "[output]\n",
        "title = \"ten hexagons\"\n[output]\nplots = true\n",
    );
    // The title is a top-level key: move it before the first table.
    let scene = format!(
        "title = \"ten hexagons\"\n{}",
        scene.replace("title = \"ten hexagons\"\n", "")
    );
    let file = SceneFile::parse(&scene, None).unwrap();
    let report = file
        .run(&RunOptions {
            out: Some(out.clone()),
            progress: false,
            announce: false,
        })
        .unwrap();
    // No bonds: no crack pattern.
    assert_eq!(
        report.plots,
        [out.join("energy.svg"), out.join("specimen.svg")]
    );
    assert!(!out.join("cracks.svg").exists());
    let text = report.to_string();
    assert!(
        text.contains(&format!("wrote {}", out.join("specimen.svg").display())),
        "{text}"
    );
    // The energy chart has the CSV's three rows (steps 0, 100, 200) in each of its five
    // series.
    let energy = std::fs::read_to_string(out.join("energy.svg")).unwrap();
    assert!(energy.contains("ten hexagons: energy") && energy.contains("kinetic"));
    let three = energy
        .split("<polyline")
        .skip(1)
        .filter(|l| {
            let points = l
                .split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            points.split_whitespace().count() == 3
        })
        .count();
    assert_eq!(three, 5, "{energy}");
    let specimen = std::fs::read_to_string(out.join("specimen.svg")).unwrap();
    assert_eq!(specimen.matches("<polygon").count(), 10);
    assert!(specimen.contains("displacement since the start (m)"));
}

#[test]
fn a_bonded_scene_plots_its_crack_pattern() {
    let out = scratch("plots-glued");
    let text = std::fs::read_to_string(scene("glued_nuts.toml")).unwrap();
    let text = text.replace("[output]\n", "[output]\nplots = [\"cracks\"]\n");
    assert!(text.contains("plots = [\"cracks\"]"));
    let report = SceneFile::parse(&text, None)
        .unwrap()
        .with_steps(20)
        .run(&RunOptions {
            out: Some(out.clone()),
            progress: false,
            announce: false,
        })
        .unwrap();
    assert_eq!(report.plots, [out.join("cracks.svg")]);
    assert!(!out.join("energy.svg").exists() && !out.join("specimen.svg").exists());
    let cracks = std::fs::read_to_string(out.join("cracks.svg")).unwrap();
    assert_eq!(cracks.matches("<polygon").count(), 22);
    assert!(cracks.contains("0 broken bonds"), "{cracks}");
}

#[test]
fn an_unknown_plot_is_an_error_naming_the_key() {
    let scene = SMALL.replace("[output]\n", "[output]\nplots = [\"energy\", \"stress\"]\n");
    let e = SceneFile::parse(&scene, None).unwrap_err().to_string();
    assert!(e.contains("plots") && e.contains("stress"), "{e}");
    let scene = SMALL.replace("[output]\n", "[output]\nplots = 3\n");
    let e = SceneFile::parse(&scene, None).unwrap_err().to_string();
    assert!(
        e.contains("plots") && e.contains("true, false or a list"),
        "{e}"
    );
}
