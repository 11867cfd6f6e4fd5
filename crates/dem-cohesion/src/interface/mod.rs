//! The softening interface (paper Section 4.3): the model and its bonds. The parameters
//! are in `params`, the return map of one integration point in `return_map`, the
//! Gauss–Lobatto points along the interface in `quadrature`.

mod params;
mod quadrature;
mod return_map;

use dem_geom::InvalidValue;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::check::power;

use crate::{
    BondGeometry, BondKinematics, BondResponse, BondStatus, BondStiffness, CohesionError,
    CohesionModel, central_difference_stiffness,
};

pub use params::{InterfaceParameters, InterfaceSpec};
pub use quadrature::MAX_INTERFACE_POINTS;

use quadrature::lobatto;
use return_map::{Constants, PointState};

/// The softening interface of Section 4.3: a zero-thickness interface along the edge two
/// particles share, integrated at Gauss–Lobatto points along its height.
///
/// **Kinematics ("plane sections remain plane").** Particle i is the master: its shared
/// edge at bonding is the reference edge, with unit tangent t and unit normal n (pointing
/// from i to j), both fixed in i's body frame and rotating with it. A point ξ ∈ [−1, 1] of
/// the edge, x(ξ) = m + ξ·h/2·t at bonding, is a material point of both particles; the
/// displacement jump is the distance between its two copies,
/// Δ(ξ) = (x_j + R(θ_j) X_j(ξ)) − (x_i + R(θ_i) X_i(ξ)), with components
/// u_n = Δ·n, u_t = Δ·t in the current reference frame of i. It is linear in ξ and
/// exactly zero for any rigid motion of the pair.
///
/// **Elasticity.** σ_n = k_n (u_n − u_n^p), σ_t = k_t (u_t − u_t^p), k per unit area
/// (see [`InterfaceSpec`] for the units). Compression is carried by the same elastic
/// normal spring, unbounded: the interface replaces the contact while it holds
/// ([`contact_while_bonded`](CohesionModel::contact_while_bonded) is `false`).
///
/// **Two-surface Mohr–Coulomb plasticity** (tension > 0, one softening variable κ per
/// point, strengths scaled by 1 − κ):
///
/// ```text
/// f₁ = σ_n + tan γ·|σ_t| − (1 − κ)·σ_n^max     tension cut-off, inclined by γ
/// f₂ = |σ_t| + tan φ·σ_n − (1 − κ)·σ_t^max     Coulomb, friction angle φ
/// g₁ = σ_n                                     mode-I opening (non-associated for γ > 0)
/// g₂ = |σ_t| + tan ψ·σ_n                       dilatancy ψ (non-associated for ψ ≠ φ)
/// ```
///
/// At κ = 1 no tension and no cohesion remain: f₂ becomes the pure friction cone
/// |σ_t| ≤ −tan φ·σ_n.
///
/// **Softening (Fig. 8).** Linear, driven by the plastic displacements:
/// dκ = dλ₁/ū_n + dλ₂/ū_t with ū_n = 2 G_f,n/σ_n^max, ū_t = 2 G_f,t/σ_t^max, where dλ₁ is
/// the plastic opening of the cut-off and dλ₂ the plastic slip of the Coulomb surface;
/// κ is capped at 1. In pure tension the stress falls linearly to zero at u_n^p = ū_n and
/// dissipates G_f,n per unit area; in pure shear without normal stress, G_f,t; in mixed
/// modes the two contributions add linearly (the κ = 1 line u_n^p/ū_n + u_t^p/ū_t = 1 of
/// Fig. 8c). A dilatant opening does not soften the cut-off.
///
/// **Return map.** Elastic predictor; if f₁ or f₂ > 0, the corrector solves for the
/// multipliers Δλ₁, Δλ₂ ≥ 0 of the active surfaces. Because the surfaces, the flow and the
/// softening are all linear, the corrector is a 2×2 linear complementarity problem solved
/// exactly (cut-off, Coulomb, corner, or the apex σ_t = 0); if κ would pass 1 the step is
/// redone on the κ = 1 surfaces. If a point's softening is steeper than its elasticity
/// ([`InterfaceParameters::is_locally_brittle`]) there is no stable softening solution and
/// the point fails brittly, κ jumping to 1 at first yield.
///
/// **Dissipation.** ∫ σ·du^p per point by the trapezoidal rule from the stress at which
/// the step enters the yield surface (in closed form) to the corrected stress, split
/// where κ reaches 1: exact for the linear softening of the pure modes. The response
/// reports the sum over points (times their area) divided by dt (0 if dt is not positive);
/// [`InterfaceBond::dissipated_energy`] accumulates the energy.
///
/// **Integration points.** Gauss–Lobatto with 5 points by default (3 to 8 with
/// [`SofteningInterface::with_points`]): the rule includes both ends of the edge, the
/// outermost fibres where bending first opens the interface (the same fibre eq. 16
/// watches), and integrates the elastic force and moment of the linear field exactly
/// (degree 2n − 3 ≥ 3); 5 points follow the crack front through the section in four
/// segments.
///
/// **Forces.** The traction s = σ_n n + σ_t t of a point of area w·h/2·t acts on j as
/// −w·h/2·t·s at j's copy of the point and on i as the opposite at the same place; this
/// is the virtual work of the jump (including the rotation of the reference frame with
/// i), so the elastic interface is conservative, and momentum and angular momentum
/// balance exactly.
///
/// **Failure.** The bond is gone when every point has κ = 1: status
/// [`BondStatus::Broken`] (its response still carries the residual frictional and
/// compressive forces and their energy, which the simulation books as released), after
/// which the particles interact by ordinary contact. While some κ > 0 the status is
/// [`BondStatus::Damaged`].
///
/// **Tangent stiffness.** By central differences of `bond_force` on a copy of the bond,
/// steps δ = 1e-2·min(σ_n^max/k_n, σ_t^max/k_t) (a hundredth of the elastic range) for the
/// translations and δ/(h/2) for the
/// rotations.
///
/// ```
/// use dem_cohesion::{BondGeometry, BondKinematics, BondStatus, CohesionModel,
///                    InterfaceParameters, SofteningInterface};
/// use dem_cohesion::glam::DVec2;
/// // Two 1 cm squares sharing the edge x = 5 mm, 1 cm thick.
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::new(0.01, 0.0)],
///     edge: [DVec2::new(0.005, -0.005), DVec2::new(0.005, 0.005)], thickness: 0.01,
///     ..Default::default() };
/// let model = SofteningInterface::new(InterfaceParameters::concrete_matrix());
/// let mut bond = model.bond(&g).unwrap();
/// // Open by 0.1 µm, half the elastic limit: σ_n = k_n·u_n = 2e5 Pa on 1e-4 m².
/// let k = BondKinematics { position: [DVec2::ZERO, DVec2::new(0.01 + 1e-7, 0.0)],
///                          ..BondKinematics::at_rest(&g) };
/// let r = model.bond_force(&mut bond, &k);
/// assert!((r.force_on_j.x + 20.0).abs() < 1e-6);
/// assert_eq!(r.status, BondStatus::Intact);
/// assert!(!model.contact_while_bonded());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "InterfaceData", into = "InterfaceData")]
pub struct SofteningInterface {
    parameters: InterfaceParameters,
    points: usize,
}

#[derive(Serialize, Deserialize)]
struct InterfaceData {
    parameters: InterfaceParameters,
    points: usize,
}

impl TryFrom<InterfaceData> for SofteningInterface {
    type Error = CohesionError;
    fn try_from(d: InterfaceData) -> Result<Self, CohesionError> {
        Self::new(d.parameters).with_points(d.points)
    }
}

impl From<SofteningInterface> for InterfaceData {
    fn from(m: SofteningInterface) -> Self {
        Self {
            parameters: m.parameters,
            points: m.points,
        }
    }
}

impl SofteningInterface {
    const NAME: &'static str = "SofteningInterface";

    /// The default number of integration points.
    ///
    /// ```
    /// # use dem_cohesion::{InterfaceParameters, SofteningInterface};
    /// assert_eq!(SofteningInterface::DEFAULT_POINTS, 5);
    /// ```
    pub const DEFAULT_POINTS: usize = 5;

    /// The model whose bonds have `parameters` unless given their own, with
    /// [`DEFAULT_POINTS`](Self::DEFAULT_POINTS) integration points.
    ///
    /// ```
    /// # use dem_cohesion::{InterfaceParameters, SofteningInterface};
    /// assert_eq!(SofteningInterface::new(InterfaceParameters::concrete_matrix()).points(), 5);
    /// ```
    pub fn new(parameters: InterfaceParameters) -> Self {
        Self {
            parameters,
            points: Self::DEFAULT_POINTS,
        }
    }

    /// The model with `points` Gauss–Lobatto points, 3 ≤ points ≤ 8.
    ///
    /// ```
    /// # use dem_cohesion::{InterfaceParameters, SofteningInterface};
    /// let m = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    /// assert_eq!(m.with_points(7).unwrap().points(), 7);
    /// assert_eq!(m.with_points(2).unwrap_err().to_string(),
    ///     "SofteningInterface: `points` = 2 is invalid: must be 3 to 8");
    /// ```
    pub fn with_points(self, points: usize) -> Result<Self, CohesionError> {
        if (3..=MAX_INTERFACE_POINTS).contains(&points) {
            Ok(Self { points, ..self })
        } else {
            Err(InvalidValue::new(Self::NAME, "points", points as f64, "must be 3 to 8").into())
        }
    }

    /// The number of integration points of new bonds.
    ///
    /// ```
    /// # use dem_cohesion::{InterfaceParameters, SofteningInterface};
    /// assert_eq!(SofteningInterface::new(InterfaceParameters::concrete_matrix()).points(), 5);
    /// ```
    pub fn points(&self) -> usize {
        self.points
    }

    /// The default parameters.
    ///
    /// ```
    /// # use dem_cohesion::{InterfaceParameters, SofteningInterface};
    /// let p = InterfaceParameters::concrete_matrix();
    /// assert_eq!(SofteningInterface::new(p).parameters(), p);
    /// ```
    pub fn parameters(&self) -> InterfaceParameters {
        self.parameters
    }

    /// A bond with its own `parameters` (a phase, a random strength).
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, InterfaceParameters, InterfaceSpec, SofteningInterface};
    /// # use dem_cohesion::glam::DVec2;
    /// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    ///     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// let model = SofteningInterface::new(InterfaceParameters::concrete_matrix());
    /// let bond_phase = InterfaceParameters::new(
    ///     InterfaceSpec::concrete_matrix().scaled(0.1, 0.4, 0.25)).unwrap();
    /// assert_eq!(model.bond_with(&g, &bond_phase).unwrap().parameters(), bond_phase);
    /// ```
    pub fn bond_with(
        &self,
        geometry: &BondGeometry,
        parameters: &InterfaceParameters,
    ) -> Result<InterfaceBond, CohesionError> {
        InterfaceBond::new(geometry, parameters, self.points)
    }
}

/// One softening interface: its reference edge in both particles' body frames, its
/// parameters and the state of its integration points.
///
/// ```
/// use dem_cohesion::{BondGeometry, InterfaceBond, InterfaceParameters};
/// use dem_cohesion::glam::DVec2;
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
///     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
/// let bond = InterfaceBond::new(&g, &InterfaceParameters::concrete_matrix(), 3).unwrap();
/// assert_eq!((bond.points(), bond.height(), bond.area()), (3, 1.0, 1.0));
/// ```
///
/// Read through serde (a saved bond), its derived constants are computed again from its
/// parameters rather than read, and the rest is checked: 3 to 8 points, a positive edge
/// length and thickness, finite frames with unit normal and tangent, half edges of the
/// edge's length, midpoints within 10⁸ edge lengths of the centres, finite point states
/// with a softening in [0, 1].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "InterfaceBondData", into = "InterfaceBondData")]
pub struct InterfaceBond {
    constants: Constants,
    parameters: InterfaceParameters,
    /// Edge midpoint relative to the centre, in the body frames of i and j.
    mid: [DVec2; 2],
    /// Half-edge vector h/2·t in the body frames of i and j.
    half: [DVec2; 2],
    /// Unit normal and tangent of the reference edge in i's body frame.
    normal: DVec2,
    tangent: DVec2,
    height: f64,
    thickness: f64,
    points: usize,
    state: [PointState; MAX_INTERFACE_POINTS],
    dissipated: f64,
    broken: bool,
}

/// The serialized form of [`InterfaceBond`]: everything but the constants derived from
/// the parameters.
#[derive(Serialize, Deserialize)]
struct InterfaceBondData {
    parameters: InterfaceParameters,
    mid: [DVec2; 2],
    half: [DVec2; 2],
    normal: DVec2,
    tangent: DVec2,
    height: f64,
    thickness: f64,
    points: usize,
    state: [PointState; MAX_INTERFACE_POINTS],
    dissipated: f64,
    broken: bool,
}

impl From<InterfaceBond> for InterfaceBondData {
    fn from(b: InterfaceBond) -> Self {
        Self {
            parameters: b.parameters,
            mid: b.mid,
            half: b.half,
            normal: b.normal,
            tangent: b.tangent,
            height: b.height,
            thickness: b.thickness,
            points: b.points,
            state: b.state,
            dissipated: b.dissipated,
            broken: b.broken,
        }
    }
}

impl TryFrom<InterfaceBondData> for InterfaceBond {
    type Error = CohesionError;
    fn try_from(d: InterfaceBondData) -> Result<Self, CohesionError> {
        const M: &str = SofteningInterface::NAME;
        if !(3..=MAX_INTERFACE_POINTS).contains(&d.points) {
            return Err(InvalidValue::new(M, "points", d.points as f64, "must be 3 to 8").into());
        }
        InvalidValue::positive(M, "edge length", d.height)?;
        InvalidValue::positive(M, "thickness", d.thickness)?;
        for v in d.mid.iter().chain(&d.half) {
            InvalidValue::finite_vector(M, "edge frame", *v)?;
        }
        // The half edge is h/2 long in both frames; the edge's midpoint lies within 10⁸
        // edge lengths of each centre (any cell a mesh makes: farther, the kinematics
        // overflow).
        for (half, mid) in d.half.iter().zip(&d.mid) {
            let h = 2.0 * half.length();
            if (h - d.height).abs() > 1e-9 * d.height {
                return Err(InvalidValue::new(M, "half edge", h, "must be the edge length").into());
            }
            if mid.length() > 1e8 * d.height {
                return Err(InvalidValue::new(
                    M,
                    "edge midpoint",
                    mid.length(),
                    "must lie within 1e8 edge lengths of the centre",
                )
                .into());
            }
        }
        for (name, v) in [("normal", d.normal), ("tangent", d.tangent)] {
            let length = v.length();
            if (length - 1.0).abs() > 1e-9 || length.is_nan() {
                return Err(InvalidValue::new(M, name, length, "must be a unit vector").into());
            }
        }
        // Plastic jumps within 10⁸ edge lengths, stresses within 10⁸ strengths: far beyond
        // any state the return map reaches, short of overflowing the kinematics.
        let spec = d.parameters.spec();
        let strength = spec.tensile_strength.max(spec.shear_strength);
        for p in &d.state {
            for (x, bound) in p
                .plastic
                .iter()
                .map(|u| (*u, 1e8 * d.height))
                .chain(p.stress.iter().map(|t| (*t, 1e8 * strength)))
            {
                InvalidValue::require(M, "point state", x, x.abs() <= bound, "out of range")?;
            }
            InvalidValue::require(
                M,
                "softening",
                p.softening,
                (0.0..=1.0).contains(&p.softening),
                "must be in [0, 1]",
            )?;
        }
        InvalidValue::non_negative(M, "dissipated", d.dissipated)?;
        Ok(Self {
            constants: Constants::new(&d.parameters.spec()),
            parameters: d.parameters,
            mid: d.mid,
            half: d.half,
            normal: d.normal,
            tangent: d.tangent,
            height: d.height,
            thickness: d.thickness,
            points: d.points,
            state: d.state,
            dissipated: d.dissipated,
            broken: d.broken,
        })
    }
}

impl InterfaceBond {
    /// An intact interface along the shared edge of `geometry`, with `parameters` and
    /// `points` (3 to 8) Gauss–Lobatto points. The edge must have positive length and the
    /// two centres must lie on opposite sides of it.
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, InterfaceBond, InterfaceParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// // Both centres on the same side of the edge.
    /// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::new(0.2, 0.0)],
    ///     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// let err = InterfaceBond::new(&g, &InterfaceParameters::concrete_matrix(), 5).unwrap_err();
    /// assert!(err.to_string().contains("`edge`"));
    /// ```
    pub fn new(
        geometry: &BondGeometry,
        parameters: &InterfaceParameters,
        points: usize,
    ) -> Result<Self, CohesionError> {
        const M: &str = SofteningInterface::NAME;
        if !(3..=MAX_INTERFACE_POINTS).contains(&points) {
            return Err(InvalidValue::new(M, "points", points as f64, "must be 3 to 8").into());
        }
        let thickness = InvalidValue::positive(M, "thickness", geometry.thickness)?;
        for a in geometry.angles {
            if !a.is_finite() {
                return Err(InvalidValue::new(M, "angles", a, "must be finite").into());
            }
        }
        let [ci, cj] = geometry.centres;
        if !(ci.is_finite() && cj.is_finite()) {
            return Err(InvalidValue::new(M, "centres", f64::NAN, "must be finite").into());
        }
        let [e0, e1] = geometry.edge;
        let along = e1 - e0;
        let height = along.length();
        if !(height.is_finite() && height > 0.0) {
            return Err(InvalidValue::new(
                M,
                "edge length",
                height,
                "the shared edge must have a positive, finite length",
            )
            .into());
        }
        let t0 = along / height;
        let mut n0 = t0.perp();
        if n0.dot(cj - ci) < 0.0 {
            n0 = -n0;
        }
        let m = 0.5 * (e0 + e1);
        let (di, dj) = ((m - ci).dot(n0), (cj - m).dot(n0));
        let sides = di > 0.0 && dj > 0.0;
        if !sides {
            return Err(InvalidValue::new(
                M,
                "edge",
                di.min(dj),
                "the centres must lie on opposite sides of the shared edge",
            )
            .into());
        }
        let back = |a: f64, v: DVec2| DVec2::from_angle(-a).rotate(v);
        let [ai, aj] = geometry.angles;
        let half = 0.5 * height * t0;
        Ok(Self {
            constants: Constants::new(&parameters.spec()),
            parameters: *parameters,
            mid: [back(ai, m - ci), back(aj, m - cj)],
            half: [back(ai, half), back(aj, half)],
            normal: back(ai, n0),
            tangent: back(ai, t0),
            height,
            thickness,
            points,
            state: [PointState::default(); MAX_INTERFACE_POINTS],
            dissipated: 0.0,
            broken: false,
        })
    }

    /// The bond's parameters.
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, InterfaceBond, InterfaceParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    /// #     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// let bond = InterfaceBond::new(&g, &InterfaceParameters::concrete_matrix(), 5).unwrap();
    /// assert_eq!(bond.parameters(), InterfaceParameters::concrete_matrix());
    /// ```
    pub fn parameters(&self) -> InterfaceParameters {
        self.parameters
    }

    /// The number of integration points.
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, InterfaceBond, InterfaceParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    /// #     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// assert_eq!(InterfaceBond::new(&g, &InterfaceParameters::concrete_matrix(), 4).unwrap().points(), 4);
    /// ```
    pub fn points(&self) -> usize {
        self.points
    }

    /// Point `index` (0-based, from the first end of the edge), if it exists.
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, InterfaceBond, InterfaceParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    /// #     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// let bond = InterfaceBond::new(&g, &InterfaceParameters::concrete_matrix(), 3).unwrap();
    /// assert_eq!(bond.point(1).unwrap().weight, 4.0 / 3.0);
    /// assert!(bond.point(3).is_none());
    /// ```
    pub fn point(&self, index: usize) -> Option<InterfacePoint> {
        if index >= self.points {
            return None;
        }
        let (x, w) = lobatto(self.points);
        let s = &self.state[index];
        Some(InterfacePoint {
            position: x[index],
            weight: w[index],
            plastic_displacement: s.plastic,
            softening: s.softening,
            stress: s.stress,
        })
    }

    /// The length h of the reference edge.
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, InterfaceBond, InterfaceParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    /// #     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// assert_eq!(InterfaceBond::new(&g, &InterfaceParameters::concrete_matrix(), 5).unwrap().height(), 1.0);
    /// ```
    pub fn height(&self) -> f64 {
        self.height
    }

    /// The interface area h·t.
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, InterfaceBond, InterfaceParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    /// #     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 0.5, ..Default::default() };
    /// assert_eq!(InterfaceBond::new(&g, &InterfaceParameters::concrete_matrix(), 5).unwrap().area(), 0.5);
    /// ```
    pub fn area(&self) -> f64 {
        self.height * self.thickness
    }

    /// The energy dissipated so far by plastic flow and softening (not counting what the
    /// simulation books as released when the bond is removed).
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, InterfaceBond, InterfaceParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    /// #     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// assert_eq!(InterfaceBond::new(&g, &InterfaceParameters::concrete_matrix(), 5).unwrap()
    ///     .dissipated_energy(), 0.0);
    /// ```
    pub fn dissipated_energy(&self) -> f64 {
        self.dissipated
    }

    /// Whether every point is fully softened and the bond is gone.
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, InterfaceBond, InterfaceParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    /// #     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// assert!(!InterfaceBond::new(&g, &InterfaceParameters::concrete_matrix(), 5).unwrap().is_broken());
    /// ```
    pub fn is_broken(&self) -> bool {
        self.broken
    }

    /// The displacement jumps (u_n, u_t) at point `index` for the kinematics `k`, in the
    /// current reference frame of particle i (zero for a rigid motion).
    ///
    /// ```
    /// # use dem_cohesion::{BondGeometry, BondKinematics, InterfaceBond, InterfaceParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    /// #     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// let bond = InterfaceBond::new(&g, &InterfaceParameters::concrete_matrix(), 5).unwrap();
    /// // j slid by 1 µm along the edge (+y is the edge's tangent here).
    /// let k = BondKinematics { position: [DVec2::ZERO, DVec2::new(1.0, 1e-6)], ..Default::default() };
    /// let [un, ut] = bond.jump(2, &k).unwrap();
    /// assert!(un.abs() < 1e-18 && (ut - 1e-6).abs() < 1e-18);
    /// ```
    pub fn jump(&self, index: usize, k: &BondKinematics) -> Option<[f64; 2]> {
        if index >= self.points {
            return None;
        }
        let f = self.frame(k);
        let (x, _) = lobatto(self.points);
        let (_, u) = f.jump(x[index]);
        Some(u)
    }

    #[inline]
    fn frame(&self, k: &BondKinematics) -> Frame {
        let ri = DVec2::from_angle(k.angle[0]);
        let rj = DVec2::from_angle(k.angle[1]);
        Frame {
            d: k.position[1] - k.position[0],
            mid: [ri.rotate(self.mid[0]), rj.rotate(self.mid[1])],
            half: [ri.rotate(self.half[0]), rj.rotate(self.half[1])],
            n: ri.rotate(self.normal),
            t: ri.rotate(self.tangent),
        }
    }
}

/// A view of one integration point of an interface.
///
/// ```
/// use dem_cohesion::{BondGeometry, CohesionModel, InterfaceParameters, SofteningInterface};
/// use dem_cohesion::glam::DVec2;
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
///     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
/// let bond = SofteningInterface::new(InterfaceParameters::concrete_matrix()).bond(&g).unwrap();
/// let p = bond.point(0).unwrap();
/// assert_eq!((p.position, p.weight, p.softening), (-1.0, 0.1, 0.0));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct InterfacePoint {
    /// ξ ∈ [−1, 1] along the reference edge (−1 at its first end).
    pub position: f64,
    /// The quadrature weight (the weights sum to 2; the point stands for weight·h/2·t of
    /// interface area).
    pub weight: f64,
    /// Plastic displacement jumps u_n^p, u_t^p.
    pub plastic_displacement: [f64; 2],
    /// The softening variable κ ∈ [0, 1].
    pub softening: f64,
    /// The stresses σ_n (tension > 0), σ_t after the last step.
    pub stress: [f64; 2],
}

/// The current reference frame of an interface.
struct Frame {
    d: DVec2,
    mid: [DVec2; 2],
    half: [DVec2; 2],
    n: DVec2,
    t: DVec2,
}

impl Frame {
    /// j's copy of point ξ relative to j's centre, and the jump (u_n, u_t).
    #[inline]
    fn jump(&self, xi: f64) -> (DVec2, [f64; 2]) {
        let ri = self.mid[0] + xi * self.half[0];
        let rj = self.mid[1] + xi * self.half[1];
        let delta = self.d + (rj - ri);
        (rj, [delta.dot(self.n), delta.dot(self.t)])
    }
}

impl CohesionModel for SofteningInterface {
    type Bond = InterfaceBond;

    /// An interface along the shared edge with the model's parameters and points.
    fn bond(&self, geometry: &BondGeometry) -> Result<InterfaceBond, CohesionError> {
        self.bond_with(geometry, &self.parameters)
    }

    fn bond_force(&self, bond: &mut InterfaceBond, k: &BondKinematics) -> BondResponse {
        if bond.broken {
            return BondResponse {
                status: BondStatus::Broken,
                ..Default::default()
            };
        }
        let c = bond.constants;
        let f = bond.frame(k);
        let (x, w) = lobatto(bond.points);
        let scale = 0.5 * bond.height * bond.thickness;
        let (mut force_on_j, mut torque) = (DVec2::ZERO, [0.0; 2]);
        let (mut energy, mut dissipated) = (0.0, 0.0);
        let (mut all_soft, mut any_soft) = (true, false);
        let n = bond.points.min(MAX_INTERFACE_POINTS);
        for ((s, &xi), &wi) in bond.state[..n].iter_mut().zip(&x[..n]).zip(&w[..n]) {
            let (rj, u) = f.jump(xi);
            let (new, dd) = c.return_map(s, u);
            *s = new;
            let area = wi * scale;
            let [sn, st] = new.stress;
            let traction = area * (sn * f.n + st * f.t);
            force_on_j -= traction;
            torque[0] += (f.d + rj).perp_dot(traction);
            torque[1] -= rj.perp_dot(traction);
            energy += area * 0.5 * (sn * sn / c.kn + st * st / c.kt);
            dissipated += area * dd;
            all_soft &= new.softening >= 1.0;
            any_soft |= new.softening > 0.0;
        }
        bond.dissipated += dissipated;
        let status = if all_soft {
            bond.broken = true;
            BondStatus::Broken
        } else if any_soft {
            BondStatus::Damaged
        } else {
            BondStatus::Intact
        };
        BondResponse {
            force_on_j,
            torque,
            energy,
            dissipation_power: power(dissipated, k.dt),
            status,
        }
    }

    /// The interface carries compression itself.
    fn contact_while_bonded(&self) -> bool {
        false
    }

    /// Central differences of `bond_force` on a copy of the bond (see the type's docs).
    fn tangent_stiffness(&self, bond: &InterfaceBond, k: &BondKinematics) -> BondStiffness {
        let c = &bond.constants;
        let dx = 1e-2 * (c.sn / c.kn).min(c.st / c.kt);
        central_difference_stiffness(self, bond, k, [dx, dx / (0.5 * bond.height)])
    }
}
