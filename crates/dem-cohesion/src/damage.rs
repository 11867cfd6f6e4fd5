//! The beam with damage (paper Section 4.2).

use dem_geom::InvalidValue;
use serde::{Deserialize, Serialize};

use crate::beam::{Beam, BeamDeformation, BeamElasticity, BeamSection, end_forces};
use crate::check::power;

use crate::{
    BondGeometry, BondKinematics, BondResponse, BondStatus, BondStiffness, CohesionError,
    CohesionModel, central_difference_stiffness,
};

/// The parameters of a damage beam: elasticity (E, G), the equivalent strain ε₀ at which
/// damage starts and ε_m at which the section is fully damaged (eq. 15), 0 < ε₀ < ε_m.
///
/// ```
/// use dem_cohesion::{BeamElasticity, DamageBeamParameters};
/// let p = DamageBeamParameters::new(BeamElasticity::from_poisson(2.8e5, 0.2).unwrap(),
///                                   1.1e-3, 0.23).unwrap();
/// assert_eq!(p, DamageBeamParameters::glued_nuts());
/// assert_eq!(DamageBeamParameters::new(p.elasticity(), 0.3, 0.23).unwrap_err().to_string(),
///     "DamageBeam: `failure_strain` = 0.23 is invalid: must exceed damage_strain");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "DamageData", into = "DamageData")]
pub struct DamageBeamParameters {
    elasticity: BeamElasticity,
    damage_strain: f64,
    failure_strain: f64,
}

#[derive(Serialize, Deserialize)]
struct DamageData {
    elasticity: BeamElasticity,
    damage_strain: f64,
    failure_strain: f64,
}

impl TryFrom<DamageData> for DamageBeamParameters {
    type Error = CohesionError;
    fn try_from(d: DamageData) -> Result<Self, CohesionError> {
        Self::new(d.elasticity, d.damage_strain, d.failure_strain)
    }
}

impl From<DamageBeamParameters> for DamageData {
    fn from(p: DamageBeamParameters) -> Self {
        Self {
            elasticity: p.elasticity,
            damage_strain: p.damage_strain,
            failure_strain: p.failure_strain,
        }
    }
}

impl DamageBeamParameters {
    /// E, G from `elasticity`, ε₀ = `damage_strain` > 0, ε_m = `failure_strain` > ε₀.
    ///
    /// ```
    /// # use dem_cohesion::{BeamElasticity, DamageBeamParameters};
    /// let e = BeamElasticity::new(2.8e5, 1e5).unwrap();
    /// assert!(DamageBeamParameters::new(e, 1e-3, 0.2).is_ok());
    /// assert_eq!(DamageBeamParameters::new(e, -1e-3, 0.2).unwrap_err().to_string(),
    ///     "DamageBeam: `damage_strain` = -0.001 is invalid: must be positive and finite");
    /// ```
    pub fn new(
        elasticity: BeamElasticity,
        damage_strain: f64,
        failure_strain: f64,
    ) -> Result<Self, CohesionError> {
        let e0 = InvalidValue::positive(DamageBeam::NAME, "damage_strain", damage_strain)?;
        let em = InvalidValue::require(
            DamageBeam::NAME,
            "failure_strain",
            failure_strain,
            failure_strain > e0,
            "must exceed damage_strain",
        )?;
        Ok(Self {
            elasticity,
            damage_strain: e0,
            failure_strain: em,
        })
    }

    /// The glue of the cohesive steel nuts (Section 6.2.2) in SI: E = 28 N/cm² = 2.8e5 Pa,
    /// ε₀ = 1.1e-3, ε_m = 0.23. The paper gives no shear modulus; we take ν = 0.2,
    /// G = E/2.4.
    ///
    /// ```
    /// # use dem_cohesion::DamageBeamParameters;
    /// let p = DamageBeamParameters::glued_nuts();
    /// assert_eq!((p.damage_strain(), p.failure_strain()), (1.1e-3, 0.23));
    /// ```
    pub fn glued_nuts() -> Self {
        Self {
            elasticity: BeamElasticity::from_poisson(2.8e5, 0.2).expect("valid constants"),
            damage_strain: 1.1e-3,
            failure_strain: 0.23,
        }
    }

    /// E and G.
    ///
    /// ```
    /// # use dem_cohesion::DamageBeamParameters;
    /// assert_eq!(DamageBeamParameters::glued_nuts().elasticity().youngs_modulus(), 2.8e5);
    /// ```
    pub fn elasticity(&self) -> BeamElasticity {
        self.elasticity
    }

    /// ε₀.
    ///
    /// ```
    /// # use dem_cohesion::DamageBeamParameters;
    /// assert_eq!(DamageBeamParameters::glued_nuts().damage_strain(), 1.1e-3);
    /// ```
    pub fn damage_strain(&self) -> f64 {
        self.damage_strain
    }

    /// ε_m.
    ///
    /// ```
    /// # use dem_cohesion::DamageBeamParameters;
    /// assert_eq!(DamageBeamParameters::glued_nuts().failure_strain(), 0.23);
    /// ```
    pub fn failure_strain(&self) -> f64 {
        self.failure_strain
    }

    /// Both strains of eq. 15, ε₀ and ε_m, multiplied by `factor` > 0 (e.g. a ±10 % random
    /// strength per bond), the elasticity kept: the peak force and the failure elongation
    /// scale with `factor`, the dissipated energy with `factor`².
    ///
    /// ```
    /// # use dem_cohesion::DamageBeamParameters;
    /// let p = DamageBeamParameters::glued_nuts().with_strength_factor(1.1).unwrap();
    /// assert!((p.damage_strain() - 1.21e-3).abs() < 1e-15);
    /// assert!((p.failure_strain() - 0.253).abs() < 1e-15);
    /// assert!(DamageBeamParameters::glued_nuts().with_strength_factor(-1.0).is_err());
    /// ```
    pub fn with_strength_factor(&self, factor: f64) -> Result<Self, CohesionError> {
        let f = InvalidValue::positive(DamageBeam::NAME, "strength factor", factor)?;
        Self::new(
            self.elasticity,
            self.damage_strain * f,
            self.failure_strain * f,
        )
    }

    /// The damage of eq. 15 for the largest equivalent strain so far ε*:
    /// d = 0 for ε* ≤ ε₀, d = (ε_m/ε*)·(ε* − ε₀)/(ε_m − ε₀) for ε₀ < ε* < ε_m, d = 1 for
    /// ε* ≥ ε_m. The stress (1 − d)·E·ε* then falls linearly from E·ε₀ to 0.
    ///
    /// ```
    /// # use dem_cohesion::DamageBeamParameters;
    /// let p = DamageBeamParameters::glued_nuts();
    /// assert_eq!(p.damage(1e-3), 0.0);
    /// assert_eq!(p.damage(0.3), 1.0);
    /// let e = 0.1;
    /// let s = (1.0 - p.damage(e)) * e;             // σ/E on the softening branch
    /// assert!((s - 1.1e-3 * (0.23 - e) / (0.23 - 1.1e-3)).abs() < 1e-15);
    /// ```
    pub fn damage(&self, max_equivalent_strain: f64) -> f64 {
        let (e0, em, e) = (
            self.damage_strain,
            self.failure_strain,
            max_equivalent_strain,
        );
        if e <= e0 || e.is_nan() {
            0.0
        } else if e >= em {
            1.0
        } else {
            (em / e) * (e - e0) / (em - e0)
        }
    }
}

/// The beam with damage of Section 4.2: the co-rotational Timoshenko beam of
/// [`BrittleBeam`](crate::BrittleBeam), failing gradually at its mid-section.
///
/// **Elasto-damage matrix (eq. 14).** The section stiffnesses are degraded by the
/// isotropic damage d: (1 − H d)·EA, (1 − d)·EI, (1 − d)·G A_Q, with H = 1 for ε_ax > 0
/// and H = 0 otherwise, so the axial stiffness is lost only in tension. Since EI and G A_Q
/// degrade alike, Φ is unchanged and the end forces are N = (1 − H d)·(EA/L₀)·u,
/// m = (1 − d)·m_el with m_el those of the undamaged beam.
///
/// **Equivalent strain (eq. 16) at the mid-section.** For end loads the Timoshenko beam
/// has a linear moment and a constant shear force; with the end rotations φ_i, φ_j
/// relative to the chord (moments m_i = k₁φ_i + k₂φ_j, m_j = k₂φ_i + k₁φ_j):
///
/// * the mid-span moment is (m_j − m_i)/2 = (k₁ − k₂)(φ_j − φ_i)/2 = EI(φ_j − φ_i)/L₀,
///   so κ_mid = (φ_j − φ_i)/L₀ (the anti-symmetric, uniform-bending mode);
/// * the shear force is V = (m_i + m_j)/L₀ = 6EI(φ_i + φ_j)/(L₀²(1 + Φ)), so
///   γ_mid = V/(G A_Q) = Φ/(2(1 + Φ))·(φ_i + φ_j) (the symmetric mode; zero for an
///   Euler–Bernoulli beam, Φ → 0, and the mean end rotation for a pure shear beam).
///
/// Both follow from the kinematics alone and do not change with d. Then
/// ε̃ = ⟨ε_ax + |κ_mid|·h/2⟩ + |γ_mid| (⟨·⟩ the Macaulay bracket: the most stretched fibre
/// of the mid-section, plus the shear strain, which alone drives failure in compression).
///
/// **Softening (eq. 15).** ε* = max over the history of ε̃ and d = d(ε*) of
/// [`DamageBeamParameters::damage`]; d never decreases. In uniaxial tension the force
/// rises as E A ε to E A ε₀ and falls linearly to zero at ε_m; unloading follows the
/// secant (1 − d)·E A ε back to the origin; in compression the full axial stiffness
/// returns. The bond fails at d = 1 (status [`BondStatus::Broken`]; its response still
/// carries the forces and remaining energy, e.g. of axial compression, which the
/// simulation books as released); while 0 < d < 1 the status is
/// [`BondStatus::Damaged`].
///
/// **Dissipation.** The damage dissipation rate is Y·ḋ with Y = H·W_ax + W_b the energy
/// of the undamaged beam at the current strains (W_ax axial, W_b bending and shear). Over
/// a step in which ε* grows from ε*₀ to ε*₁ the bond books
/// ΔD = (Y/ε̃²)·ε_m ε₀/(ε_m − ε₀)·(b − a), a = max(ε*₀, ε₀), b = min(ε*₁, ε_m),
/// the exact integral of Y dd along a proportional strain path (Y/ε̃² is constant on it and
/// ε̃² d'(ε̃) = ε_m ε₀/(ε_m − ε₀)); in uniaxial tension the total is ½ E A L₀ ε₀ ε_m, the
/// area under the force–elongation curve. The response reports ΔD/dt (0 if dt is not
/// positive); [`DamageBeamBond::dissipated_energy`] accumulates ΔD.
///
/// **Tangent stiffness.** By central differences of [`CohesionModel::bond_force`] on a
/// copy of the bond (steps 1e-4·ε₀·L₀ for the translations, 1e-4·ε₀ rad for the
/// rotations): the consistent tangent of the step, the softening one on the loading
/// front (there the two one-sided slopes are averaged).
///
/// ```
/// use dem_cohesion::{BondGeometry, BondKinematics, BondStatus, CohesionModel, DamageBeam,
///                    DamageBeamParameters};
/// use dem_cohesion::glam::DVec2;
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::new(0.02, 0.0)],
///     edge: [DVec2::new(0.01, -0.005), DVec2::new(0.01, 0.005)], thickness: 0.01,
///     ..Default::default() };
/// let p = DamageBeamParameters::glued_nuts();
/// let model = DamageBeam::new(p);
/// let mut bond = model.bond(&g).unwrap();
/// // Half-way down the softening branch in tension.
/// let eps = 0.5 * (1.1e-3 + 0.23);
/// let k = BondKinematics { position: [DVec2::ZERO, DVec2::new(0.02 * (1.0 + eps), 0.0)],
///                          ..BondKinematics::at_rest(&g) };
/// let r = model.bond_force(&mut bond, &k);
/// let ea = 2.8e5 * 0.01 * 0.01;
/// assert!((-r.force_on_j.x - 0.5 * ea * 1.1e-3).abs() < 1e-12 * ea);
/// assert_eq!(r.status, BondStatus::Damaged);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DamageBeam {
    parameters: DamageBeamParameters,
}

impl DamageBeam {
    const NAME: &'static str = "DamageBeam";

    /// The model whose bonds have `parameters` unless given their own.
    ///
    /// ```
    /// # use dem_cohesion::{DamageBeam, DamageBeamParameters};
    /// let m = DamageBeam::new(DamageBeamParameters::glued_nuts());
    /// assert_eq!(m.parameters().failure_strain(), 0.23);
    /// ```
    pub fn new(parameters: DamageBeamParameters) -> Self {
        Self { parameters }
    }

    /// The default parameters.
    ///
    /// ```
    /// # use dem_cohesion::{DamageBeam, DamageBeamParameters};
    /// let p = DamageBeamParameters::glued_nuts();
    /// assert_eq!(DamageBeam::new(p).parameters(), p);
    /// ```
    pub fn parameters(&self) -> DamageBeamParameters {
        self.parameters
    }

    /// A bond with its own `parameters` and the default section of the geometry.
    ///
    /// ```
    /// # use dem_cohesion::{DamageBeam, DamageBeamParameters, BondGeometry};
    /// # use dem_cohesion::glam::DVec2;
    /// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X],
    ///     edge: [DVec2::new(0.5, -0.5), DVec2::new(0.5, 0.5)], thickness: 1.0, ..Default::default() };
    /// let model = DamageBeam::new(DamageBeamParameters::glued_nuts());
    /// let p = DamageBeamParameters::new(model.parameters().elasticity(), 2e-3, 0.3).unwrap();
    /// assert_eq!(model.bond_with(&g, &p).unwrap().parameters(), p);
    /// ```
    pub fn bond_with(
        &self,
        geometry: &BondGeometry,
        parameters: &DamageBeamParameters,
    ) -> Result<DamageBeamBond, CohesionError> {
        DamageBeamBond::new(geometry, &BeamSection::from_geometry(geometry)?, parameters)
    }
}

/// One damage beam: rest state, stiffness, parameters and damage history
/// (ε*, d, the energy dissipated so far).
///
/// ```
/// use dem_cohesion::{BeamSection, BondGeometry, DamageBeamBond, DamageBeamParameters};
/// use dem_cohesion::glam::DVec2;
/// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
/// let bond = DamageBeamBond::new(&g, &BeamSection::rectangular(0.5, 1.0).unwrap(),
///                                &DamageBeamParameters::glued_nuts()).unwrap();
/// assert_eq!((bond.damage(), bond.max_equivalent_strain(), bond.dissipated_energy()),
///            (0.0, 0.0, 0.0));
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DamageBeamBond {
    beam: Beam,
    parameters: DamageBeamParameters,
    max_equivalent_strain: f64,
    damage: f64,
    dissipated: f64,
    broken: bool,
}

impl DamageBeamBond {
    /// A beam between the centres of `geometry` with an explicit `section` and
    /// `parameters`, undamaged.
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, DamageBeamBond, DamageBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// let g = BondGeometry { centres: [DVec2::ZERO, DVec2::new(f64::NAN, 0.0)], ..Default::default() };
    /// assert!(DamageBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    ///                             &DamageBeamParameters::glued_nuts()).is_err());
    /// ```
    pub fn new(
        geometry: &BondGeometry,
        section: &BeamSection,
        parameters: &DamageBeamParameters,
    ) -> Result<Self, CohesionError> {
        Ok(Self {
            beam: Beam::new(DamageBeam::NAME, geometry, section, &parameters.elasticity)?,
            parameters: *parameters,
            max_equivalent_strain: 0.0,
            damage: 0.0,
            dissipated: 0.0,
            broken: false,
        })
    }

    /// The bond's parameters.
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, DamageBeamBond, DamageBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = DamageBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &DamageBeamParameters::glued_nuts()).unwrap();
    /// assert_eq!(bond.parameters(), DamageBeamParameters::glued_nuts());
    /// ```
    pub fn parameters(&self) -> DamageBeamParameters {
        self.parameters
    }

    /// The damage d ∈ [0, 1].
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, DamageBeamBond, DamageBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = DamageBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &DamageBeamParameters::glued_nuts()).unwrap();
    /// assert_eq!(bond.damage(), 0.0);
    /// ```
    pub fn damage(&self) -> f64 {
        self.damage
    }

    /// ε*, the largest equivalent strain so far.
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, DamageBeamBond, DamageBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = DamageBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &DamageBeamParameters::glued_nuts()).unwrap();
    /// assert_eq!(bond.max_equivalent_strain(), 0.0);
    /// ```
    pub fn max_equivalent_strain(&self) -> f64 {
        self.max_equivalent_strain
    }

    /// The energy dissipated by damage so far (not counting what the simulation books as
    /// released when the bond is removed).
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, DamageBeamBond, DamageBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = DamageBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &DamageBeamParameters::glued_nuts()).unwrap();
    /// assert_eq!(bond.dissipated_energy(), 0.0);
    /// ```
    pub fn dissipated_energy(&self) -> f64 {
        self.dissipated
    }

    /// Whether the bond has failed (d = 1).
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, DamageBeamBond, DamageBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = DamageBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &DamageBeamParameters::glued_nuts()).unwrap();
    /// assert!(!bond.is_broken());
    /// ```
    pub fn is_broken(&self) -> bool {
        self.broken
    }

    /// The beam's deformation at `k` (co-rotational, see [`BeamDeformation`]).
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, BondKinematics, DamageBeamBond, DamageBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = DamageBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &DamageBeamParameters::glued_nuts()).unwrap();
    /// let k = BondKinematics { angle: [0.0, 0.01], ..BondKinematics::at_rest(&g) };
    /// assert_eq!(bond.deformation(&k).rotations, [0.0, 0.01]);
    /// ```
    pub fn deformation(&self, k: &BondKinematics) -> BeamDeformation {
        self.beam.deformation(k).0
    }

    /// The curvature κ_mid = (φ_j − φ_i)/L₀ and shear strain
    /// γ_mid = Φ/(2(1 + Φ))·(φ_i + φ_j) of the mid-section at `k`.
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, BondKinematics, DamageBeamBond, DamageBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = DamageBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &DamageBeamParameters::glued_nuts()).unwrap();
    /// // Opposite end rotations: uniform bending, no shear.
    /// let k = BondKinematics { angle: [-0.01, 0.01], ..BondKinematics::at_rest(&g) };
    /// let (kappa, gamma) = bond.mid_section(&k);
    /// assert!((kappa - 0.02).abs() < 1e-15 && gamma.abs() < 1e-18);
    /// ```
    pub fn mid_section(&self, k: &BondKinematics) -> (f64, f64) {
        self.beam.mid_section(&self.beam.deformation(k).0)
    }

    /// The equivalent strain of eq. 16 at `k`: ε̃ = ⟨ε_ax + |κ_mid|·h/2⟩ + |γ_mid|.
    ///
    /// ```
    /// # use dem_cohesion::{BeamSection, BondGeometry, BondKinematics, DamageBeamBond, DamageBeamParameters};
    /// # use dem_cohesion::glam::DVec2;
    /// # let g = BondGeometry { centres: [DVec2::ZERO, DVec2::X], ..Default::default() };
    /// # let bond = DamageBeamBond::new(&g, &BeamSection::rectangular(1.0, 1.0).unwrap(),
    /// #     &DamageBeamParameters::glued_nuts()).unwrap();
    /// // Compressed by 1 %: no tensile part, no shear.
    /// let k = BondKinematics { position: [DVec2::ZERO, DVec2::new(0.99, 0.0)], ..Default::default() };
    /// assert_eq!(bond.equivalent_strain(&k), 0.0);
    /// ```
    pub fn equivalent_strain(&self, k: &BondKinematics) -> f64 {
        self.equivalent(&self.beam.deformation(k).0)
    }

    #[inline]
    fn equivalent(&self, def: &BeamDeformation) -> f64 {
        let (kappa, gamma) = self.beam.mid_section(def);
        (def.axial_strain + 0.5 * kappa.abs() * self.beam.height).max(0.0) + gamma.abs()
    }
}

impl CohesionModel for DamageBeam {
    type Bond = DamageBeamBond;

    /// A beam between the centres with the default section (shared edge × thickness) and
    /// the model's parameters.
    fn bond(&self, geometry: &BondGeometry) -> Result<DamageBeamBond, CohesionError> {
        self.bond_with(geometry, &self.parameters)
    }

    fn bond_force(&self, bond: &mut DamageBeamBond, k: &BondKinematics) -> BondResponse {
        if bond.broken {
            return BondResponse {
                status: BondStatus::Broken,
                ..Default::default()
            };
        }
        let p = bond.parameters;
        let (def, e) = bond.beam.deformation(k);
        let eq = bond.equivalent(&def);
        let old = bond.max_equivalent_strain;
        let new = old.max(eq); // NaN-safe: a NaN strain leaves the history alone
        let d = bond.damage.max(p.damage(new));
        let h = if def.axial_strain > 0.0 { 1.0 } else { 0.0 };
        let (wa, wb) = bond.beam.elastic_energy(&def);
        // Damage dissipation ∫ Y dd, exact on a proportional path (see the type's docs).
        let (e0, em) = (p.damage_strain, p.failure_strain);
        let (a, b) = (old.max(e0), new.min(em));
        let dissipated = if b > a && eq > 0.0 {
            ((h * wa + wb) / (eq * eq) * em * e0 / (em - e0) * (b - a)).max(0.0)
        } else {
            0.0
        };
        bond.max_equivalent_strain = new;
        bond.damage = d;
        bond.dissipated += dissipated;

        let (n, m) = bond.beam.elastic(&def);
        let (sa, sb) = (1.0 - h * d, 1.0 - d);
        let (f, torque) = end_forces(e, def.length, sa * n, [sb * m[0], sb * m[1]]);
        let status = if d >= 1.0 {
            bond.broken = true;
            BondStatus::Broken
        } else if d > 0.0 {
            BondStatus::Damaged
        } else {
            BondStatus::Intact
        };
        BondResponse {
            force_on_j: f,
            torque,
            energy: sa * wa + sb * wb,
            dissipation_power: power(dissipated, k.dt),
            status,
        }
    }

    /// Central differences of `bond_force` on a copy of the bond (see the type's docs).
    fn tangent_stiffness(&self, bond: &DamageBeamBond, k: &BondKinematics) -> BondStiffness {
        let e0 = bond.parameters.damage_strain;
        central_difference_stiffness(self, bond, k, [1e-4 * e0 * bond.beam.length, 1e-4 * e0])
    }
}
