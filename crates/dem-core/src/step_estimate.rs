//! The largest stable time step of a scene, estimated from its stiffest and most damped
//! mode.
//!
//! # The estimate
//!
//! Linearised about its state, a scene is M ẍ = −K x − C ẋ. Its fastest mode sets the
//! step: an explicit integrator is stable while every mode, an oscillator
//! ẍ = −ω² x − γ ẋ, is inside the method's stability region
//! ([`Integrator::stable_step`]: ω²Δt² + 2γΔt ≤ 4 for velocity Verlet, about
//! ωΔt ≤ 0.31 and γΔt ≤ 0.16 for Gear). ω² of the fastest mode is bounded by the block
//! form of Gershgorin's theorem on the mass-scaled stiffness A = M^{-1/2} K M^{-1/2}, in
//! 3 × 3 blocks (x, y, φ) per particle: every eigenvalue lies within ‖A_ij‖₂ summed over
//! the neighbours j of an eigenvalue of some diagonal block A_ii, so
//!
//! ```text
//! ω² ≤ max over particles i of  λ_max(A_ii) + Σ_j ‖A_ij‖₂
//! ```
//!
//! and γ of the most damped mode likewise, from the damping per degree of freedom. Mass
//! scaling keeps the bound independent of the units (a rotation and a translation are
//! compared through √(m·Θ)); the blocks keep a particle's translations and rotation
//! together instead of adding their couplings entry by entry. What enters A_ii and the
//! coupling blocks:
//!
//! * **Contacts**, anticipated rather than counted, since a pack's contacts come and go:
//!   particle i is assumed to carry z_i = min(its edges, 6, what it may touch: the other
//!   particles and the walls) face contacts, each as stiff as a face contact along its
//!   longest edge with an equal particle. That contact is built (the particle and its
//!   mirror image across that edge, overlapping by 10⁻⁴ of its diameter: a lightly loaded
//!   contact) and its stiffness and damping are measured on the scene's own contact law by
//!   central differences of the force and torque on i: so every law, the user's own
//!   included, is linearised as it is, normal and tangential parts alike (an incremental
//!   tangential spring such as eq. 9's shows up as the part of ∂F/∂v that grows with Δt,
//!   and is counted as a stiffness). The contact's normal, tangential and rotational
//!   stiffness k_n, k_t, k_φ (and damping likewise) are then placed on the particle's own
//!   faces where they hurt most: for each direction u (the face normals and 64 directions
//!   over the half circle) the z_i faces whose contact stiffens u most, k_n(n·u)² +
//!   k_t(1 − (n·u)²) each, are summed, a contact with another particle counted twice
//!   (the partner moves against it: its coupling block) and one with a wall once, as many
//!   as possible taken to be with particles (a wall contact is linearised as one, with
//!   the wall's pair properties: eq. 6's effective mass and characteristic length against
//!   a wall); A_ii gets the largest sum over u divided by m_i on x and y, and
//!   (2·z_particles + z_walls)·k_φ/Θ_i on φ. The damping of a contact with a particle
//!   scales with the effective mass M_eff, which grows with the partner's mass: its row,
//!   M_eff·γ·(1/m_i + 1/√(m_i m_j)), is (r + √r)/(1 + r) times that with an equal
//!   partner (r = m_j/m_i), up to (1 + √2)/2 at r = 3 + 2√2; the damping is raised by the
//!   worst factor over the masses present in the scene (1 when all are equal). This is exact for two
//!   equal particles face to face (ω² = 2k_n/m), a chain, a square between two walls
//!   (2k_n/m) and the hexagonal pack (6(k_n + k_t)/m, the M point of its Brillouin zone).
//!   A face contact along the longest edge is the stiffest a convex particle can have (a
//!   vertex contact is softer: its contact line is short), and six equal neighbours are
//!   the most that fit around a particle in 2-D.
//! * **Bonds**, as they are: each bond's tangent stiffness
//!   ([`CohesionModel::tangent_stiffness`],
//!   axial, shear and bending terms together), scaled by 1/√(m_α m_β): its two diagonal
//!   blocks add to the particles' A_ii, the spectral norm of its coupling block to both
//!   particles' sums. Prescribed degrees of freedom are left out (a fixed neighbour is a
//!   wall).
//! * **Background plate**: its spring E_b·A against the mass ρ·t·A (and E_b·J against
//!   ρ·t·J), ω_b² = E_b·A/m (eq. 10), on the diagonal.
//!
//! The step is the smallest [`Integrator::stable_step`] over the particles, each with its
//! own (ω, γ); [`StepEstimate`] names the particle, the motion (the eigenvector of its
//! block) and what stiffens it most. The estimate is made once (at build time, and by
//! [`Simulation::stable_dt`](crate::Simulation::stable_dt)), not per step.
//!
//! # How far from the true limit
//!
//! Gershgorin bounds the fastest mode from above, so the estimate errs on the safe side;
//! how far is measured by running past it (`examples/step_estimate.rs`, table in
//! `docs/stability.md`). The brittle beam lattice of the L-shape test (1876 cells) is
//! stable at its estimate of 2.26e-6 s and runs away at 1.1 times it. The check at build
//! time therefore refuses every step beyond the estimate itself: a run there may be
//! stable, but not with a margin.

use dem_cohesion::CohesionModel;
use dem_contact::{ContactInput, ContactLaw, ContactPair};
use dem_geom::{
    ConvexPolygon,
    glam::{DVec2, DVec3},
    overlap_relative,
};
use dem_integrate::{Dof, Integrator};
use rayon::prelude::*;

use crate::background::BackgroundPlate;
use crate::bodies::Bodies;
use crate::bonds::kinematics;
use crate::particle::{PRESCRIBED_ROTATION, PRESCRIBED_X, PRESCRIBED_Y};
use crate::{DemError, Simulation};

/// The motion of a particle that a mode is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModeMotion {
    /// Translation of the centre of mass.
    Translation,
    /// Rotation about the centre of mass.
    Rotation,
}

/// What stiffens or damps a mode most.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModeSource {
    /// The contacts the particle may carry.
    Contacts,
    /// The particle's bonds.
    Bonds,
    /// The background plate.
    BackgroundPlate,
}

/// The largest stable time step of a scene and the mode that sets it (the
/// [module docs](self) derive how it is estimated).
///
/// ```
/// use dem_core::prelude::*;
/// use dem_core::ModeMotion;
/// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
/// let sq = ConvexPolygon::rectangle(0.01, 0.01).unwrap();
/// let mut builder = Simulation::builder(law)
///     .particle(Particle::new(sq, Pose::default(), 1000.0))
///     .integrator(VelocityVerlet)
///     .dt(1e-6);
/// for n in [DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y] {
///     builder = builder.wall(Wall::half_plane(-0.0051 * n, n).unwrap());
/// }
/// let e = builder.build().unwrap().stable_dt();
/// // In a box it may touch four walls: face contacts of k = E·b² = 1e6 N/m on a 0.1 kg
/// // square, two of them along each axis: ω² = 2·k/m.
/// assert!((e.omega - (2.0 * 1e6 / 0.1f64).sqrt()).abs() < 1e-3 * e.omega);
/// assert_eq!(e.dt, 2.0 / e.omega); // Verlet, undamped
/// assert_eq!(e.motion, ModeMotion::Translation);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepEstimate {
    /// The largest stable Δt (s in SI): infinite when nothing in the scene is stiff.
    pub dt: f64,
    /// The integrator it is for.
    pub integrator: &'static str,
    /// The particle whose mode sets it.
    pub particle: usize,
    /// Its motion in that mode.
    pub motion: ModeMotion,
    /// What stiffens the mode most (or damps it most, when damping sets the step).
    pub source: ModeSource,
    /// The mode's angular frequency ω (1/s in SI).
    pub omega: f64,
    /// The mode's damping rate γ (1/s in SI).
    pub damping_rate: f64,
}

impl std::fmt::Display for StepEstimate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let motion = match self.motion {
            ModeMotion::Translation => "translation",
            ModeMotion::Rotation => "rotation",
        };
        let source = match self.source {
            ModeSource::Contacts => "its contacts",
            ModeSource::Bonds => "its bonds",
            ModeSource::BackgroundPlate => "the background plate",
        };
        write!(
            f,
            "{:.3e} s for {}: the {motion} of particle {} (ω = {:.3e} 1/s, γ = {:.3e} 1/s), set by {source}",
            self.dt, self.integrator, self.particle, self.omega, self.damping_rate
        )
    }
}

/// What the estimate reads of a scene.
pub(crate) struct EstimateInput<'a, B: CohesionModel> {
    pub bodies: &'a Bodies,
    pub dofs: &'a [Dof],
    pub bonds: (&'a [[u32; 2]], &'a [B::Bond]),
    pub plate: Option<&'a BackgroundPlate>,
    /// Number of walls (with the other particles, what a particle may touch).
    pub walls: usize,
    /// The scene's time step, at which incremental laws are linearised.
    pub dt: f64,
    /// Per particle: removed (empty while none is). Removed particles touch nothing: they
    /// are no partners and set no mass ratio (their own modes are skipped as fixed).
    pub gone: &'a [bool],
}

/// One particle's share of the mass-scaled matrices, for the block Gershgorin bound:
/// the 3 × 3 diagonal block of M^{-1/2}KM^{-1/2} over (x, y, φ) split by source, the sum
/// of the spectral norms of its off-diagonal blocks (its bonds to other particles), and
/// the damping rate of each degree of freedom.
#[derive(Clone, Copy, Debug, Default)]
struct Rows {
    /// `[contacts, bonds, plate]`: diagonal blocks.
    block: [Mat3; 3],
    /// Σ ‖A_ij‖₂ over the particle's bonds.
    radius: f64,
    /// Damping rate bound of x, y, φ (contacts).
    damping: [f64; 3],
}

/// A 3 × 3 matrix.
type Mat3 = [[f64; 3]; 3];

/// The diagonal matrix of `d`.
fn diagonal(d: [f64; 3]) -> Mat3 {
    [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
}

/// The largest eigenvalue of the symmetric `m` and its unit eigenvector (cyclic Jacobi
/// rotations to round-off; an empty or zero matrix gives 0).
fn largest_eigen(m: &Mat3) -> (f64, [f64; 3]) {
    let mut a = *m;
    let mut v = diagonal([1.0; 3]);
    for _ in 0..32 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let scale = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= 1e-15 * scale || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = 0.5 * (a[q][q] - a[p][p]) / a[p][q];
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let (c, s) = {
                let c = 1.0 / (t * t + 1.0).sqrt();
                (c, t * c)
            };
            // A ← JᵀAJ: the columns p and q, then the rows.
            for row in &mut a {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (rp, rq) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * rp[k] - s * rq[k];
                a[q][k] = s * rp[k] + c * rq[k];
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let k = (0..3)
        .max_by(|&x, &y| a[x][x].total_cmp(&a[y][y]))
        .unwrap_or(0);
    (a[k][k], [v[0][k], v[1][k], v[2][k]])
}

/// ‖m‖₂, the largest singular value of `m`.
fn spectral_norm(m: &Mat3) -> f64 {
    let mut mtm = [[0.0; 3]; 3];
    for (r, row) in mtm.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| m[k][r] * m[k][c]).sum();
        }
    }
    largest_eigen(&mtm).0.max(0.0).sqrt()
}

/// vᵀ m v.
fn quadratic(m: &Mat3, v: &[f64; 3]) -> f64 {
    (0..3)
        .map(|r| (0..3).map(|c| v[r] * m[r][c] * v[c]).sum::<f64>())
        .sum()
}

/// The estimate for a scene with contact law `law`, cohesion model `cohesion` and
/// `integrator`.
pub(crate) fn estimate<C: ContactLaw, B: CohesionModel, I: Integrator>(
    law: &C,
    cohesion: &B,
    integrator: &I,
    input: &EstimateInput<'_, B>,
) -> StepEstimate {
    let b = input.bodies;
    let live = |i: &usize| input.gone.is_empty() || !input.gone[*i];
    let others = (0..b.len()).filter(live).count().saturating_sub(1);
    // What a particle may touch: the other particles and the walls.
    let partners = others.saturating_add(input.walls);
    let (lightest, heaviest) = (0..b.len())
        .filter(live)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), i| {
            (lo.min(b.mass[i]), hi.max(b.mass[i]))
        });
    let mut rows: Vec<Rows> = (0..b.len())
        .into_par_iter()
        .map(|i| {
            let z = b.shapes[i].vertex_count().min(6).min(partners);
            // As many as can be are other particles (they move against it); the rest walls.
            let with_particles = z.min(others);
            let count = Anticipated {
                particles: with_particles,
                walls: z - with_particles,
                damping_factor: mass_ratio_factor(lightest / b.mass[i], heaviest / b.mass[i]),
            };
            let (k, c) = anticipated_contacts(law, b, i, count, input.dt);
            let plate = input.plate.map_or(0.0, |p| {
                p.friction.stiffness() * b.shapes[i].area() / b.mass[i]
            });
            Rows {
                block: [
                    diagonal([k[0], k[0], k[1]]),
                    [[0.0; 3]; 3],
                    diagonal([plate; 3]),
                ],
                radius: 0.0,
                damping: [c[0], c[0], c[1]],
            }
        })
        .collect();
    add_bonds(cohesion, input, &mut rows);
    worst_mode(integrator, b, &rows)
}

/// The load (force x, y and torque) on particle `i` in its synthetic face contact: the
/// particle at `q` moving with `v` (both relative to its rest pose at the origin), the
/// mirror image fixed.
struct Synthetic<'a, C: ContactLaw> {
    law: &'a C,
    local: &'a [DVec2],
    mirror: Vec<DVec2>,
    mirror_centre: DVec2,
    properties: dem_contact::PairProperties,
    pair: ContactPair,
}

impl<C: ContactLaw> Synthetic<'_, C> {
    fn load(&self, q: DVec3, v: DVec3, dt: f64) -> DVec3 {
        let (s, c) = q.z.sin_cos();
        let rot = DVec2::new(c, s);
        let mut rotated = [DVec2::ZERO; dem_geom::MAX_VERTICES];
        for (o, p) in rotated.iter_mut().zip(self.local) {
            *o = rot.rotate(*p);
        }
        let centre = q.truncate();
        let Some(o) = overlap_relative(
            &rotated[..self.local.len()],
            &self.mirror,
            self.mirror_centre - centre,
        ) else {
            return DVec3::ZERO;
        };
        let o = o.translated(centre);
        let arm = o.contact_point - centre;
        let point_velocity = v.truncate() + v.z * arm.perp();
        let input = ContactInput::new(&o, -point_velocity, self.properties, dt, self.pair);
        let mut state = C::State::default();
        let f = self.law.force(&input, &mut state);
        let on_j = f.normal * o.normal + f.tangential * o.tangent();
        (-on_j).extend(-arm.perp_dot(on_j))
    }
}

/// The mirror image of `shape` (about its centroid at the origin, unrotated) across the
/// line of its longest edge, moved into it by `depth`: its vertices about its own centroid,
/// that centroid, and the edge's outward normal.
fn mirror_across_longest_edge(
    shape: &ConvexPolygon,
    depth: f64,
) -> Option<(Vec<DVec2>, DVec2, DVec2)> {
    let v = shape.vertices();
    let n = v.len();
    let e = (0..n).max_by(|&a, &b| {
        let la = (v[(a + 1) % n] - v[a]).length_squared();
        let lb = (v[(b + 1) % n] - v[b]).length_squared();
        la.total_cmp(&lb)
    })?;
    let (p, q) = (v[e], v[(e + 1) % n]);
    // Counter-clockwise polygon: the outward normal of edge p → q is its right-hand side.
    let normal = (q - p).perp().normalize() * -1.0;
    let reflected: Vec<DVec2> = v
        .iter()
        .rev()
        .map(|&x| x - 2.0 * (x - p).dot(normal) * normal - depth * normal)
        .collect();
    let (mirror, centre) = ConvexPolygon::new_placed(&reflected).ok()?;
    Some((mirror.vertices().to_vec(), centre, normal))
}

/// The overlap depth of the synthetic contact, relative to the particle's equal-area
/// diameter: a lightly loaded contact (laws whose stiffness grows with the load, such as
/// friction capped by μ·f_n, are linearised at that load).
const SYNTHETIC_DEPTH: f64 = 1e-4;

/// How many face contacts a particle is assumed to carry, and with what.
#[derive(Clone, Copy)]
struct Anticipated {
    /// Contacts with other particles, which move against it.
    particles: usize,
    /// Contacts with walls.
    walls: usize,
    /// The largest factor by which a partner's mass can raise the damping a contact puts
    /// on this particle over that of an equal partner (see [`mass_ratio_factor`]).
    damping_factor: f64,
}

/// The worst ratio, over partners whose masses are the scene's (ratios `r` = m_j/m_i
/// from `lo` to `hi`), of the damping row of particle i with one partner,
/// M_eff·γ·(1/m_i + 1/√(m_i m_j)), to that with an equal partner (γ): f(r) = (r + √r)/(1 + r),
/// which is 1 at r = 1 and largest, (1 + √2)/2 ≈ 1.207, at r = 3 + 2√2.
fn mass_ratio_factor(lo: f64, hi: f64) -> f64 {
    let f = |r: f64| (r + r.sqrt()) / (1.0 + r);
    let peak = 3.0 + 2.0 * std::f64::consts::SQRT_2;
    if (lo..=hi).contains(&peak) {
        f(peak)
    } else {
        f(lo).max(f(hi)).max(1.0)
    }
}

/// A synthetic contact linearised: stiffness and damping along its normal, its tangent
/// and in rotation (N/m, N·s/m; N·m/rad, N·m·s/rad).
#[derive(Clone, Copy, Default)]
struct Linear {
    stiffness: [f64; 3],
    damping: [f64; 3],
}

/// ω² and γ rows of particle `i`'s translation and rotation from its anticipated face
/// contacts.
fn anticipated_contacts<C: ContactLaw>(
    law: &C,
    b: &Bodies,
    i: usize,
    count: Anticipated,
    dt: f64,
) -> ([f64; 2], [f64; 2]) {
    if count.particles + count.walls == 0 {
        return ([0.0; 2], [0.0; 2]);
    }
    let shape = &b.shapes[i];
    let linear = |wall: bool, n: usize| {
        if n == 0 {
            return Linear::default();
        }
        let mut l = linearise(law, b, i, wall, dt).unwrap_or_default();
        if !wall {
            for c in &mut l.damping {
                *c *= count.damping_factor;
            }
        }
        l
    };
    let (with_particle, with_wall) = (linear(false, count.particles), linear(true, count.walls));
    let normals = face_normals(shape);
    let part = |l: &Linear, a: usize| [l.stiffness[a], l.stiffness[a + 1]];
    let damp = |l: &Linear, a: usize| [l.damping[a], l.damping[a + 1]];
    let k = worst_direction(
        &normals,
        part(&with_particle, 0),
        part(&with_wall, 0),
        count,
    );
    let c = worst_direction(
        &normals,
        damp(&with_particle, 0),
        damp(&with_wall, 0),
        count,
    );
    let (zp, zw) = (count.particles as f64, count.walls as f64);
    let k_rot = 2.0 * zp * with_particle.stiffness[2] + zw * with_wall.stiffness[2];
    let c_rot = 2.0 * zp * with_particle.damping[2] + zw * with_wall.damping[2];
    let (m, inertia) = (b.mass[i], b.inertia[i]);
    ([k / m, k_rot / inertia], [c / m, c_rot / inertia])
}

/// The synthetic face contact of particle `i` along its longest edge, with an equal
/// particle or (with `wall`) with a wall, linearised on `law`.
fn linearise<C: ContactLaw>(law: &C, b: &Bodies, i: usize, wall: bool, dt: f64) -> Option<Linear> {
    let shape = &b.shapes[i];
    let depth = SYNTHETIC_DEPTH * b.diameter[i];
    let (mirror, mirror_centre, normal) = mirror_across_longest_edge(shape, depth)?;
    let me = b.properties(i);
    let (properties, pair) = if wall {
        (
            law.pair_properties(&me, None),
            ContactPair::Wall {
                particle: i as u32,
                wall: 0,
            },
        )
    } else {
        (
            law.pair_properties(&me, Some(&me)),
            ContactPair::Particles(i as u32, i as u32),
        )
    };
    let synthetic = Synthetic {
        law,
        local: shape.vertices(),
        mirror,
        mirror_centre,
        properties,
        pair,
    };
    let dt1 = if dt.is_finite() && dt > 0.0 { dt } else { 1e-6 };
    let r = b.radius[i].max(f64::MIN_POSITIVE);
    // Along the contact's normal, its tangent and in rotation (in units of the radius).
    let axes = [normal.extend(0.0), normal.perp().extend(0.0), DVec3::Z / r];
    let mut l = Linear::default();
    for (a, e) in axes.into_iter().enumerate() {
        (l.stiffness[a], l.damping[a]) = linearised(&synthetic, e, depth, dt1);
    }
    // Rotation back to N·m/rad.
    l.stiffness[2] *= r * r;
    l.damping[2] *= r * r;
    Some(l)
}

/// Stiffness and damping of the synthetic contact for a motion along `e` (a unit
/// translation, or a rotation of one radius): central differences of the load, a
/// hundredth of the overlap in position and a billionth of it per step in velocity
/// (central differences are exact on the laws' linear branches; these steps keep the
/// perturbed contact on the branch it starts on).
fn linearised<C: ContactLaw>(
    synthetic: &Synthetic<'_, C>,
    e: DVec3,
    depth: f64,
    dt1: f64,
) -> (f64, f64) {
    let dt2 = 2.0 * dt1;
    let (dq, dv) = (1e-2 * depth, 1e-9 * depth / dt1);
    let along = |load: DVec3| load.dot(e);
    let k_q = -(along(synthetic.load(e * dq, DVec3::ZERO, dt1))
        - along(synthetic.load(-e * dq, DVec3::ZERO, dt1)))
        / (2.0 * dq);
    let dfdv = |dt: f64| {
        -(along(synthetic.load(DVec3::ZERO, e * dv, dt))
            - along(synthetic.load(DVec3::ZERO, -e * dv, dt)))
            / (2.0 * dv)
    };
    let (j1, j2) = (dfdv(dt1), dfdv(dt2));
    // ∂F/∂v = C + K_inc·Δt: the part that grows with Δt is an incremental spring.
    let k_inc = (j2 - j1) / (dt2 - dt1);
    ((k_q + k_inc).max(0.0), (j1 - k_inc * dt1).max(0.0))
}

/// The outward unit normals of a polygon's edges.
fn face_normals(shape: &ConvexPolygon) -> Vec<DVec2> {
    let v = shape.vertices();
    (0..v.len())
        .map(|k| -(v[(k + 1) % v.len()] - v[k]).perp().normalize_or_zero())
        .collect()
}

/// Directions tried for the stiffest direction, besides the face normals.
const DIRECTIONS: usize = 64;

/// The largest stiffness in any direction u of `count` face contacts, each with normal
/// and tangential parts `[normal, tangential]` (`particle` for a contact with another
/// particle, `wall` for one with a wall), placed on the faces with outward `normals`
/// where they stiffen u most; a contact with a particle counts twice (its partner moves
/// against it: the coupling block), one with a wall once. Particle and wall contacts
/// pick their faces independently, which can only overcount. Exact for two equal
/// particles face to face, a chain, a square between walls and the hexagonal pack.
fn worst_direction(
    normals: &[DVec2],
    particle: [f64; 2],
    wall: [f64; 2],
    count: Anticipated,
) -> f64 {
    let mut along = Vec::with_capacity(normals.len());
    let sampled = (0..DIRECTIONS)
        .map(|k| DVec2::from_angle(std::f64::consts::PI * k as f64 / DIRECTIONS as f64));
    let mut worst = 0.0f64;
    let mut top = |u: DVec2, [kn, kt]: [f64; 2], n: usize| {
        along.clear();
        along.extend(normals.iter().map(|f| {
            let c2 = f.dot(u).powi(2);
            kn * c2 + kt * (1.0 - c2)
        }));
        along.sort_by(|a, b| b.total_cmp(a));
        along[..n.min(along.len())].iter().sum::<f64>()
    };
    for u in normals.iter().copied().chain(sampled) {
        let total = 2.0 * top(u, particle, count.particles) + top(u, wall, count.walls);
        worst = worst.max(total);
    }
    worst
}

/// Whether degree of freedom `a` (x, y, φ) of particle `i` is free.
fn is_free(b: &Bodies, i: usize, a: usize) -> bool {
    b.prescribed[i] & [PRESCRIBED_X, PRESCRIBED_Y, PRESCRIBED_ROTATION][a] == 0
}

/// Adds every bond's blocks: its tangent stiffness scaled by 1/√(m_α m_β), the diagonal
/// blocks to each particle's block, the spectral norm of the coupling block to both
/// particles' radii; prescribed degrees of freedom left out.
fn add_bonds<B: CohesionModel>(cohesion: &B, input: &EstimateInput<'_, B>, rows: &mut [Rows]) {
    let b = input.bodies;
    let inertia = |i: usize, a: usize| if a < 2 { b.mass[i] } else { b.inertia[i] };
    let (pairs, data) = input.bonds;
    for (&pair, bond) in pairs.iter().zip(data) {
        let k = kinematics(pair, input.dofs, input.dt);
        let (i, j) = (pair[0] as usize, pair[1] as usize);
        let stiffness = cohesion.tangent_stiffness(bond, &k);
        let owner = |row: usize| if row < 3 { (i, row) } else { (j, row - 3) };
        // The mass-scaled block (r, c) ∈ {i, j}², zero on prescribed degrees of freedom.
        let block = |r: usize, c: usize| -> Mat3 {
            let mut m = [[0.0; 3]; 3];
            for (x, row) in m.iter_mut().enumerate() {
                for (y, v) in row.iter_mut().enumerate() {
                    let ((p, a), (q, cc)) = (owner(3 * r + x), owner(3 * c + y));
                    if is_free(b, p, a) && is_free(b, q, cc) {
                        *v = stiffness[3 * r + x][3 * c + y]
                            / (inertia(p, a) * inertia(q, cc)).sqrt();
                    }
                }
            }
            m
        };
        let coupling = spectral_norm(&block(0, 1));
        if !coupling.is_finite() {
            continue;
        }
        for (side, p) in [(0, i), (1, j)] {
            let own = block(side, side);
            if own.iter().flatten().all(|x| x.is_finite()) {
                let acc = &mut rows[p].block[1];
                for (r, row) in acc.iter_mut().enumerate() {
                    for (c, v) in row.iter_mut().enumerate() {
                        *v += own[r][c];
                    }
                }
                rows[p].radius += coupling;
            }
        }
    }
}

/// The smallest stable step over every particle, with the mode it belongs to.
fn worst_mode<I: Integrator>(integrator: &I, b: &Bodies, rows: &[Rows]) -> StepEstimate {
    // Candidates: (ω, γ, particle, its mode's direction). By the block Gershgorin theorem
    // no eigenvalue of M^{-1/2}KM^{-1/2} exceeds λ_max(A_ii) + Σ_j ‖A_ij‖₂ for some i.
    // Only candidates not dominated in both ω and γ can set the step (the stable step
    // falls with each), so the integrator is asked about the Pareto front alone.
    let mut candidates: Vec<(f64, f64, usize, [f64; 3])> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        let free = [0, 1, 2].map(|a| is_free(b, i, a));
        if !free.contains(&true) {
            continue;
        }
        let mut total = [[0.0; 3]; 3];
        for part in &r.block {
            for (x, row) in total.iter_mut().enumerate() {
                for (y, v) in row.iter_mut().enumerate() {
                    if free[x] && free[y] {
                        *v += part[x][y];
                    }
                }
            }
        }
        let (lambda, direction) = largest_eigen(&total);
        let w2 = lambda.max(0.0) + r.radius;
        let g = (0..3)
            .filter(|&a| free[a])
            .map(|a| r.damping[a])
            .fold(0.0, f64::max);
        if w2.is_finite() && g.is_finite() && (w2 > 0.0 || g > 0.0) {
            candidates.push((w2.sqrt(), g, i, direction));
        }
    }
    candidates.sort_by(|a, b| b.0.total_cmp(&a.0).then(b.1.total_cmp(&a.1)));
    let mut best = StepEstimate {
        dt: f64::INFINITY,
        integrator: integrator.name(),
        particle: 0,
        motion: ModeMotion::Translation,
        source: ModeSource::Contacts,
        omega: 0.0,
        damping_rate: 0.0,
    };
    let mut most_damped = f64::NEG_INFINITY;
    for &(omega, gamma, i, v) in &candidates {
        if gamma <= most_damped {
            continue; // dominated: a faster mode with at least this damping came first
        }
        most_damped = gamma;
        let dt = integrator.stable_step(omega, gamma);
        if dt < best.dt {
            let r = &rows[i];
            // The source: the largest share of ω² along the mode's direction (the bonds
            // with their couplings), or the contacts' damping when damping sets the step.
            let shares = [
                quadratic(&r.block[0], &v),
                quadratic(&r.block[1], &v) + r.radius,
                quadratic(&r.block[2], &v),
            ];
            let source = if gamma * dt > (omega * dt) * (omega * dt) {
                ModeSource::Contacts
            } else {
                match (0..3).max_by(|&x, &y| shares[x].total_cmp(&shares[y])) {
                    Some(1) => ModeSource::Bonds,
                    Some(2) => ModeSource::BackgroundPlate,
                    _ => ModeSource::Contacts,
                }
            };
            best = StepEstimate {
                dt,
                particle: i,
                motion: if v[2].abs() > v[0].abs().max(v[1].abs()) {
                    ModeMotion::Rotation
                } else {
                    ModeMotion::Translation
                },
                source,
                omega,
                damping_rate: gamma,
                ..best
            };
        }
    }
    best
}

impl<C: ContactLaw, B: CohesionModel, I: Integrator> Simulation<C, B, I> {
    /// The largest stable time step of the scene as it is now, with the mode that sets it:
    /// the estimate the builder and [`set_dt`](Self::set_dt) check Δt against (see
    /// [`StepEstimate`] and the [`step_estimate`](crate::step_estimate) module for how it
    /// is made). It anticipates the contacts a pack may form, counts the bonds as they are,
    /// and costs a few contact-law evaluations per particle: call it when the scene
    /// changes, not every step.
    ///
    /// ```
    /// # use dem_core::prelude::*;
    /// // The paper's eq. 5 with its damping, hexagons of 1 cm in a box.
    /// let law = Composite::new(TillemansHerrmann::new(1e9, 1e5).unwrap(), Frictionless);
    /// let hex = ConvexPolygon::regular(6, 0.005).unwrap();
    /// let mut builder = Simulation::builder(law)
    ///     .particles((0..10).map(|k| Particle::new(hex.clone(),
    ///         Pose::from_position(DVec2::new(0.011 * k as f64, 0.0)), 2500.0)))
    ///     .wall(Wall::half_plane(DVec2::new(0.0, -0.005), DVec2::Y).unwrap())
    ///     .dt(1e-7);
    /// let verlet = builder.clone().integrator(VelocityVerlet).build().unwrap().stable_dt();
    /// let gear = builder.build().unwrap().stable_dt();
    /// assert!(verlet.damping_rate > 0.0); // the dashpots of eq. 5
    /// // Damping, not stiffness, limits Gear: its step is several times Verlet's smaller.
    /// assert!(gear.dt < 0.3 * verlet.dt);
    /// ```
    pub fn stable_dt(&self) -> StepEstimate {
        let input = EstimateInput {
            bodies: &self.bodies,
            dofs: &self.dofs,
            bonds: (self.bonds.pairs(), self.bonds.data()),
            plate: self.plate.plate.as_ref(),
            walls: self.walls.len(),
            dt: self.clock.dt,
            gone: self.removals.gone(),
        };
        estimate(&self.law, &self.cohesion, &self.integrator, &input)
    }

    /// An error when `dt` is beyond the stable step and the check is on.
    pub(crate) fn check_dt(&self, dt: f64) -> Result<(), DemError> {
        if !self.check_dt {
            return Ok(());
        }
        let estimate = self.stable_dt();
        if dt > estimate.dt {
            return Err(DemError::TimeStepTooLarge { dt, estimate });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn largest_eigenpair_of_a_rotated_diagonal_matrix() {
        // R·diag(1, 5, 2)·Rᵀ for a rotation R about the axis (1, 1, 1).
        let (c, s) = (0.3f64.cos(), 0.3f64.sin());
        let k = 1.0 / 3.0f64.sqrt();
        let u = [k, k, k];
        let r: Mat3 = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let cross = [[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]];
                (if i == j { c } else { 0.0 }) + s * cross[i][j] + (1.0 - c) * u[i] * u[j]
            })
        });
        let d = [1.0, 5.0, 2.0];
        let m: Mat3 = std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum())
        });
        let (lambda, v) = largest_eigen(&m);
        assert!((lambda - 5.0).abs() < 1e-13, "{lambda}");
        // The eigenvector is R's second column, up to sign.
        let dot: f64 = (0..3).map(|i| v[i] * r[i][1]).sum();
        assert!((dot.abs() - 1.0).abs() < 1e-12, "{dot}");
        assert_eq!(largest_eigen(&[[0.0; 3]; 3]).0, 0.0);
    }

    #[test]
    fn spectral_norm_is_the_largest_singular_value() {
        // The shear [[1, 3], [0, 1]] beside 2: its largest singular value is (3 + √13)/2.
        let m = [[1.0, 3.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 2.0]];
        let expected = (3.0 + 13f64.sqrt()) / 2.0;
        assert!((spectral_norm(&m) - expected).abs() < 1e-12);
    }
}
