//! The honeycomb pack of `benches/step.rs`, `optional_parts` and `pack_speed`: regular
//! hexagons of 1 cm circumradius (a vertex on +x, ρ = 7850 kg/m³) on the honeycomb
//! lattice, every neighbour pair pressed together by 0.15 % of the spacing, each slightly
//! turned (a deterministic jitter of ±1 mrad breaks the exact alignment of the faces).

use dem_core::prelude::*;

/// Circumradius of the hexagons (m).
pub const RADIUS: f64 = 0.01;

/// Column and row spacing (m): columns 1.5 r apart, rows 2·apothem apart, both pressed by
/// 0.15 %.
pub fn spacing() -> (f64, f64) {
    let squeeze = 1.0 - 1.5e-3;
    let apothem = RADIUS * 3f64.sqrt() / 2.0;
    (1.5 * RADIUS * squeeze, 2.0 * apothem * squeeze)
}

/// `side` columns of `side` hexagons, odd columns shifted up by one apothem; the first
/// column's centres at x = dx/2, the lowest centre at y = dy/2.
pub fn hexagons(side: usize) -> Result<Vec<Particle>, DemError> {
    let hex = ConvexPolygon::regular(6, RADIUS)?;
    let (dx, dy) = spacing();
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut jitter = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2e-3
    };
    let mut particles = Vec::with_capacity(side * side);
    for c in 0..side {
        for k in 0..side {
            let y = dy * (k as f64 + 0.5 + 0.5 * (c % 2) as f64);
            let pos = DVec2::new(dx * (c as f64 + 0.5), y);
            particles.push(Particle::new(hex.clone(), Pose::new(pos, jitter()), 7850.0));
        }
    }
    Ok(particles)
}

/// The x of the right wall of the box around `side` columns (the left one is at −r/4).
pub fn box_width(side: usize) -> f64 {
    spacing().0 * side as f64 + 0.5 * RADIUS
}
