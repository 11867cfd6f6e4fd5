//! The `dem` binary: help, exit codes, where messages go.

use std::path::Path;
use std::process::{Command, Output};

fn dem(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dem"))
        .args(args)
        .current_dir(env!("CARGO_TARGET_TMPDIR"))
        .output()
        .expect("the dem binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn scene(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes")
        .join(name)
        .display()
        .to_string()
}

#[test]
fn help_goes_to_stdout_with_exit_code_0() {
    for args in [
        &["--help"][..],
        &["run", "--help"],
        &["check", "--help"],
        &["resume", "--help"],
    ] {
        let out = dem(args);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        let stdout = text(&out.stdout);
        assert!(stdout.contains("Usage: dem"), "{stdout}");
        assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
    }
    let stdout = text(&dem(&["--help"]).stdout);
    assert!(
        stdout.contains("run") && stdout.contains("check") && stdout.contains("resume"),
        "{stdout}"
    );
    let stdout = text(&dem(&["resume", "--help"]).stdout);
    assert!(
        stdout.contains("CHECKPOINT") && stdout.contains("--steps"),
        "{stdout}"
    );
}

#[test]
fn resume_continues_a_stopped_run_to_its_end() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("dem-cli-resume");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene_file = dir.join("scene.toml");
    let scene_text = std::fs::read_to_string(scene("default.toml"))
        .unwrap()
        .replace("csv_every = 500", "csv_every = 50\ncheckpoint_every = 100")
        .replace("vtk_every = 2500", "vtk_every = 100");
    std::fs::write(&scene_file, scene_text).unwrap();
    let out_dir = dir.join("out");
    let (scene_path, out_path) = (scene_file.to_str().unwrap(), out_dir.to_str().unwrap());
    let run = dem(&["run", scene_path, "--steps", "150", "--out", out_path]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let checkpoint = out_dir.join("checkpoint.ckpt");
    let stdout = text(&run.stdout);
    assert!(stdout.contains("dem resume"), "{stdout}");
    let resumed = dem(&["resume", checkpoint.to_str().unwrap(), "--steps", "300"]);
    assert_eq!(resumed.status.code(), Some(0), "{}", text(&resumed.stderr));
    let stdout = text(&resumed.stdout);
    assert!(
        stdout.contains("resumed at step 150: 150 steps"),
        "{stdout}"
    );
    // Rows at 0, 50, …, 300.
    let csv = std::fs::read_to_string(out_dir.join("energy.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 7, "{csv}");
    assert!(out_dir.join("vtk/particles_000000300.vtu").exists());
    // A checkpoint that is not one.
    let bad = dem(&["resume", scene_path]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(
        text(&bad.stderr).starts_with("dem: "),
        "{}",
        text(&bad.stderr)
    );
}

#[test]
fn bad_usage_exits_with_2() {
    let out = dem(&["frobnicate"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("frobnicate"));
    assert_eq!(dem(&[]).status.code(), Some(2));
}

#[test]
fn a_bad_file_exits_with_1_and_the_message_on_stderr() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("dem-cli-bad");
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    let text_of_scene = std::fs::read_to_string(scene("glued_nuts.toml")).unwrap();
    std::fs::write(
        &bad,
        text_of_scene.replace("friction = 0.29", "frition = 0.29"),
    )
    .unwrap();
    for command in ["check", "run"] {
        let out = dem(&[command, bad.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(1), "{command}");
        let stderr = text(&out.stderr);
        assert!(
            stderr.starts_with("dem: TOML parse error at line"),
            "{stderr}"
        );
        assert!(stderr.contains("frition"), "{stderr}");
    }
    let out = dem(&["check", "no/such/file.toml"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(text(&out.stderr).contains("no/such/file.toml"));
}

#[test]
fn check_prints_the_estimate() {
    let out = dem(&["check", &scene("glued_nuts.toml")]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(stdout.contains("22 particles"), "{stdout}");
    assert!(stdout.contains("stable step estimate: "), "{stdout}");
    assert!(stdout.contains("ok: the scene is valid"), "{stdout}");
}

#[test]
fn run_without_a_file_runs_the_default_scene() {
    let out_dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("dem-cli-default");
    let _ = std::fs::remove_dir_all(&out_dir);
    let out = dem(&["run", "--steps", "300", "--out", out_dir.to_str().unwrap()]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        stdout.contains("the default scene: random polygons"),
        "{stdout}"
    );
    assert!(stdout.contains("300 steps"), "{stdout}");
    assert!(stdout.contains("energy ledger at the end"), "{stdout}");
    // Rows at steps 0 (and every 500: none more in 300 steps).
    let csv = std::fs::read_to_string(out_dir.join("energy.csv")).unwrap();
    assert_eq!(csv.lines().count(), 2, "{csv}");
}
