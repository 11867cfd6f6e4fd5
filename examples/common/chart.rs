//! Speed-against-accuracy charts: a log–log scatter plot with one polyline per series, and
//! the formatting shared by the `chart_*` examples' Markdown tables.
#![allow(dead_code)]

use std::fmt::Write as _;

/// A series of (cost, error) points, drawn as markers joined by a line in the given order.
/// Points with a non-positive or non-finite coordinate cannot be drawn on log axes and are
/// left out (the table still reports them).
pub struct LogSeries<'a> {
    pub name: &'a str,
    pub points: &'a [(f64, f64)],
    pub color: &'a str,
}

/// The colours of the chart series, in order.
pub const COLORS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
];

fn drawable(p: &(f64, f64)) -> bool {
    p.0.is_finite() && p.1.is_finite() && p.0 > 0.0 && p.1 > 0.0
}

/// The decades covering [lo, hi] (at least one).
fn decades(lo: f64, hi: f64) -> (i32, i32) {
    let a = lo.log10().floor() as i32;
    let b = (hi.log10().ceil() as i32).max(a + 1);
    (a, b)
}

fn decade_label(k: i32) -> String {
    match k {
        0 => "1".into(),
        1 => "10".into(),
        -1 => "0.1".into(),
        _ => format!("1e{k}"),
    }
}

/// A log–log plot as an SVG document: `x_label` for the cost, `y_label` for the error,
/// optional `notes` (lines of text under the legend).
pub fn log_log_plot(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[LogSeries<'_>],
    notes: &[&str],
) -> String {
    let (w, h) = (840.0, 520.0);
    let (ml, mr, mt, mb) = (80.0, 290.0, 40.0, 60.0);
    let pts = series
        .iter()
        .flat_map(|s| s.points.iter())
        .filter(|p| drawable(p));
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !x0.is_finite() {
        (x0, x1) = (1.0, 10.0);
    }
    if !y0.is_finite() {
        (y0, y1) = (1.0, 10.0);
    }
    let (xa, xb) = decades(x0, x1);
    let (ya, yb) = decades(y0, y1);
    let sx = |x: f64| ml + (x.log10() - xa as f64) / (xb - xa) as f64 * (w - ml - mr);
    let sy = |y: f64| h - mb - (y.log10() - ya as f64) / (yb - ya) as f64 * (h - mt - mb);
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="13">
<rect width="100%" height="100%" fill="white"/>
<text x="{}" y="24" text-anchor="middle" font-size="15">{title}</text>
"#,
        (ml + w - mr) / 2.0
    );
    for k in xa..=xb {
        let x = sx(10f64.powi(k));
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{mt:.1}" x2="{x:.1}" y2="{:.1}" stroke="#ddd"/><text x="{x:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            h - mb,
            h - mb + 18.0,
            decade_label(k)
        );
    }
    for k in ya..=yb {
        let y = sy(10f64.powi(k));
        let _ = writeln!(
            s,
            r##"<line x1="{ml:.1}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#ddd"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            w - mr,
            ml - 6.0,
            y + 4.0,
            decade_label(k)
        );
    }
    let _ = writeln!(
        s,
        r#"<rect x="{ml}" y="{mt}" width="{}" height="{}" fill="none" stroke="black"/>
<text x="{}" y="{}" text-anchor="middle">{x_label}</text>
<text x="18" y="{}" text-anchor="middle" transform="rotate(-90 18 {})">{y_label}</text>"#,
        w - ml - mr,
        h - mt - mb,
        (ml + w - mr) / 2.0,
        h - 15.0,
        (mt + h - mb) / 2.0,
        (mt + h - mb) / 2.0
    );
    let lx = w - mr + 12.0;
    for (k, ser) in series.iter().enumerate() {
        let shown: Vec<(f64, f64)> = ser.points.iter().copied().filter(drawable).collect();
        let path: Vec<String> = shown
            .iter()
            .map(|&(x, y)| format!("{:.2},{:.2}", sx(x), sy(y)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{}" stroke-width="1.4" points="{}"/>"#,
            ser.color,
            path.join(" ")
        );
        for &(x, y) in &shown {
            let _ = writeln!(
                s,
                r#"<circle cx="{:.2}" cy="{:.2}" r="3.2" fill="{}"/>"#,
                sx(x),
                sy(y),
                ser.color
            );
        }
        let ly = mt + 14.0 + 18.0 * k as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{}" stroke-width="2"/><circle cx="{}" cy="{ly}" r="3.2" fill="{}"/><text x="{}" y="{}">{}</text>"#,
            lx + 24.0,
            ser.color,
            lx + 12.0,
            ser.color,
            lx + 30.0,
            ly + 4.0,
            ser.name
        );
    }
    for (k, note) in notes.iter().enumerate() {
        let _ = writeln!(
            s,
            r##"<text x="{lx}" y="{}" font-size="11" fill="#444">{note}</text>"##,
            mt + 30.0 + 18.0 * (series.len() + k) as f64
        );
    }
    s.push_str("</svg>\n");
    s
}

/// Writes `svg` to `path`, creating its directory.
pub fn write_figure(path: &std::path::Path, svg: &str) -> std::io::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(path, svg)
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
