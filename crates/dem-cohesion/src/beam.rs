//! The co-rotational Timoshenko beam shared by [`BrittleBeam`](crate::BrittleBeam) and
//! [`DamageBeam`](crate::DamageBeam): elastic constants, cross-section, the deformation
//! measured in the frame of the current chord, and the end forces.

use dem_geom::InvalidValue;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::{BondGeometry, BondKinematics, BondStiffness, CohesionError};

/// The elastic constants of a beam: Young's modulus E and shear modulus G (Pa in SI).
///
/// The paper gives only E for its beams (1000 kN/cm² = 1e10 Pa for the L-shape, 28 N/cm²
/// = 2.8e5 Pa for the glued nuts); G enters the shear stiffness G·A_Q and the shear
/// parameter Φ = 12EI/(G·A_Q·L²). Give it directly or through Poisson's ratio,
/// G = E / (2(1 + ν)).
///
/// ```
/// use dem_cohesion::BeamElasticity;
/// let e = BeamElasticity::from_poisson(1e10, 0.25).unwrap();
/// assert_eq!(e.shear_modulus(), 4e9);
/// assert_eq!(BeamElasticity::new(1e10, -1.0).unwrap_err().to_string(),
///     "BeamElasticity: `shear_modulus` = -1 is invalid: must be positive and finite");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ElasticityData", into = "ElasticityData")]
pub struct BeamElasticity {
    pub(crate) youngs_modulus: f64,
    pub(crate) shear_modulus: f64,
}

#[derive(Serialize, Deserialize)]
struct ElasticityData {
    youngs_modulus: f64,
    shear_modulus: f64,
}

impl TryFrom<ElasticityData> for BeamElasticity {
    type Error = CohesionError;
    fn try_from(d: ElasticityData) -> Result<Self, CohesionError> {
        Self::new(d.youngs_modulus, d.shear_modulus)
    }
}

impl From<BeamElasticity> for ElasticityData {
    fn from(e: BeamElasticity) -> Self {
        Self {
            youngs_modulus: e.youngs_modulus,
            shear_modulus: e.shear_modulus,
        }
    }
}

impl BeamElasticity {
    const NAME: &'static str = "BeamElasticity";

    /// E > 0 and G > 0.
    ///
    /// ```
    /// # use dem_cohesion::BeamElasticity;
    /// assert!(BeamElasticity::new(1e10, 4e9).is_ok());
    /// assert!(BeamElasticity::new(f64::NAN, 4e9).is_err());
    /// ```
    pub fn new(youngs_modulus: f64, shear_modulus: f64) -> Result<Self, CohesionError> {
        Ok(Self {
            youngs_modulus: InvalidValue::positive(Self::NAME, "youngs_modulus", youngs_modulus)?,
            shear_modulus: InvalidValue::positive(Self::NAME, "shear_modulus", shear_modulus)?,
        })
    }

    /// E > 0 and Poisson's ratio −1 < ν ≤ ½: G = E / (2(1 + ν)).
    ///
    /// ```
    /// # use dem_cohesion::BeamElasticity;
    /// assert_eq!(BeamElasticity::from_poisson(3.0, 0.5).unwrap().shear_modulus(), 1.0);
    /// assert_eq!(BeamElasticity::from_poisson(3.0, 0.6).unwrap_err().to_string(),
    ///     "BeamElasticity: `poisson_ratio` = 0.6 is invalid: must lie in (-1, 0.5]");
    /// ```
    pub fn from_poisson(youngs_modulus: f64, poisson_ratio: f64) -> Result<Self, CohesionError> {
        let e = InvalidValue::positive(Self::NAME, "youngs_modulus", youngs_modulus)?;
        let nu = InvalidValue::require(
            Self::NAME,
            "poisson_ratio",
            poisson_ratio,
            poisson_ratio > -1.0 && poisson_ratio <= 0.5,
            "must lie in (-1, 0.5]",
        )?;
        Self::new(e, e / (2.0 * (1.0 + nu)))
    }

    /// E.
    ///
    /// ```
    /// # use dem_cohesion::BeamElasticity;
    /// assert_eq!(BeamElasticity::new(2.0, 1.0).unwrap().youngs_modulus(), 2.0);
    /// ```
    pub fn youngs_modulus(&self) -> f64 {
        self.youngs_modulus
    }

    /// G.
    ///
    /// ```
    /// # use dem_cohesion::BeamElasticity;
    /// assert_eq!(BeamElasticity::new(2.0, 1.0).unwrap().shear_modulus(), 1.0);
    /// ```
    pub fn shear_modulus(&self) -> f64 {
        self.shear_modulus
    }
}

/// The cross-section of a beam: height h (the extent across the beam, in the plane), area
/// A, second moment of area I and shear area A_Q.
///
/// The default of both beam models is [`BeamSection::from_geometry`]: a rectangle of the
/// shared edge's length h times the bond's out-of-plane thickness t, A = h·t,
/// I = t·h³/12, A_Q = 5/6·A. Forces and moments of the beam are then those of the slab of
/// thickness t.
///
/// ```
/// use dem_cohesion::BeamSection;
/// let s = BeamSection::rectangular(0.02, 1.0).unwrap();
/// assert_eq!(s.area(), 0.02);
/// assert!((s.inertia() - 1.0 * 0.02f64.powi(3) / 12.0).abs() < 1e-20);
/// assert!((s.shear_area() - 5.0 / 6.0 * 0.02).abs() < 1e-18);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "SectionData", into = "SectionData")]
pub struct BeamSection {
    height: f64,
    area: f64,
    inertia: f64,
    shear_area: f64,
}

#[derive(Serialize, Deserialize)]
struct SectionData {
    height: f64,
    area: f64,
    inertia: f64,
    shear_area: f64,
}

impl TryFrom<SectionData> for BeamSection {
    type Error = CohesionError;
    fn try_from(d: SectionData) -> Result<Self, CohesionError> {
        Self::new(d.height, d.area, d.inertia, d.shear_area)
    }
}

impl From<BeamSection> for SectionData {
    fn from(s: BeamSection) -> Self {
        Self {
            height: s.height,
            area: s.area,
            inertia: s.inertia,
            shear_area: s.shear_area,
        }
    }
}

impl BeamSection {
    const NAME: &'static str = "BeamSection";

    /// The shear coefficient of a rectangle, A_Q = 5/6·A.
    ///
    /// ```
    /// # use dem_cohesion::BeamSection;
    /// let s = BeamSection::rectangular(0.6, 1.0).unwrap();
    /// assert!((s.shear_area() - BeamSection::RECTANGLE_SHEAR_COEFFICIENT * 0.6).abs() < 1e-15);
    /// ```
    pub const RECTANGLE_SHEAR_COEFFICIENT: f64 = 5.0 / 6.0;

    /// A general section; every value > 0. The height is the distance between the
    /// outermost fibres (it enters the equivalent strain of eq. 16).
    ///
    /// ```
    /// # use dem_cohesion::BeamSection;
    /// assert!(BeamSection::new(0.1, 0.1, 1e-4, 0.08).is_ok());
    /// assert_eq!(BeamSection::new(0.1, 0.0, 1e-4, 0.08).unwrap_err().to_string(),
    ///     "BeamSection: `area` = 0 is invalid: must be positive and finite");
    /// ```
    pub fn new(
        height: f64,
        area: f64,
        inertia: f64,
        shear_area: f64,
    ) -> Result<Self, CohesionError> {
        Ok(Self {
            height: InvalidValue::positive(Self::NAME, "height", height)?,
            area: InvalidValue::positive(Self::NAME, "area", area)?,
            inertia: InvalidValue::positive(Self::NAME, "inertia", inertia)?,
            shear_area: InvalidValue::positive(Self::NAME, "shear_area", shear_area)?,
        })
    }

    /// A rectangle of height h and width w: A = h·w, I = w·h³/12, A_Q = 5/6·A.
    ///
    /// ```
    /// # use dem_cohesion::BeamSection;
    /// assert_eq!(BeamSection::rectangular(2.0, 3.0).unwrap().inertia(), 2.0);
    /// assert!(BeamSection::rectangular(2.0, -3.0).is_err());
    /// ```
    pub fn rectangular(height: f64, width: f64) -> Result<Self, CohesionError> {
        let h = InvalidValue::positive(Self::NAME, "height", height)?;
        let w = InvalidValue::positive(Self::NAME, "width", width)?;
        let area = h * w;
        Self::new(
            h,
            area,
            w * h * h * h / 12.0,
            Self::RECTANGLE_SHEAR_COEFFICIENT * area,
        )
    }

    /// The default section of a bond: height = length of the shared edge, width = the
    /// bond's thickness t.
    ///
    /// ```
    /// use dem_cohesion::{BeamSection, BondGeometry, glam::DVec2};
    /// let g = BondGeometry { edge: [DVec2::new(0.5, -0.1), DVec2::new(0.5, 0.1)],
    ///                        thickness: 0.5, ..Default::default() };
    /// let s = BeamSection::from_geometry(&g).unwrap();
    /// assert!((s.height() - 0.2).abs() < 1e-15 && (s.area() - 0.1).abs() < 1e-15);
    /// ```
    pub fn from_geometry(geometry: &BondGeometry) -> Result<Self, CohesionError> {
        let h = (geometry.edge[1] - geometry.edge[0]).length();
        if !(h.is_finite() && h > 0.0) {
            return Err(InvalidValue::new(
                Self::NAME,
                "edge length",
                h,
                "the shared edge must have a positive, finite length",
            )
            .into());
        }
        let t = InvalidValue::positive(Self::NAME, "thickness", geometry.thickness)?;
        Self::rectangular(h, t)
    }

    /// h.
    ///
    /// ```
    /// # use dem_cohesion::BeamSection;
    /// assert_eq!(BeamSection::rectangular(2.0, 3.0).unwrap().height(), 2.0);
    /// ```
    pub fn height(&self) -> f64 {
        self.height
    }

    /// A.
    ///
    /// ```
    /// # use dem_cohesion::BeamSection;
    /// assert_eq!(BeamSection::rectangular(2.0, 3.0).unwrap().area(), 6.0);
    /// ```
    pub fn area(&self) -> f64 {
        self.area
    }

    /// I.
    ///
    /// ```
    /// # use dem_cohesion::BeamSection;
    /// assert_eq!(BeamSection::rectangular(2.0, 3.0).unwrap().inertia(), 2.0);
    /// ```
    pub fn inertia(&self) -> f64 {
        self.inertia
    }

    /// A_Q.
    ///
    /// ```
    /// # use dem_cohesion::BeamSection;
    /// assert_eq!(BeamSection::rectangular(2.0, 3.0).unwrap().shear_area(), 5.0);
    /// ```
    pub fn shear_area(&self) -> f64 {
        self.shear_area
    }
}

/// The deformation of a co-rotational beam, measured in the frame of its current chord.
///
/// * `axial_strain` ε_ax = (L − L₀)/L₀ (engineering strain, tension > 0);
/// * `rotations` φ_i, φ_j: the end rotations relative to the chord,
///   φ = (θ − θ₀) − (α − α₀) wrapped into (−π, π], α the chord's angle;
/// * `chord_rotation` α − α₀ and the current `length` L.
///
/// A rigid motion of the pair leaves all of ε_ax, φ_i, φ_j zero to round-off.
///
/// ```
/// use dem_cohesion::{BrittleBeam, BrittleBeamParameters, BondGeometry, BondKinematics};
/// use dem_cohesion::glam::DVec2;
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
///     edge: [DVec2::new(0.5, -0.1), DVec2::new(0.5, 0.1)], thickness: 1.0, ..Default::default() };
/// let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
/// let bond = dem_cohesion::CohesionModel::bond(&model, &g).unwrap();
/// // Particle j rotated by 1 mrad, nothing else: φ_j = 1e-3, φ_i = 0.
/// let k = BondKinematics { angle: [0.0, 1e-3], ..BondKinematics::at_rest(&g) };
/// let d = bond.deformation(&k);
/// assert_eq!(d.rotations, [0.0, 1e-3]);
/// assert_eq!(d.axial_strain, 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BeamDeformation {
    /// ε_ax = (L − L₀)/L₀.
    pub axial_strain: f64,
    /// φ_i, φ_j relative to the chord.
    pub rotations: [f64; 2],
    /// α − α₀, the rotation of the chord since bonding.
    pub chord_rotation: f64,
    /// The current length L of the chord.
    pub length: f64,
}

/// The rest state and stiffness of one beam (private to the crate). Read through serde
/// (a saved bond), it is checked: a finite chord whose length is the stored L₀ > 0,
/// finite angles of at most 1e9 rad, positive height and axial stiffness, finite bending
/// stiffnesses and
/// Φ ≥ 0 (a beam of length 0 would give NaN forces).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "BeamData", into = "BeamData")]
pub(crate) struct Beam {
    /// d₀ = x_j − x_i at bonding.
    pub chord: DVec2,
    /// L₀.
    pub length: f64,
    /// θ_i, θ_j at bonding.
    pub angles: [f64; 2],
    /// h.
    pub height: f64,
    /// EA/L₀.
    pub axial: f64,
    /// k₁ = EI(4+Φ)/(L₀(1+Φ)), k₂ = EI(2−Φ)/(L₀(1+Φ)).
    pub bending: [f64; 2],
    /// Φ = 12EI/(G A_Q L₀²).
    pub shear_parameter: f64,
}

/// The serialized form of [`Beam`], checked on the way in.
#[derive(Serialize, Deserialize)]
struct BeamData {
    chord: DVec2,
    length: f64,
    angles: [f64; 2],
    height: f64,
    axial: f64,
    bending: [f64; 2],
    shear_parameter: f64,
}

impl From<Beam> for BeamData {
    fn from(b: Beam) -> Self {
        Self {
            chord: b.chord,
            length: b.length,
            angles: b.angles,
            height: b.height,
            axial: b.axial,
            bending: b.bending,
            shear_parameter: b.shear_parameter,
        }
    }
}

impl TryFrom<BeamData> for Beam {
    type Error = CohesionError;
    fn try_from(d: BeamData) -> Result<Self, CohesionError> {
        const OWNER: &str = "beam";
        InvalidValue::positive(OWNER, "beam length", d.length)?;
        InvalidValue::finite_vector(OWNER, "chord", d.chord)?;
        let chord = d.chord.length();
        if (chord - d.length).abs() > 1e-9 * d.length {
            return Err(InvalidValue::new(
                OWNER,
                "chord length",
                chord,
                "must equal the beam length",
            )
            .into());
        }
        for a in d.angles {
            InvalidValue::finite(OWNER, "angles", a)?;
            if a.abs() > MAX_REST_ANGLE {
                return Err(InvalidValue::new(OWNER, "angles", a, MAX_REST_ANGLE_REASON).into());
            }
        }
        InvalidValue::positive(OWNER, "height", d.height)?;
        InvalidValue::positive(OWNER, "axial stiffness", d.axial)?;
        for k in d.bending {
            InvalidValue::finite(OWNER, "bending stiffness", k)?;
        }
        InvalidValue::non_negative(OWNER, "shear parameter", d.shear_parameter)?;
        Ok(Self {
            chord: d.chord,
            length: d.length,
            angles: d.angles,
            height: d.height,
            axial: d.axial,
            bending: d.bending,
            shear_parameter: d.shear_parameter,
        })
    }
}

impl Beam {
    pub(crate) fn new(
        model: &'static str,
        geometry: &BondGeometry,
        section: &BeamSection,
        elasticity: &BeamElasticity,
    ) -> Result<Self, CohesionError> {
        let chord = geometry.centres[1] - geometry.centres[0];
        let length = chord.length();
        if !(length.is_finite() && length > 0.0) {
            return Err(InvalidValue::new(
                model,
                "beam length",
                length,
                "the centres must be distinct and finite",
            )
            .into());
        }
        for a in geometry.angles {
            if !a.is_finite() {
                return Err(InvalidValue::new(model, "angles", a, "must be finite").into());
            }
            if a.abs() > MAX_REST_ANGLE {
                return Err(InvalidValue::new(model, "angles", a, MAX_REST_ANGLE_REASON).into());
            }
        }
        let ei = elasticity.youngs_modulus * section.inertia;
        let phi = 12.0 * ei / (elasticity.shear_modulus * section.shear_area * length * length);
        let c = ei / (length * (1.0 + phi));
        Ok(Self {
            chord,
            length,
            angles: geometry.angles,
            height: section.height,
            axial: elasticity.youngs_modulus * section.area / length,
            bending: [c * (4.0 + phi), c * (2.0 - phi)],
            shear_parameter: phi,
        })
    }

    /// The deformation and the unit vector e along the current chord.
    #[inline]
    pub(crate) fn deformation(&self, k: &BondKinematics) -> (BeamDeformation, DVec2) {
        let d = k.position[1] - k.position[0];
        let length = d.length();
        // L − L₀ without cancellation: (d − d₀)·(d + d₀)/(L + L₀).
        let elongation = (d - self.chord).dot(d + self.chord) / (length + self.length);
        let chord_rotation = self.chord.perp_dot(d).atan2(self.chord.dot(d));
        let rot = |a: usize| wrap(k.angle[a] - self.angles[a] - chord_rotation);
        (
            BeamDeformation {
                axial_strain: elongation / self.length,
                rotations: [rot(0), rot(1)],
                chord_rotation,
                length,
            },
            d / length,
        )
    }

    /// The undamaged local forces: axial force N (tension > 0) and the end moments
    /// m_i, m_j acting on the beam (counter-clockwise > 0) from the Timoshenko stiffness.
    #[inline]
    pub(crate) fn elastic(&self, def: &BeamDeformation) -> (f64, [f64; 2]) {
        let [pi, pj] = def.rotations;
        let [k1, k2] = self.bending;
        (
            self.axial * def.axial_strain * self.length,
            [k1 * pi + k2 * pj, k2 * pi + k1 * pj],
        )
    }

    /// ½·N·u and ½·(m_i φ_i + m_j φ_j) for the undamaged beam.
    #[inline]
    pub(crate) fn elastic_energy(&self, def: &BeamDeformation) -> (f64, f64) {
        let (n, m) = self.elastic(def);
        (
            0.5 * n * def.axial_strain * self.length,
            0.5 * (m[0] * def.rotations[0] + m[1] * def.rotations[1]),
        )
    }

    /// Curvature and shear strain at the mid-section from the end rotations (exact
    /// Timoshenko solution for end loads): κ_mid = (φ_j − φ_i)/L₀,
    /// γ_mid = Φ/(2(1+Φ))·(φ_i + φ_j).
    #[inline]
    pub(crate) fn mid_section(&self, def: &BeamDeformation) -> (f64, f64) {
        let [pi, pj] = def.rotations;
        let phi = self.shear_parameter;
        ((pj - pi) / self.length, 0.5 * phi / (1.0 + phi) * (pi + pj))
    }

    /// The tangent stiffness (exact Hessian of W = ½·ka·u² + ½·φᵀ·kb·φ) of a beam whose
    /// axial and bending stiffnesses are scaled by `scale`, at the deformation `def`, with
    /// the local forces `n`, `m` (those of the scaled beam).
    pub(crate) fn tangent(
        &self,
        def: &BeamDeformation,
        e: DVec2,
        scale: [f64; 2],
        n: f64,
        m: [f64; 2],
    ) -> BondStiffness {
        let l = def.length;
        let p = e.perp() / l;
        // Gradients of u, φ_i, φ_j with respect to (x_i, y_i, θ_i, x_j, y_j, θ_j).
        let gu = [-e.x, -e.y, 0.0, e.x, e.y, 0.0];
        let gi = [p.x, p.y, 1.0, -p.x, -p.y, 0.0];
        let gj = [p.x, p.y, 0.0, -p.x, -p.y, 1.0];
        let ka = scale[0] * self.axial;
        let [k1, k2] = [scale[1] * self.bending[0], scale[1] * self.bending[1]];
        // Second derivatives in d = x_j − x_i: ∇²u = (I − e eᵀ)/L, and of the chord angle
        // ∇²α = [[2 e_x e_y, e_y² − e_x²], [e_y² − e_x², −2 e_x e_y]]/L²; φ = θ − α + c.
        let hu = [
            [(1.0 - e.x * e.x) / l, -e.x * e.y / l],
            [-e.x * e.y / l, (1.0 - e.y * e.y) / l],
        ];
        let l2 = l * l;
        let ha = [
            [2.0 * e.x * e.y / l2, (e.y * e.y - e.x * e.x) / l2],
            [(e.y * e.y - e.x * e.x) / l2, -2.0 * e.x * e.y / l2],
        ];
        let ms = m[0] + m[1];
        let mut k = [[0.0; 6]; 6];
        for a in 0..6 {
            for b in 0..6 {
                k[a][b] = ka * gu[a] * gu[b]
                    + k1 * (gi[a] * gi[b] + gj[a] * gj[b])
                    + k2 * (gi[a] * gj[b] + gj[a] * gi[b]);
            }
        }
        // Geometric part on the translational blocks: sign +1 for (i,i), (j,j), −1 across.
        let idx = [(0usize, 1.0), (1, 1.0), (3, -1.0), (4, -1.0)];
        for &(a, sa) in &idx {
            for &(b, sb) in &idx {
                let (ra, rb) = (a % 3, b % 3);
                k[a][b] += sa * sb * (n * hu[ra][rb] - ms * ha[ra][rb]);
            }
        }
        symmetrize(&mut k);
        k
    }
}

/// The generalized forces of a beam with axial force `n` and end moments `m` (acting on
/// the beam) along the unit chord `e` of length `l`: force on j, torques on i and j.
#[inline]
pub(crate) fn end_forces(e: DVec2, l: f64, n: f64, m: [f64; 2]) -> (DVec2, [f64; 2]) {
    (-n * e + (m[0] + m[1]) / l * e.perp(), [-m[0], -m[1]])
}

/// The largest magnitude of a rest angle φ₀ (rad): beyond it the fractional turn that
/// [`wrap`] keeps is lost to round-off (the spacing of f64 near 1e9 is 1.2e-7 rad; near
/// 1e16 it is a whole radian), and a saved bond with φ₀ = 4e223 gave NaN forces.
pub(crate) const MAX_REST_ANGLE: f64 = 1e9;
const MAX_REST_ANGLE_REASON: &str = "must be at most 1e9 rad in magnitude (beyond it the angle's fraction of a turn is lost to round-off)";

/// Wraps an angle into (−π, π] without touching small angles (no round-off for them).
#[inline]
pub(crate) fn wrap(x: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if x.abs() <= PI {
        x
    } else {
        let y = x - TAU * (x / TAU).round();
        if y <= -PI { y + TAU } else { y }
    }
}

/// Replaces `k` by (k + kᵀ)/2, exactly symmetric.
#[allow(clippy::needless_range_loop)] // index pairs (a, b) and (b, a)
pub(crate) fn symmetrize(k: &mut BondStiffness) {
    for a in 0..6 {
        for b in (a + 1)..6 {
            let s = 0.5 * (k[a][b] + k[b][a]);
            k[a][b] = s;
            k[b][a] = s;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::wrap;
    use std::f64::consts::PI;

    #[test]
    fn wrap_keeps_small_angles_and_wraps_large_ones() {
        assert_eq!(wrap(1e-12), 1e-12);
        assert_eq!(wrap(-3.0), -3.0);
        assert!((wrap(2.0 * PI + 0.5) - 0.5).abs() < 1e-15);
        assert!((wrap(-7.0 * PI + 0.25) - (-PI + 0.25)).abs() < 1e-14);
        assert!(wrap(3.0 * PI) > 0.0);
    }
}
