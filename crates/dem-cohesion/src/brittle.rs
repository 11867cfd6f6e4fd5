//! The brittle Timoshenko beam lattice (paper Section 4.1).

use dem_geom::InvalidValue;
use serde::{Deserialize, Serialize};

use crate::beam::{Beam, BeamDeformation, BeamElasticity, BeamSection, end_forces};
use crate::{
    BondGeometry, BondKinematics, BondResponse, BondStatus, BondStiffness, CohesionError,
    CohesionModel,
};

/// The parameters of a brittle beam: elasticity (E, G) and the thresholds of eq. 13,
/// ε_max (> 0) and φ_max (> 0, radians).
///
/// ```
/// use dem_cohesion::{BeamElasticity, BrittleBeamParameters};
/// let p = BrittleBeamParameters::new(BeamElasticity::from_poisson(1e10, 0.2).unwrap(),
///                                    0.03, 3f64.to_radians()).unwrap();
/// assert_eq!(p, BrittleBeamParameters::l_shape());
/// assert_eq!(BrittleBeamParameters::new(p.elasticity(), 0.0, 0.05).unwrap_err().to_string(),
///     "BrittleBeam: `max_strain` = 0 is invalid: must be positive and finite");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "BrittleData", into = "BrittleData")]
pub struct BrittleBeamParameters {
    elasticity: BeamElasticity,
    max_strain: f64,
    max_rotation: f64,
}

#[derive(Serialize, Deserialize)]
struct BrittleData {
    elasticity: BeamElasticity,
    max_strain: f64,
    max_rotation: f64,
}

impl TryFrom<BrittleData> for BrittleBeamParameters {
    type Error = CohesionError;
    fn try_from(d: BrittleData) -> Result<Self, CohesionError> {
        Self::new(d.elasticity, d.max_strain, d.max_rotation)
    }
}

impl From<BrittleBeamParameters> for BrittleData {
    fn from(p: BrittleBeamParameters) -> Self {
        Self {
            elasticity: p.elasticity,
            max_strain: p.max_strain,
            max_rotation: p.max_rotation,
        }
    }
}

impl BrittleBeamParameters {
    /// E, G from `elasticity`, ε_max = `max_strain`, φ_max = `max_rotation` (radians).
    ///
    /// ```
    /// # use dem_cohesion::{BeamElasticity, BrittleBeamParameters};
    /// let e = BeamElasticity::new(1e10, 4e9).unwrap();
    /// assert!(BrittleBeamParameters::new(e, 0.03, 0.05).is_ok());
    /// assert_eq!(BrittleBeamParameters::new(e, 0.03, f64::NAN).unwrap_err().to_string(),
    ///     "BrittleBeam: `max_rotation` = NaN is invalid: must be positive and finite");
    /// ```
    pub fn new(
        elasticity: BeamElasticity,
        max_strain: f64,
        max_rotation: f64,
    ) -> Result<Self, CohesionError> {
        Ok(Self {
            elasticity,
            max_strain: InvalidValue::positive(BrittleBeam::NAME, "max_strain", max_strain)?,
            max_rotation: InvalidValue::positive(BrittleBeam::NAME, "max_rotation", max_rotation)?,
        })
    }

    /// The beams of the L-shape test (Section 6.2.1) in SI: E = 1000 kN/cm² = 1e10 Pa,
    /// ε_max = 0.03, φ_max = 3°. The paper gives no shear modulus; we take ν = 0.2
    /// (concrete), G = E/2.4.
    ///
    /// ```
    /// # use dem_cohesion::BrittleBeamParameters;
    /// let p = BrittleBeamParameters::l_shape();
    /// assert_eq!(p.elasticity().youngs_modulus(), 1e10);
    /// assert_eq!(p.max_rotation(), 3f64.to_radians());
    /// ```
    pub fn l_shape() -> Self {
        Self {
            elasticity: BeamElasticity::from_poisson(1e10, 0.2).expect("valid constants"),
            max_strain: 0.03,
            max_rotation: 3f64.to_radians(),
        }
    }

    /// E and G.
    ///
    /// ```
    /// # use dem_cohesion::BrittleBeamParameters;
    /// assert_eq!(BrittleBeamParameters::l_shape().elasticity().shear_modulus(), 1e10 / 2.4);
    /// ```
    pub fn elasticity(&self) -> BeamElasticity {
        self.elasticity
    }

    /// ε_max.
    ///
    /// ```
    /// # use dem_cohesion::BrittleBeamParameters;
    /// assert_eq!(BrittleBeamParameters::l_shape().max_strain(), 0.03);
    /// ```
    pub fn max_strain(&self) -> f64 {
        self.max_strain
    }

    /// φ_max (radians).
    ///
    /// ```
    /// # use dem_cohesion::BrittleBeamParameters;
    /// assert!((BrittleBeamParameters::l_shape().max_rotation() - 0.0523599).abs() < 1e-6);
    /// ```
    pub fn max_rotation(&self) -> f64 {
        self.max_rotation
    }

    /// Both breaking thresholds of eq. 13, ε_max and φ_max, multiplied by `factor` > 0
    /// (e.g. a ±10 % random strength per bond), the elasticity kept: the bond breaks at
    /// `factor` times the load.
    ///
    /// ```
    /// # use dem_cohesion::BrittleBeamParameters;
    /// let p = BrittleBeamParameters::l_shape().with_strength_factor(0.9).unwrap();
    /// assert!((p.max_strain() - 0.027).abs() < 1e-15);
    /// assert!((p.max_rotation() - 0.9 * 3f64.to_radians()).abs() < 1e-15);
    /// assert!(BrittleBeamParameters::l_shape().with_strength_factor(f64::NAN).is_err());
    /// ```
    pub fn with_strength_factor(&self, factor: f64) -> Result<Self, CohesionError> {
        let f = InvalidValue::positive(BrittleBeam::NAME, "strength factor", factor)?;
        Self::new(self.elasticity, self.max_strain * f, self.max_rotation * f)
    }
}

/// The brittle beam lattice of Section 4.1: a massless Timoshenko beam between the centres
/// of mass of two neighbours, rigidly attached to both, elastic until eq. 13 is met.
///
/// **Kinematics (co-rotational).** With d = x_j − x_i, L = |d|, L₀ its length at bonding
/// and α the angle of d, the beam's deformation is measured relative to the current chord:
/// the elongation u = L − L₀ (ε_ax = u/L₀) and the end rotations
/// φ_i = Δθ_i − Δα, φ_j = Δθ_j − Δα (Δ: change since bonding). A rigid motion of the pair
/// gives exactly zero deformation, hence zero force.
///
/// **Stiffness (eqs. 11–12).** The local end forces are those of the standard 6×6
/// Timoshenko element, exact for end loads, written on its deformation modes:
/// N = (EA/L₀)·u and
///
/// ```text
/// m_i = k₁ φ_i + k₂ φ_j,   m_j = k₂ φ_i + k₁ φ_j,
/// k₁ = EI(4 + Φ)/(L₀(1 + Φ)),   k₂ = EI(2 − Φ)/(L₀(1 + Φ)),   Φ = 12EI/(G A_Q L₀²),
/// ```
///
/// the shear force being V = (m_i + m_j)/L. The forces on the particles are the exact
/// gradient of the energy W = ½ N u + ½ (m_i φ_i + m_j φ_j): on j, F_j = −N e + V e⊥
/// (e = d/L), on i the opposite; the torques on i and j about their centres are −m_i,
/// −m_j. The beam is conservative and its [tangent stiffness](CohesionModel::tangent_stiffness)
/// is analytic: the Hessian of W (material part plus the geometric part of N and V).
/// Forces are those of the section, i.e. of the slab of thickness t for the default
/// section h × t.
///
/// **Failure (eq. 13).** While ε_ax > 0 the beam breaks when
/// (ε_ax/ε_max)² + max(|φ_i|, |φ_j|)/φ_max ≥ 1; in compression (ε_ax ≤ 0) it never breaks.
/// Taken literally as in the paper, the criterion is discontinuous at ε_ax = 0: a beam
/// bent beyond φ_max holds at zero strain and breaks at the least tension.
/// The check uses the configuration of the current call; the response of the breaking
/// step carries the beam's forces and energy in that configuration and the status
/// [`BondStatus::Broken`]; the simulation removes the bond and books that energy as
/// released (the bond reports no dissipation of its own). Afterwards the bond gives no
/// force.
///
/// ```
/// use dem_cohesion::{BondGeometry, BondKinematics, BondStatus, BrittleBeam,
///                    BrittleBeamParameters, CohesionModel};
/// use dem_cohesion::glam::DVec2;
/// // Two unit squares side by side, sharing the edge x = 0.5 (h = 1, t = 1).
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
///     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
/// let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
/// let mut bond = model.bond(&g).unwrap();
/// // Stretched by 1 %: N = E·A·ε = 1e10 · 1 · 0.01.
/// let k = BondKinematics { position: [DVec2::ZERO, DVec2::new(1.01, 0.0)], ..BondKinematics::at_rest(&g) };
/// let r = model.bond_force(&mut bond, &k);
/// assert!((r.force_on_j.x + 1e8).abs() < 1e-3);
/// assert_eq!(r.status, BondStatus::Intact);
/// // Beyond ε_max = 3 % it breaks.
/// let k = BondKinematics { position: [DVec2::ZERO, DVec2::new(1.031, 0.0)], ..k };
/// assert_eq!(model.bond_force(&mut bond, &k).status, BondStatus::Broken);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BrittleBeam {
    parameters: BrittleBeamParameters,
}

impl BrittleBeam {
    const NAME: &'static str = "BrittleBeam";

    /// The model whose bonds have `parameters` unless given their own.
    ///
    /// ```
    /// # use dem_cohesion::{BrittleBeam, BrittleBeamParameters};
    /// let m = BrittleBeam::new(BrittleBeamParameters::l_shape());
    /// assert_eq!(m.parameters().max_strain(), 0.03);
    /// ```
    pub fn new(parameters: BrittleBeamParameters) -> Self {
        Self { parameters }
    }

    /// The default parameters.
    ///
    /// ```
    /// # use dem_cohesion::{BrittleBeam, BrittleBeamParameters};
    /// let p = BrittleBeamParameters::l_shape();
    /// assert_eq!(BrittleBeam::new(p).parameters(), p);
    /// ```
    pub fn parameters(&self) -> BrittleBeamParameters {
        self.parameters
    }

    /// A bond with its own `parameters` (a phase of a microstructure, a random strength)
    /// and the default section of the geometry.
    ///
    /// ```
    /// # use dem_cohesion::{BrittleBeam, BrittleBeamParameters, BeamElasticity, BondGeometry};
    /// # use dem_cohesion::glam::DVec2;
    /// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    ///     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// let model = BrittleBeam::new(BrittleBeamParameters::l_shape());
    /// let weak = BrittleBeamParameters::new(BeamElasticity::from_poisson(1e10, 0.2).unwrap(),
    ///                                       0.9 * 0.03, 3f64.to_radians()).unwrap();
    /// assert_eq!(model.bond_with(&g, &weak).unwrap().parameters(), weak);
    /// ```
    pub fn bond_with(
        &self,
        geometry: &BondGeometry,
        parameters: &BrittleBeamParameters,
    ) -> Result<BrittleBeamBond, CohesionError> {
        BrittleBeamBond::new(geometry, &BeamSection::from_geometry(geometry)?, parameters)
    }
}

/// One brittle beam: its rest state, stiffness, thresholds, and whether it has broken.
///
/// ```
/// use dem_cohesion::{BeamSection, BondGeometry, BrittleBeamBond, BrittleBeamParameters};
/// use dem_cohesion::glam::DVec2;
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::new(0.0, 2.0)], ..Default::default() };
/// let bond = BrittleBeamBond::new(&g, &BeamSection::rectangular(0.5, 1.0).unwrap(),
///                                 &BrittleBeamParameters::l_shape()).unwrap();
/// assert_eq!(bond.rest_length(), 2.0);
/// assert!(!bond.is_broken());
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BrittleBeamBond {
    beam: Beam,
    parameters: BrittleBeamParameters,
    broken: bool,
}

impl BrittleBeamBond {
    /// A beam between the centres of `geometry` with an explicit `section` and
    /// `parameters`.
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, BrittleBeamBond, BrittleBeamParameters};
    /// let g = BondGeometry::default(); // both centres at the origin
    /// let err = BrittleBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    ///                                &BrittleBeamParameters::l_shape()).unwrap_err();
    /// assert_eq!(err.to_string(), "BrittleBeam: `beam length` = 0 is invalid: \
    ///                              the centres must be distinct and finite");
    /// ```
    pub fn new(
        geometry: &BondGeometry,
        section: &BeamSection,
        parameters: &BrittleBeamParameters,
    ) -> Result<Self, CohesionError> {
        Ok(Self {
            beam: Beam::new(BrittleBeam::NAME, geometry, section, &parameters.elasticity)?,
            parameters: *parameters,
            broken: false,
        })
    }

    /// The bond's parameters.
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, BrittleBeamBond, BrittleBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = BrittleBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &BrittleBeamParameters::l_shape()).unwrap();
    /// assert_eq!(bond.parameters(), BrittleBeamParameters::l_shape());
    /// ```
    pub fn parameters(&self) -> BrittleBeamParameters {
        self.parameters
    }

    /// L₀.
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, BrittleBeamBond, BrittleBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = BrittleBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &BrittleBeamParameters::l_shape()).unwrap();
    /// assert_eq!(bond.rest_length(), 1.0);
    /// ```
    pub fn rest_length(&self) -> f64 {
        self.beam.length
    }

    /// The shear parameter Φ = 12EI/(G A_Q L₀²).
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, BrittleBeamBond, BrittleBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// let bond = BrittleBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    ///     &BrittleBeamParameters::l_shape()).unwrap();
    /// // Φ = E h²/(G·5/6·L²) = 2.4·1.2 for h = L.
    /// assert!((bond.shear_parameter() - 2.88).abs() < 1e-12);
    /// ```
    pub fn shear_parameter(&self) -> f64 {
        self.beam.shear_parameter
    }

    /// Whether the bond has broken.
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, BrittleBeamBond, BrittleBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = BrittleBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &BrittleBeamParameters::l_shape()).unwrap();
    /// assert!(!bond.is_broken());
    /// ```
    pub fn is_broken(&self) -> bool {
        self.broken
    }

    /// The beam's deformation at `k` (co-rotational, see [`BeamDeformation`]).
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, BondKinematics, BrittleBeamBond, BrittleBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = BrittleBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &BrittleBeamParameters::l_shape()).unwrap();
    /// let k = BondKinematics { position: [DVec2::ZERO, DVec2::new(1.02, 0.0)], ..Default::default() };
    /// assert!((bond.deformation(&k).axial_strain - 0.02).abs() < 1e-15);
    /// ```
    pub fn deformation(&self, k: &BondKinematics) -> BeamDeformation {
        self.beam.deformation(k).0
    }

    /// The left side of eq. 13, (ε_ax/ε_max)² + max(|φ_i|, |φ_j|)/φ_max, while ε_ax > 0;
    /// zero in compression (where the beam cannot break). The beam breaks at ≥ 1.
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, BondKinematics, BrittleBeamBond, BrittleBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = BrittleBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &BrittleBeamParameters::l_shape()).unwrap();
    /// let k = BondKinematics { position: [DVec2::ZERO, DVec2::new(1.015, 0.0)], ..Default::default() };
    /// assert!((bond.failure_index(&k) - 0.25).abs() < 1e-12); // (0.015/0.03)²
    /// ```
    pub fn failure_index(&self, k: &BondKinematics) -> f64 {
        self.index(&self.beam.deformation(k).0)
    }

    #[inline]
    fn index(&self, def: &BeamDeformation) -> f64 {
        let eps = def.axial_strain;
        if eps > 0.0 {
            let r = eps / self.parameters.max_strain;
            let phi = def.rotations[0].abs().max(def.rotations[1].abs());
            r * r + phi / self.parameters.max_rotation
        } else {
            0.0
        }
    }
}

impl CohesionModel for BrittleBeam {
    type Bond = BrittleBeamBond;

    /// A beam between the centres with the default section (shared edge × thickness) and
    /// the model's parameters.
    fn bond(&self, geometry: &BondGeometry) -> Result<BrittleBeamBond, CohesionError> {
        self.bond_with(geometry, &self.parameters)
    }

    fn bond_force(&self, bond: &mut BrittleBeamBond, k: &BondKinematics) -> BondResponse {
        if bond.broken {
            return BondResponse {
                status: BondStatus::Broken,
                ..Default::default()
            };
        }
        let (def, e) = bond.beam.deformation(k);
        let (n, m) = bond.beam.elastic(&def);
        let (f, torque) = end_forces(e, def.length, n, m);
        let (wa, wb) = bond.beam.elastic_energy(&def);
        let status = if bond.index(&def) >= 1.0 {
            bond.broken = true;
            BondStatus::Broken
        } else {
            BondStatus::Intact
        };
        BondResponse {
            force_on_j: f,
            torque,
            energy: wa + wb,
            dissipation_power: 0.0,
            status,
        }
    }

    /// Analytic: the Hessian of the beam's energy at `k` (zero once broken).
    fn tangent_stiffness(&self, bond: &BrittleBeamBond, k: &BondKinematics) -> BondStiffness {
        if bond.broken {
            return [[0.0; 6]; 6];
        }
        let (def, e) = bond.beam.deformation(k);
        let (n, m) = bond.beam.elastic(&def);
        bond.beam.tangent(&def, e, [1.0, 1.0], n, m)
    }
}
