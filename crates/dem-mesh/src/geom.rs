//! The mesh generators' own planar helpers: deterministic trigonometry and point-list
//! bounds. The general planar routines (clipping, hulls, areas, clean-up) are in
//! [`dem_geom::planar`].

use dem_geom::Aabb;
use glam::DVec2;

/// The bounding box `(min, max)` of a point list (`(+∞, −∞)` for an empty one).
pub(crate) fn bounds(v: &[DVec2]) -> (DVec2, DVec2) {
    Aabb::from_points(v.iter().copied()).map_or(
        (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
        |b| (b.min, b.max),
    )
}

/// `(sin x, cos x)` from basic arithmetic only, so that the result has the same bits on every
/// machine (the platform `libm` may differ in the last bit). Accurate to a few ulp for
/// |x| ≤ 10⁴.
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    // x = k·π/2 + r with |r| ≤ π/4; π/2 split in two parts for an accurate reduction.
    const PI_2_HI: f64 = std::f64::consts::FRAC_PI_2;
    const PI_2_LO: f64 = 6.123_233_995_736_766e-17;
    let k = (x / PI_2_HI).round();
    let r = (x - k * PI_2_HI) - k * PI_2_LO;
    let r2 = r * r;
    // Taylor series to degree 17 / 18: the truncation error at |r| = π/4 is below 1e-17.
    let mut s = 0.0;
    let mut c = 0.0;
    for n in (0..9).rev() {
        let ns = 2 * n + 1; // odd powers: r^(2n+1)/(2n+1)!
        let nc = 2 * n; // even powers: r^(2n)/(2n)!
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        s = s * r2 + sign / factorial(ns);
        c = c * r2 + sign / factorial(nc);
    }
    let s = s * r;
    match (k as i64).rem_euclid(4) {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

fn factorial(n: u32) -> f64 {
    (1..=n).fold(1.0, |acc, k| acc * f64::from(k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_matches_std() {
        for i in -2000..=2000 {
            let x = i as f64 * 0.00731;
            let (s, c) = sin_cos(x);
            assert!((s - x.sin()).abs() < 4e-16, "{x}");
            assert!((c - x.cos()).abs() < 4e-16, "{x}");
        }
    }
}
