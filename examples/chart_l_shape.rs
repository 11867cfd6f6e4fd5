//! The load–displacement curves of several `l_shape` runs in one chart, over a window of
//! the displacement: the post-peak study of `docs/l-shape.md`.
//!
//! ```text
//! cargo run --release --example chart_l_shape -- [--from MM] [--to MM] [--out FILE] NAME=DIR...
//!   --from MM, --to MM  the displacement window in mm (default: all of every record)
//!   --out FILE          the SVG to write (default docs/figures/l_shape_post_peak.svg)
//!   --line NAME=K       also a straight line through the origin, F = K·u, K in MN/m per
//!                       mm, over the window (a secant stiffness)
//!   NAME=DIR            a curve named NAME from DIR/load_displacement.csv (the output of
//!                       `l_shape --out DIR`)
//! ```

mod common;

use common::cli::{self, Args};
use dem_core::DemError;
use dem_plot::{LineChart, Series};
use std::path::PathBuf;

struct Options {
    from: f64,
    to: f64,
    out: PathBuf,
    runs: Vec<(String, PathBuf)>,
    lines: Vec<(String, f64)>,
}

fn options() -> Result<Options, String> {
    let mut o = Options {
        from: f64::NEG_INFINITY,
        to: f64::INFINITY,
        out: PathBuf::from("docs/figures/l_shape_post_peak.svg"),
        runs: Vec::new(),
        lines: Vec::new(),
    };
    let mut args = Args::new();
    while let Some(flag) = args.flag() {
        match flag.as_str() {
            "--from" => o.from = args.non_negative(&flag)?,
            "--to" => o.to = args.positive(&flag)?,
            "--out" => o.out = PathBuf::from(args.value(&flag)?),
            "--line" => {
                let v = args.value(&flag)?;
                let (name, k) = v
                    .split_once('=')
                    .ok_or(format!("--line is NAME=K, got {v}"))?;
                let k: f64 = k.parse().map_err(|e| format!("--line {v}: {e}"))?;
                o.lines.push((name.to_owned(), k));
            }
            run if !run.starts_with('-') && run.contains('=') => {
                let (name, dir) = run.split_once('=').expect("contains '='");
                o.runs.push((name.to_owned(), PathBuf::from(dir)));
            }
            other => {
                return Err(cli::unknown(
                    other,
                    "usage: chart_l_shape [--from MM] [--to MM] [--out FILE] [--line NAME=K] \
                     NAME=DIR...",
                ));
            }
        }
    }
    if o.runs.is_empty() {
        return Err("chart_l_shape: give at least one NAME=DIR".into());
    }
    Ok(o)
}

fn main() {
    cli::main_with("chart_l_shape", options, run);
}

/// (displacement in mm, load in MN/m) of `dir/load_displacement.csv` within the window.
fn curve(o: &Options, dir: &std::path::Path) -> Result<Vec<(f64, f64)>, DemError> {
    let text = std::fs::read_to_string(dir.join("load_displacement.csv"))?;
    let mut points = Vec::new();
    for line in text.lines().skip(1) {
        let mut cols = line.split(',').skip(1).map(str::parse::<f64>);
        if let (Some(Ok(u)), Some(Ok(f))) = (cols.next(), cols.next()) {
            let u = u * 1e3;
            if u >= o.from && u <= o.to {
                points.push((u, f * 1e-6));
            }
        }
    }
    Ok(points)
}

fn run(o: &Options) -> Result<(), DemError> {
    let mut curves = o
        .runs
        .iter()
        .map(|(_, dir)| curve(o, dir))
        .collect::<Result<Vec<_>, _>>()?;
    // The lines span the displacements the curves cover.
    let (lo, hi) = curves
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    for (_, k) in &o.lines {
        curves.push(vec![(lo, k * lo), (hi, k * hi)]);
    }
    let names = o
        .runs
        .iter()
        .map(|(n, _)| n)
        .chain(o.lines.iter().map(|(n, _)| n));
    let mut chart = LineChart::new(
        "L-shape test after the first break: load against displacement",
        "displacement of the loaded edge (mm)",
        "load (MN per m of thickness)",
    );
    chart.series = names
        .zip(&curves)
        .enumerate()
        .map(|(k, (name, points))| {
            Series::new(name.as_str(), points.clone())
                .colour(dem_plot::PALETTE[k % dem_plot::PALETTE.len()])
        })
        .collect();
    dem_plot::write_line_chart(&o.out, &chart).map_err(|e| DemError::observer(e.to_string()))?;
    println!("wrote {}", o.out.display());
    Ok(())
}
