//! Speed-against-accuracy charts: log–log charts of error against cost (drawn by
//! `dem-plot`), and the formatting shared by the `chart_*` examples' Markdown tables.
#![allow(dead_code)]

use dem_plot::{Colour, Legend, LineChart, Scale, Series};

/// A series of (cost, error) points, drawn as markers joined by a line in the given order.
/// Points with a non-positive or non-finite coordinate cannot be drawn on log axes and are
/// left out by `dem-plot` (the table still reports them).
pub struct LogSeries<'a> {
    pub name: &'a str,
    pub points: &'a [(f64, f64)],
    pub color: Colour,
}

/// The colours of the chart series, in order.
pub const COLORS: [Colour; 8] = dem_plot::PALETTE;

/// A log–log chart with markers: `x_label` for the cost, `y_label` for the error, optional
/// `notes` (lines of text beside the plot), the legend below the plot's data.
pub fn log_log_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[LogSeries<'_>],
    notes: &[&str],
) -> LineChart {
    let mut chart = LineChart::new(title, x_label, y_label)
        .scales(Scale::Log, Scale::Log)
        .legend(Legend::LowerLeft)
        .size(960, 560);
    chart.series = series
        .iter()
        .map(|s| {
            Series::new(s.name, s.points.to_vec())
                .colour(s.color)
                .markers()
        })
        .collect();
    chart.notes = notes.iter().map(|n| n.to_string()).collect();
    chart
}

/// Writes `chart` to `path`, creating its directory.
pub fn write_figure(path: &std::path::Path, chart: &LineChart) -> Result<(), dem_plot::PlotError> {
    dem_plot::write_line_chart(path, chart)
}

/// A number for a table: three significant digits, or the text of a failed run.
pub fn cell(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.3e}")
    } else {
        "—".into()
    }
}

/// The table text of a run that failed: for a run guard trip its step and reason, the
/// energy reason shortened to the fraction it reached (the rest of the guard's message is
/// advice for an interactive user).
pub fn failure(e: &dem_core::DemError) -> String {
    use dem_core::{DemError, TripReason};
    match e {
        DemError::Guard(trip) => {
            let why = match trip.reason {
                TripReason::EnergyWithoutSource {
                    residual,
                    scale,
                    limit,
                    ..
                } => format!(
                    "energy without a source, {:.2} of the energy passed (limit {limit})",
                    residual / scale
                ),
                other => other.to_string(),
            };
            format!("unstable: run guard at step {}: {why}", trip.step)
        }
        other => format!("unstable: {other}"),
    }
}

/// A table cell's text with its bars escaped (|Δe| would end the cell).
fn escaped(text: &str) -> String {
    text.replace('|', "\\|")
}

/// One Markdown table row.
pub fn row(cells: &[String]) -> String {
    let cells: Vec<String> = cells.iter().map(|c| escaped(c)).collect();
    format!("| {} |", cells.join(" | "))
}

/// The header and separator of a Markdown table.
pub fn header(names: &[&str]) -> String {
    let names: Vec<String> = names.iter().map(|n| escaped(n)).collect();
    let sep: Vec<&str> = names.iter().map(|_| "---").collect();
    format!("| {} |\n| {} |", names.join(" | "), sep.join(" | "))
}

/// `n` × `n` random polygons (5–8 vertices, mean radius `radius`) on a square grid filling
/// the box [−`half`, `half`]², thrown in random directions at `speed` with spins up to
/// ±`spin` (seeded: the same scene each run).
pub fn thrown_polygons(
    seed: u64,
    n: usize,
    half: f64,
    radius: f64,
    speed: f64,
    spin: f64,
) -> Vec<dem_core::Particle> {
    use dem_core::prelude::*;
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let pitch = 2.0 * half / n as f64;
    (0..n * n)
        .map(|k| {
            let c = DVec2::new(
                -half + pitch * ((k % n) as f64 + 0.5),
                -half + pitch * ((k / n) as f64 + 0.5),
            );
            let v = DVec2::from_angle(rng.random_range(0.0..std::f64::consts::TAU)) * speed;
            Particle::new(
                super::random_polygon(&mut rng, radius),
                Pose::new(c, rng.random_range(0.0..std::f64::consts::TAU)),
                2500.0,
            )
            .with_velocity(v, rng.random_range(-spin..spin))
        })
        .collect()
}

/// The four walls of the box [−`half`, `half`]², normals inwards.
pub fn box_walls(half: f64) -> Result<Vec<dem_core::geom::Wall>, dem_core::DemError> {
    use dem_core::prelude::*;
    [DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y]
        .into_iter()
        .map(|n| Ok(Wall::half_plane(-n * half, n)?))
        .collect()
}
