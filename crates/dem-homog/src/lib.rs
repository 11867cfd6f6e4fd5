//! # dem-homog: continuum quantities from particle snapshots
//!
//! ## Overview
//! The homogenization of Section 5 of Schneider, D'Addetta & Ramm, "On Material Modeling
//! by Polygonal Discrete Elements", as a read-only pass over a plain-data [`Snapshot`] of a
//! simulation. It borrows the snapshot immutably and returns values, so it can run as an
//! observer every n steps; it does not depend on the simulation crate (`dem-core` fills
//! the snapshot, see [`Snapshot`] for the recipe).
//!
//! * **RVEs** (Section 5.2, Fig. 10), [`RveSet`]: around every *base particle* M the
//!   members are the particles whose reference centres lie within the circle of diameter
//!   N·d̄ (RVE_N, d̄ the mean equal-area diameter); base particles are those whose circle
//!   lies wholly inside the [`SpecimenOutline`] (or, with [`BaseRule::CutByOutline`], every
//!   particle, its RVE cut to the specimen). Membership is computed once from the
//!   reference configuration and kept for the run.
//! * **Boundary particles**: the members that receive a force from outside the RVE — a
//!   contact or bond with a non-member, or an external (wall) force. **f**ᵢ is the sum of
//!   those forces on member i, mᵢ the sum of their moments about i's centre. The closed
//!   polygon through their centres, ordered by the angle of their reference offsets about
//!   M, carries the strain integrals; its area is V ([`BoundaryRule`]).
//! * **Average stress**, eq. 21: ⟨**T**⟩ = (1/V) Σᵢ **f**ᵢ ⊗ **x**ᵢᴹ, **x**ᵢᴹ from M's centre
//!   to i's centre (current configuration). It follows from the balance of momentum over
//!   the RVE, eq. 17 (Σ **f**ᵢ = 0), and eqs. 18–20. Beside it the Love–Weber average
//!   [`Averages::contact_stress`], each outside force at its own point over the members'
//!   area, which eq. 21's polygon through the centres overestimates by O(d/D) in a dense
//!   packing (`docs/rve-study.md`: +38 % for RVE3, +5 % for RVE13).
//! * **Average strain**, eq. 22: ⟨**ε**⟩ = (1/V) Σᵢ ¼ Δwᵢ [(**u**ᵢ + **u**ᵢ₊₁) ⊗ **n**ᵢ +
//!   **n**ᵢ ⊗ (**u**ᵢ + **u**ᵢ₊₁)] along the polygon, the displacement linear on each
//!   segment (Fig. 12); the same integral without the symmetrization gives the
//!   displacement gradient ⟨**H**⟩, and with the velocities on the current polygon the
//!   spatial velocity gradient ⟨**L**⟩.
//! * **Micropolar quantities**, eqs. 23–25: the boundary moments mᵢ = Σ **l** × **f** +
//!   Σ **m**ᶜʰ (eq. 23, **l** the branch vector from i's centre to the contact point), the
//!   couple stress ⟨**M̄**⟩ = (1/V) Σ mᵢ **x**ᵢᴹ (eq. 25) and ⟨**M** + **M̄**⟩ (eq. 24). With
//!   moments the stress is not symmetric: [`Averages::stress_skew`].
//! * **Gradient continuum**, eq. 26: **F**, **G**, **K** by a least-squares fit of the Taylor
//!   expansion **x**ᴺ = **x**ᴹ + **F**·Δ**x**₀ + **G**:Δ**x**₀Δ**x**₀ + **K**:Δ**x**₀Δ**x**₀Δ**x**₀
//!   over the RVE's particles ([`FitOrder`], [`GradientFit`]).
//! * **Field output** per base particle ([`Field`]): CSV with every value and legacy VTK
//!   points for colour maps like Figs. 17 and 21 ([`Field::write_csv`],
//!   [`Field::write_vtk`]).
//!
//! ### Decisions
//! * *Configurations.* Stresses use the current centres and the current polygon area V
//!   (Cauchy stress). Strains, the displacement gradient and the curvature use the
//!   reference polygon (Δw, **n** and V₀ from the reference centres: small strain, eq. 22
//!   is not objective under large rotations; [`GradientFit::f`] is the finite-strain
//!   measure). The velocity gradient uses the current polygon.
//! * *Polygon order.* The boundary particles are ordered by the angle of their
//!   reference offset from M (ties: nearer first, then by index), and the current polygon
//!   keeps that order. Such a polygon is star-shaped about M by construction whenever no
//!   two consecutive vertices are π or more apart; if the actual ring of boundary
//!   particles is not star-shaped (a particle hiding behind another), the angular order
//!   gives a polygon with spikes, which still winds once around every point it encloses,
//!   so the divergence theorem behind eq. 22 holds and affine fields are recovered
//!   exactly, but V can be smaller than the ring. An angular gap ≥ π (M not enclosed),
//!   fewer than three boundary particles, a base particle that is itself on the boundary,
//!   or a polygon without area (or inverted) gives an [`RveIssue`] for that RVE only.
//! * *Symmetry.* With c = **x**ᴹ: T_xy − T_yx = −(1/V) Σ **x**ᵢᴹ × **f**ᵢ. The moment of
//!   all outside forces about M is Σ (**x**ᵢᴹ × **f**ᵢ + mᵢ) (internal contacts act at one
//!   point with opposite forces and cancel), and it vanishes only in rotational
//!   equilibrium. Hence, exactly, ½(T_xy − T_yx) = (Σ mᵢ − net moment)/(2V): without
//!   particle moments the stress is symmetric up to the rotational imbalance of the RVE;
//!   in equilibrium with moments the skew part is Σ mᵢ/(2V). Both sums are reported
//!   ([`Averages::boundary_moment`], [`Averages::net_moment`]).
//! * *Units.* Forces are those of the simulated slab of thickness t
//!   ([`Snapshot::thickness`]); stresses and couple stresses are divided by V·t.
//! * *Volume terms* (gravity, background plate friction) are neglected, as in
//!   Section 5.3.1: only forces from outside the RVE enter.
//!
//! ## When to use
//! * To turn the particle response into continuum fields: stress and strain maps,
//!   shear-band indicators (the skew stress, the curvature, the fit residual), stress
//!   profiles along a line (Fig. 17, with [`RveSet::retain_bases`]).
//! * To choose an RVE size: evaluate the same snapshot with RVE3 … RVE39 (Section 5.5
//!   found RVE5 a good compromise; it is the default).
//!
//! ## Basic usage
//! A square lattice of unit particles joined by springs, stretched by 1 % in x: the
//! springs across the RVE boundary carry the force k·0.01, and eq. 21 gives
//! T_xx ≈ k·0.01/spacing (the boundary layer of the finite RVE makes it not exact).
//! ```
//! use dem_homog::{ContactForce, RveOptions, RveSet, Snapshot, SpecimenOutline};
//! use dem_homog::glam::{DMat2, DVec2};
//!
//! let (n, k) = (15usize, 100.0);
//! let at = |i: usize, j: usize| DVec2::new(i as f64, j as f64);
//! let mut snap = Snapshot::at_rest(
//!     &(0..n * n).map(|p| at(p % n, p / n)).collect::<Vec<_>>(), &vec![1.0; n * n]).unwrap();
//! for p in &mut snap.particles { p.position.x *= 1.01; }
//! for p in 0..n * n {
//!     let (i, j) = (p % n, p / n);
//!     if i + 1 < n {  // horizontal springs in tension: force on the right particle is −k·0.01 x̂
//!         let mid = 0.5 * (snap.particles[p].position + snap.particles[p + 1].position);
//!         snap.contacts.push(ContactForce { pair: [p as u32, p as u32 + 1], point: mid,
//!                                           force_on_j: DVec2::new(-k * 0.01, 0.0) });
//!     }
//!     if j + 1 < n {  // vertical springs, unloaded
//!         let mid = 0.5 * (snap.particles[p].position + snap.particles[p + n].position);
//!         snap.contacts.push(ContactForce { pair: [p as u32, (p + n) as u32], point: mid,
//!                                           force_on_j: DVec2::ZERO });
//!     }
//! }
//! let outline = SpecimenOutline::bounding_box(&snap).unwrap();
//! let rves = RveSet::new(&snap, &outline, RveOptions::new(7.0).unwrap()).unwrap();
//! let field = rves.evaluate(&snap).unwrap();
//! let centre = field.records.iter().find(|r| r.base == 7 * n + 7).unwrap();
//! let a = centre.averages.unwrap();
//! assert!((a.strain.col(0).x - 0.01).abs() < 1e-12);              // eq. 22, exact
//! assert!((a.stress.col(0).x / (k * 0.01) - 1.0).abs() < 0.25);     // eq. 21, ~ boundary layer
//! assert!(a.stress_skew().abs() < 1e-12);                            // no moments
//! assert!(a.net_force.length() < 1e-12);                             // eq. 17
//!
//! let mut csv = Vec::new();
//! field.write_csv(&mut csv).unwrap();
//! assert_eq!(String::from_utf8(csv).unwrap().lines().count(), 1 + rves.len());
//! ```
//!
//! ## Implementing your own
//! An [`RveSet`] is plain data: its member lists serve any RVE average of your own. The
//! kinetic energy density of the velocity fluctuations (a "granular temperature") per
//! RVE, with unit masses:
//! ```
//! use dem_homog::{RveOptions, RveSet, Snapshot, SpecimenOutline};
//! use dem_homog::glam::DVec2;
//!
//! let pts: Vec<DVec2> = (0..100).map(|k| DVec2::new((k % 10) as f64, (k / 10) as f64)).collect();
//! let mut snap = Snapshot::at_rest(&pts, &vec![1.0; 100]).unwrap();
//! for (i, p) in snap.particles.iter_mut().enumerate() {
//!     p.velocity = DVec2::new(0.1, if i % 2 == 0 { 0.01 } else { -0.01 });
//! }
//! let outline = SpecimenOutline::bounding_box(&snap).unwrap();
//! let rves = RveSet::new(&snap, &outline, RveOptions::new(3.0).unwrap()).unwrap();
//! let temperature: Vec<f64> = (0..rves.len()).map(|k| {
//!     let m = rves.members(k);
//!     let mean = m.iter().map(|&i| snap.particles[i as usize].velocity).sum::<DVec2>() / m.len() as f64;
//!     m.iter().map(|&i| (snap.particles[i as usize].velocity - mean).length_squared()).sum::<f64>()
//!         / (2.0 * m.len() as f64)
//! }).collect();
//! assert!(temperature.iter().all(|&t| t > 0.0 && t <= 0.5 * 0.01 * 0.01 + 1e-15));
//! ```

mod average;
mod error;
mod gradient;
mod outline;
mod output;
mod rve;
mod snapshot;

pub use average::{Averages, Field, RveRecord};
pub use dem_geom::InvalidValue;
pub use error::{HomogError, RveIssue};
pub use glam;
pub use gradient::{FitOrder, GradientFit};
pub use outline::SpecimenOutline;
pub use output::CSV_COLUMNS;
pub use rve::{BaseRule, BoundaryRule, RveOptions, RveSet};
pub use snapshot::{BondForce, ContactForce, ExternalForce, ParticleState, Snapshot};
