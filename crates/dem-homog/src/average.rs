//! The averaging of Section 5.3 and 5.4 over every RVE of a snapshot.

use std::f64::consts::PI;

use glam::{DMat2, DVec2};
use serde::{Deserialize, Serialize};

use crate::gradient::{self, GradientFit};
use crate::rve::{BoundaryRule, RveSet};
use crate::{FitOrder, HomogError, ParticleState, RveIssue, Snapshot};

/// a ⊗ b, (a ⊗ b)_rc = a_r b_c.
pub(crate) fn outer(a: DVec2, b: DVec2) -> DMat2 {
    DMat2::from_cols(a * b.x, a * b.y)
}

/// The averages of one RVE that need its boundary polygon: the stresses of eqs. 21, 24
/// and 25 and the strains of eq. 22. Tensors are `DMat2` with component T_ab (row a,
/// column b) at `t.col(b)[a]`.
///
/// Notation: the boundary particles i (members receiving a force from outside the RVE),
/// **x**ᵢᴹ = **x**ᵢ − **x**ᴹ their current offset from the base particle M, **f**ᵢ the sum of
/// the forces on i from outside the RVE (contacts and bonds with non-members, external
/// forces), mᵢ the sum of their moments about i's centre (eq. 23: lever × force for
/// contacts and external forces, the bond torques for bonds), t the thickness.
///
/// ```
/// use dem_homog::Averages;
/// use dem_homog::glam::{DMat2, DVec2};
/// let a = Averages { stress: DMat2::from_cols(DVec2::new(-2.0, 0.5), DVec2::new(0.1, -1.0)),
///                    ..Averages::default() };
/// assert_eq!(a.stress_skew(), -0.2);          // ½(T_xy − T_yx)
/// assert_eq!(a.mean_stress(), -1.5);          // ½ tr T
/// assert_eq!(a.symmetric_stress().col(0).y, 0.3);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Averages {
    /// V₀, the area of the polygon through the boundary particles' reference centres.
    pub reference_volume: f64,
    /// V, the area of the same polygon through their current centres.
    pub volume: f64,
    /// Number of vertices of the polygon.
    pub polygon_len: usize,
    /// A_p, the area of the RVE's particles themselves, Σ π dᵢ²/4 over the members (dᵢ the
    /// equal-area diameters): for a dense tessellation, the area their outer surface
    /// encloses.
    pub member_area: f64,
    /// ⟨**T**⟩ = 1/(V t) Σ **f**ᵢ ⊗ **x**ᵢᴹ (eq. 21), the average Cauchy stress; not
    /// symmetric when the boundary particles carry moments (eq. 23), see
    /// [`stress_skew`](Self::stress_skew).
    pub stress: DMat2,
    /// ⟨**T**⟩_c = 1/(A_p t) Σ **f**_c ⊗ (**x**_c − **x**ᴹ), the Love–Weber average: each
    /// force from outside taken at its own point **x**_c (the contact point for contacts
    /// and external forces, the mid-point between the two centres for a bond), over the
    /// members' area A_p ([`member_area`](Self::member_area)).
    ///
    /// Eq. 21 takes the outside forces at the boundary particles' centres and divides by
    /// the polygon through those centres, which leaves out about half of the boundary
    /// layer: in a dense packing in equilibrium it overestimates the stress by a relative
    /// amount of order d/D (d the particles' diameter, D the RVE's), e.g. +40 % for RVE3
    /// and +5 % for RVE13 in the biaxial test (`docs/rve-study.md`). For a dense
    /// tessellation in static equilibrium this average is the area average of the
    /// particles' stress exactly. For a porous packing A_p is the solids' area only:
    /// multiply by 1 − n (n the porosity of the RVE) for the average over the RVE.
    pub contact_stress: DMat2,
    /// ⟨**M̄**⟩ = 1/(V t) Σ mᵢ **x**ᵢᴹ (eq. 25), the couple stress of the Cosserat continuum
    /// (in 2-D a vector: the out-of-plane moment per area times the in-plane direction).
    pub couple_stress: DVec2,
    /// ⟨**M** + **M̄**⟩ = 1/(V t) Σ (**x**ᵢᴹ × **f**ᵢ + mᵢ) **x**ᵢᴹ (eq. 24): the moment of the
    /// stress distribution plus the couple stress.
    pub moment_stress: DVec2,
    /// Σ **f**ᵢ, the force imbalance of the RVE (zero in equilibrium, eq. 17); not divided
    /// by anything.
    pub net_force: DVec2,
    /// Σ mᵢ, the moments of the boundary particles (eq. 23).
    pub boundary_moment: f64,
    /// Σ (**x**ᵢᴹ × **f**ᵢ + mᵢ), the moment of all outside forces about the base particle's
    /// centre: the rotational imbalance (zero in equilibrium).
    pub net_moment: f64,
    /// ⟨**ε**⟩ (eq. 22), the small-strain average over the reference polygon.
    pub strain: DMat2,
    /// ⟨**H**⟩ = 1/V₀ ∮ **u** ⊗ **n**₀ dA₀, the average displacement gradient ∂**u**/∂**X**
    /// (not symmetric); ⟨**ε**⟩ is its symmetric part, **F** = **I** + **H**.
    pub displacement_gradient: DMat2,
    /// ⟨**L**⟩ = 1/V ∮ **v** ⊗ **n** dA over the current polygon, the spatial velocity
    /// gradient ∂**v**/∂**x**.
    pub velocity_gradient: DMat2,
    /// ⟨**κ**⟩ = 1/V₀ ∮ (φ − Φ) **n**₀ dA₀, the average gradient of the particle rotations (the
    /// micropolar curvature).
    pub curvature: DVec2,
    /// The mean rotation φ − Φ of the RVE's members (to compare with the continuum
    /// rotation ½(H_yx − H_xy)).
    pub mean_rotation: f64,
}

impl Averages {
    /// The symmetric part ½(**T** + **T**ᵀ) of the stress.
    ///
    /// ```
    /// use dem_homog::Averages;
    /// use dem_homog::glam::{DMat2, DVec2};
    /// let a = Averages { stress: DMat2::from_cols(DVec2::new(1.0, 2.0), DVec2::new(0.0, 1.0)),
    ///                    ..Averages::default() };
    /// assert_eq!(a.symmetric_stress(), DMat2::from_cols(DVec2::new(1.0, 1.0), DVec2::new(1.0, 1.0)));
    /// ```
    pub fn symmetric_stress(&self) -> DMat2 {
        (self.stress + self.stress.transpose()) * 0.5
    }

    /// The skew part of the stress, w = ½(T_xy − T_yx) (the skew tensor is
    /// [[0, w], [−w, 0]]).
    ///
    /// The identity T_xy − T_yx = −1/(V t) Σ **x**ᵢᴹ × **f**ᵢ and the definition of
    /// [`net_moment`](Self::net_moment) give, exactly,
    ///
    /// w = (Σ mᵢ − net_moment) / (2 V t):
    ///
    /// without particle moments (forces through the centres) the stress is symmetric up to
    /// the rotational imbalance of the RVE, and only exactly symmetric when the RVE is in
    /// rotational equilibrium; in equilibrium with moments the skew part is the moment
    /// term Σ mᵢ/(2 V t).
    ///
    /// ```
    /// use dem_homog::Averages;
    /// use dem_homog::glam::{DMat2, DVec2};
    /// let a = Averages { stress: DMat2::from_cols(DVec2::new(0.0, -1.0), DVec2::new(1.0, 0.0)),
    ///                    ..Averages::default() };
    /// assert_eq!(a.stress_skew(), 1.0);
    /// ```
    pub fn stress_skew(&self) -> f64 {
        0.5 * (self.stress.y_axis.x - self.stress.x_axis.y)
    }

    /// The mean in-plane stress ½ tr **T** (negative in compression).
    ///
    /// ```
    /// use dem_homog::Averages;
    /// use dem_homog::glam::DMat2;
    /// let a = Averages { stress: DMat2::from_diagonal((-1.0, -3.0).into()), ..Averages::default() };
    /// assert_eq!(a.mean_stress(), -2.0);
    /// ```
    pub fn mean_stress(&self) -> f64 {
        0.5 * (self.stress.x_axis.x + self.stress.y_axis.y)
    }
}

/// The homogenized values of one RVE, plotted at its base particle.
///
/// ```
/// use dem_homog::{RveIssue, RveRecord};
/// let r = RveRecord { averages: Err(RveIssue::BaseOnBoundary), ..RveRecord::default() };
/// assert!(r.averages.is_err());
/// assert!(r.gradient.is_none());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RveRecord {
    /// The base particle.
    pub base: usize,
    /// Its reference centre **X**ᴹ.
    pub reference_position: DVec2,
    /// Its current centre **x**ᴹ.
    pub position: DVec2,
    /// Number of members (base included).
    pub members: usize,
    /// Number of boundary particles: members receiving a force from outside the RVE.
    pub boundary_particles: usize,
    /// Stresses and strains, or why the boundary polygon could not be formed.
    pub averages: Result<Averages, RveIssue>,
    /// The Taylor fit of eq. 26; `None` when [`FitOrder::Off`].
    pub gradient: Option<Result<GradientFit, RveIssue>>,
}

impl Default for RveRecord {
    fn default() -> Self {
        Self {
            base: 0,
            reference_position: DVec2::ZERO,
            position: DVec2::ZERO,
            members: 0,
            boundary_particles: 0,
            averages: Ok(Averages::default()),
            gradient: None,
        }
    }
}

/// The result of one homogenization pass: a record per base particle, in the order of
/// [`RveSet::bases`].
///
/// ```
/// use dem_homog::Field;
/// let f = Field::default();
/// assert!(f.records.is_empty());
/// ```
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Field {
    /// The snapshot's time.
    pub time: f64,
    /// The RVE size N.
    pub size: f64,
    /// One record per base particle.
    pub records: Vec<RveRecord>,
}

/// One force on a particle from one interaction: the other particle (`OUTSIDE` for an
/// external force), the force on this particle and its moment about this particle's centre.
#[derive(Clone, Copy, Debug)]
struct Entry {
    partner: u32,
    force: DVec2,
    moment: f64,
    /// Where the force acts (world): the contact point, or a bond's mid-point.
    point: DVec2,
}

const OUTSIDE: u32 = u32::MAX;

impl Entry {
    /// A placeholder, overwritten when the buckets are filled.
    const EMPTY: Self = Self {
        partner: OUTSIDE,
        force: DVec2::ZERO,
        moment: 0.0,
        point: DVec2::ZERO,
    };

    /// The entries of an interaction `[i, j]` whose force on j is `force_on_j` (and its
    /// opposite on i), acting at `point`, with `moments` about i's and j's centres.
    fn both(
        [i, j]: [u32; 2],
        force_on_j: DVec2,
        moments: [f64; 2],
        point: DVec2,
    ) -> [(u32, Self); 2] {
        [
            (
                i,
                Self {
                    partner: j,
                    force: -force_on_j,
                    moment: moments[0],
                    point,
                },
            ),
            (
                j,
                Self {
                    partner: i,
                    force: force_on_j,
                    moment: moments[1],
                    point,
                },
            ),
        ]
    }
}

/// Every interaction of `s` as (particle, entry), in the fixed order contacts, bonds,
/// external forces; a contact or bond gives i's entry, then j's.
fn interaction_entries(s: &Snapshot) -> impl Iterator<Item = (u32, Entry)> + '_ {
    let x = move |i: u32| s.particles[i as usize].position;
    let contacts = s.contacts.iter().flat_map(move |c| {
        let [i, j] = c.pair;
        let f = c.force_on_j;
        let moments = [(c.point - x(i)).perp_dot(-f), (c.point - x(j)).perp_dot(f)];
        Entry::both(c.pair, f, moments, c.point)
    });
    let bonds = s.bonds.iter().flat_map(move |b| {
        let [i, j] = b.pair;
        Entry::both(b.pair, b.force_on_j, b.torque, 0.5 * (x(i) + x(j)))
    });
    let external = s.external.iter().map(move |e| {
        let entry = Entry {
            partner: OUTSIDE,
            force: e.force,
            moment: (e.point - x(e.particle)).perp_dot(e.force),
            point: e.point,
        };
        (e.particle, entry)
    });
    contacts.chain(bonds).chain(external)
}

/// The interactions of a snapshot bucketed per particle (flat, with offsets), in the fixed
/// order contacts, bonds, external forces.
struct Buckets {
    offsets: Vec<usize>,
    entries: Vec<Entry>,
}

impl Buckets {
    /// Buckets every interaction of `s`: a counting pass for the offsets, then a fill.
    fn new(s: &Snapshot) -> Self {
        let n = s.particles.len();
        let mut offsets = vec![0usize; n + 1];
        for (i, _) in interaction_entries(s) {
            offsets[i as usize + 1] += 1;
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut entries = vec![Entry::EMPTY; offsets[n]];
        for (i, e) in interaction_entries(s) {
            entries[fill[i as usize]] = e;
            fill[i as usize] += 1;
        }
        Self { offsets, entries }
    }

    fn of(&self, i: u32) -> &[Entry] {
        &self.entries[self.offsets[i as usize]..self.offsets[i as usize + 1]]
    }
}

/// A boundary particle: index, total force and moment from outside the RVE.
#[derive(Clone, Copy, Debug)]
struct Boundary {
    particle: u32,
    force: DVec2,
    moment: f64,
    /// Σ f ⊗ (x_c − x_base) over the outside forces, at their own points.
    first_moment: DMat2,
}

/// Reusable buffers of one pass.
#[derive(Default)]
struct Scratch {
    stamp: Vec<u32>,
    boundary: Vec<Boundary>,
    polygon: Vec<(f64, f64, u32)>,
    pairs: Vec<(DVec2, DVec2)>,
    qr: Vec<f64>,
}

impl RveSet {
    /// Homogenizes `snapshot` over every RVE: the read-only pass of Section 5.
    ///
    /// The snapshot is validated ([`Snapshot::validate`]) and must have as many particles
    /// as the one the set was built from. Its interactions are bucketed per particle once;
    /// each RVE then costs O(members + their interactions). An RVE whose polygon or fit
    /// cannot be formed gets an [`RveIssue`] in its record; the others are unaffected.
    /// The result depends only on the snapshot (no hidden state): the same snapshot gives
    /// the same bits.
    ///
    /// ```
    /// use dem_homog::{BoundaryRule, RveOptions, RveSet, Snapshot, SpecimenOutline};
    /// use dem_homog::glam::{DMat2, DVec2};
    /// // A 12 × 12 square lattice, stretched by 1 % in x.
    /// let pts: Vec<DVec2> = (0..144).map(|k| DVec2::new((k % 12) as f64, (k / 12) as f64)).collect();
    /// let mut snap = Snapshot::at_rest(&pts, &vec![1.0; 144]).unwrap();
    /// for p in &mut snap.particles { p.position.x *= 1.01; }
    /// let outline = SpecimenOutline::bounding_box(&snap).unwrap();
    /// let opts = RveOptions::new(5.0).unwrap().with_boundary(BoundaryRule::ReferenceHull);
    /// let rves = RveSet::new(&snap, &outline, opts).unwrap();
    /// let field = rves.evaluate(&snap).unwrap();
    /// for r in &field.records {
    ///     let a = r.averages.as_ref().unwrap();
    ///     assert!((a.strain - DMat2::from_diagonal(DVec2::new(0.01, 0.0))).abs_diff_eq(DMat2::ZERO, 1e-13));
    ///     let fit = r.gradient.unwrap().unwrap();
    ///     assert!((fit.f.col(0).x - 1.01).abs() < 1e-13);
    /// }
    /// ```
    pub fn evaluate(&self, snapshot: &Snapshot) -> Result<Field, HomogError> {
        snapshot.validate()?;
        if snapshot.particles.len() != self.particle_count {
            return Err(HomogError::ParticleCountMismatch {
                expected: self.particle_count,
                found: snapshot.particles.len(),
            });
        }
        let buckets = Buckets::new(snapshot);
        let mut scratch = Scratch {
            stamp: vec![u32::MAX; snapshot.particles.len()],
            ..Scratch::default()
        };
        let records = (0..self.len())
            .map(|k| self.evaluate_one(k, snapshot, &buckets, &mut scratch))
            .collect();
        Ok(Field {
            time: snapshot.time,
            size: self.options.size(),
            records,
        })
    }

    fn evaluate_one(
        &self,
        k: usize,
        s: &Snapshot,
        buckets: &Buckets,
        scratch: &mut Scratch,
    ) -> RveRecord {
        let base = self.bases[k];
        let members = self.members(k);
        let pb = &s.particles[base as usize];
        let stamp = k as u32;
        for &j in members {
            scratch.stamp[j as usize] = stamp;
        }

        // Boundary particles and their forces and moments from outside (eqs. 17, 23).
        scratch.boundary.clear();
        let mut rotation_sum = 0.0;
        for &i in members {
            rotation_sum += s.particles[i as usize].rotation();
            let mut force = DVec2::ZERO;
            let mut moment = 0.0;
            let mut first_moment = DMat2::ZERO;
            let mut outside = false;
            for e in buckets.of(i) {
                if e.partner == OUTSIDE || scratch.stamp[e.partner as usize] != stamp {
                    outside = true;
                    force += e.force;
                    moment += e.moment;
                    first_moment += outer(e.force, e.point - pb.position);
                }
            }
            if outside {
                scratch.boundary.push(Boundary {
                    particle: i,
                    force,
                    moment,
                    first_moment,
                });
            }
        }
        let mean_rotation = rotation_sum / members.len() as f64;

        let averages = self.averages(k, s, scratch, mean_rotation);
        let gradient = (self.options.fit != FitOrder::Off).then(|| {
            scratch.pairs.clear();
            scratch
                .pairs
                .extend(members.iter().filter(|&&j| j != base).map(|&j| {
                    let p = &s.particles[j as usize];
                    (
                        p.reference_position - pb.reference_position,
                        p.position - pb.position,
                    )
                }));
            gradient::fit(
                self.options.fit,
                &scratch.pairs,
                self.radius,
                &mut scratch.qr,
            )
        });
        RveRecord {
            base: base as usize,
            reference_position: self.base_positions[k],
            position: pb.position,
            members: members.len(),
            boundary_particles: scratch.boundary.len(),
            averages,
            gradient,
        }
    }

    /// The averages of RVE `k` over its boundary polygon (eqs. 21–25), from the boundary
    /// particles in `scratch`.
    fn averages(
        &self,
        k: usize,
        s: &Snapshot,
        scratch: &mut Scratch,
        mean_rotation: f64,
    ) -> Result<Averages, RveIssue> {
        let pb = &s.particles[self.bases[k] as usize];
        self.boundary_polygon(k, s, scratch)?;
        let strains = PolygonIntegrals::new(&scratch.polygon, s, pb, self.radius)?;
        let sums = BoundarySums::new(&scratch.boundary, s, pb);
        let h = strains.h;
        let inv = 1.0 / (strains.v * s.thickness);
        let member_area: f64 = self
            .members(k)
            .iter()
            .map(|&i| 0.25 * PI * s.particles[i as usize].diameter.powi(2))
            .sum();
        Ok(Averages {
            reference_volume: strains.v0,
            volume: strains.v,
            polygon_len: scratch.polygon.len(),
            member_area,
            stress: sums.stress * inv,
            contact_stress: sums.contact_stress * (1.0 / (member_area * s.thickness)),
            couple_stress: sums.couple * inv,
            moment_stress: sums.moment_stress * inv,
            net_force: sums.net_force,
            boundary_moment: sums.boundary_moment,
            net_moment: sums.net_moment,
            strain: (h + h.transpose()) * 0.5,
            displacement_gradient: h,
            velocity_gradient: strains.l,
            curvature: strains.kappa,
            mean_rotation,
        })
    }

    /// Fills `scratch.polygon` with the vertices of RVE `k`'s boundary polygon, ordered by
    /// the angle of their reference offset about the base particle (ties: nearer first,
    /// then by index), or says why there is no such polygon.
    fn boundary_polygon(
        &self,
        k: usize,
        s: &Snapshot,
        scratch: &mut Scratch,
    ) -> Result<(), RveIssue> {
        let base = self.bases[k];
        let pb = &s.particles[base as usize];
        let offset0 = |i: u32| s.particles[i as usize].reference_position - pb.reference_position;
        scratch.polygon.clear();
        match self.options.boundary {
            BoundaryRule::Interactions => {
                for b in &scratch.boundary {
                    if b.particle == base {
                        return Err(RveIssue::BaseOnBoundary);
                    }
                    let d = offset0(b.particle);
                    scratch
                        .polygon
                        .push((d.y.atan2(d.x), d.length_squared(), b.particle));
                }
            }
            BoundaryRule::ReferenceHull => {
                for &i in self.hull(k) {
                    if i == base {
                        return Err(RveIssue::NotEnclosing { gap: PI });
                    }
                    let d = offset0(i);
                    scratch
                        .polygon
                        .push((d.y.atan2(d.x), d.length_squared(), i));
                }
            }
        }
        sort_enclosing(&mut scratch.polygon)
    }
}

/// Sorts the polygon's vertices (angle, squared distance, particle) by angle, distance and
/// index; an issue unless there are three or more and no angular gap reaches π.
fn sort_enclosing(poly: &mut [(f64, f64, u32)]) -> Result<(), RveIssue> {
    if poly.len() < 3 {
        return Err(RveIssue::TooFewBoundaryParticles { count: poly.len() });
    }
    poly.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(a.2.cmp(&b.2))
    });
    let m = poly.len();
    let gap = (0..m)
        .map(|i| {
            if i + 1 < m {
                poly[i + 1].0 - poly[i].0
            } else {
                poly[0].0 + 2.0 * PI - poly[m - 1].0
            }
        })
        .fold(0.0, f64::max);
    if gap >= PI {
        return Err(RveIssue::NotEnclosing { gap });
    }
    Ok(())
}

/// The integrals of eq. 22 along an RVE's boundary polygon, divided by its area.
struct PolygonIntegrals {
    /// V₀, the area of the reference polygon.
    v0: f64,
    /// V, the area of the current polygon.
    v: f64,
    /// ⟨**H**⟩, over the reference polygon.
    h: DMat2,
    /// ⟨**L**⟩, over the current polygon.
    l: DMat2,
    /// ⟨**κ**⟩, over the reference polygon.
    kappa: DVec2,
}

impl PolygonIntegrals {
    /// Integrates along the sorted polygon `poly` about the base particle `pb`; an issue if
    /// either polygon has no area (relative to the RVE radius) or is inverted.
    fn new(
        poly: &[(f64, f64, u32)],
        s: &Snapshot,
        pb: &ParticleState,
        radius: f64,
    ) -> Result<Self, RveIssue> {
        let m = poly.len();
        // Offsets from the base particle: reference D, current d, displacement u = d − D
        // (the base particle's own displacement drops out of a closed polygon's integral,
        // and taking it out first keeps the round-off relative to the RVE, not the specimen).
        let vertex = |idx: usize| {
            let i = poly[idx % m].2;
            let p = &s.particles[i as usize];
            let d0 = p.reference_position - pb.reference_position;
            let d = p.position - pb.position;
            (
                d0,
                d,
                d - d0,
                p.velocity - pb.velocity,
                p.rotation() - pb.rotation(),
            )
        };
        let mut v0 = 0.0;
        let mut v = 0.0;
        let mut h = DMat2::ZERO;
        let mut l = DMat2::ZERO;
        let mut kappa = DVec2::ZERO;
        let mut prev = vertex(0);
        for idx in 1..=m {
            let next = vertex(idx);
            let (d0a, da, ua, va, ra) = prev;
            let (d0b, db, ub, vb, rb) = next;
            v0 += 0.5 * d0a.perp_dot(d0b);
            v += 0.5 * da.perp_dot(db);
            // Δw n for a counter-clockwise polygon: the edge e turned clockwise.
            let e0 = d0b - d0a;
            let n0 = DVec2::new(e0.y, -e0.x);
            let e = db - da;
            let n = DVec2::new(e.y, -e.x);
            h += outer(0.5 * (ua + ub), n0);
            l += outer(0.5 * (va + vb), n);
            kappa += 0.5 * (ra + rb) * n0;
            prev = next;
        }
        let tiny = 1e-12 * radius * radius;
        if !(v0 > tiny && v > tiny) {
            return Err(RveIssue::DegeneratePolygon {
                reference_area: v0,
                area: v,
            });
        }
        Ok(Self {
            v0,
            v,
            h: h * (1.0 / v0),
            l: l * (1.0 / v),
            kappa: kappa / v0,
        })
    }
}

/// The sums over an RVE's boundary particles behind the stresses (eqs. 21, 24, 25), not
/// yet divided by an area.
struct BoundarySums {
    /// Σ **f**ᵢ ⊗ **x**ᵢᴹ.
    stress: DMat2,
    /// Σ **f** ⊗ (**x**_c − **x**ᴹ), each outside force at its own point.
    contact_stress: DMat2,
    /// Σ mᵢ **x**ᵢᴹ.
    couple: DVec2,
    /// Σ (**x**ᵢᴹ × **f**ᵢ + mᵢ) **x**ᵢᴹ.
    moment_stress: DVec2,
    /// Σ **f**ᵢ.
    net_force: DVec2,
    /// Σ mᵢ.
    boundary_moment: f64,
    /// Σ (**x**ᵢᴹ × **f**ᵢ + mᵢ).
    net_moment: f64,
}

impl BoundarySums {
    /// Sums over `boundary` at the particles' current offsets from the base particle `pb`.
    fn new(boundary: &[Boundary], s: &Snapshot, pb: &ParticleState) -> Self {
        let mut stress = DMat2::ZERO;
        let mut couple = DVec2::ZERO;
        let mut moment_stress = DVec2::ZERO;
        let mut net_force = DVec2::ZERO;
        let mut boundary_moment = 0.0;
        let mut net_moment = 0.0;
        let mut contact_stress = DMat2::ZERO;
        for b in boundary {
            let x = s.particles[b.particle as usize].position - pb.position;
            stress += outer(b.force, x);
            contact_stress += b.first_moment;
            couple += b.moment * x;
            let total = x.perp_dot(b.force) + b.moment;
            moment_stress += total * x;
            net_force += b.force;
            boundary_moment += b.moment;
            net_moment += total;
        }
        Self {
            stress,
            contact_stress,
            couple,
            moment_stress,
            net_force,
            boundary_moment,
            net_moment,
        }
    }
}
