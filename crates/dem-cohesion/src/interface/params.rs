//! The parameters of a softening interface: plain data ([`InterfaceSpec`]) and checked
//! ([`InterfaceParameters`]), which serde reads through the same check.

use dem_geom::InvalidValue;
use serde::{Deserialize, Serialize};

use super::SofteningInterface;
use super::return_map::Constants;
use crate::CohesionError;

/// The parameters of a softening interface as plain data (the serialised form of
/// [`InterfaceParameters`], which checks them). All stresses are tension-positive; all
/// angles in radians; SI units in the comments, with the paper's concrete matrix
/// (Section 6.2.3) converted.
///
/// **Units of the stiffnesses.** k_n and k_t are stiffnesses *per unit interface area*:
/// the stress per unit displacement jump (Pa/m = N/m³). The paper gives
/// "k_n = 2000 kN/cm², k_t = 600 kN/cm²" for its 2-D model, in which every quantity is per
/// unit out-of-plane length and the length unit is the cm; read per unit area this is
/// 2000 kN/cm³ = 2e12 N/m³ and 600 kN/cm³ = 6e11 N/m³, which is what
/// [`InterfaceSpec::concrete_matrix`] uses. (With these values the elastic opening at
/// the tensile strength is σ_n^max/k_n = 0.2 µm, against a softening opening
/// 2 G_f,n/σ_n^max = 0.25 mm.) The force of a bond is that of its area h·t.
///
/// ```
/// use dem_cohesion::{InterfaceParameters, InterfaceSpec};
/// let weak = InterfaceSpec { tensile_strength: 1e5, ..InterfaceSpec::concrete_matrix() };
/// assert!(InterfaceParameters::new(weak).is_ok());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct InterfaceSpec {
    /// k_n > 0 (N/m³): normal stiffness per unit area; matrix 2e12.
    pub normal_stiffness: f64,
    /// k_t > 0 (N/m³): tangential stiffness per unit area; matrix 6e11.
    pub tangential_stiffness: f64,
    /// σ_n^max > 0 (Pa): tensile strength; matrix 0.04 kN/cm² = 4e5.
    pub tensile_strength: f64,
    /// σ_t^max > 0 (Pa): shear strength (cohesion) at zero normal stress; matrix
    /// 0.12 kN/cm² = 1.2e6. Must exceed σ_n^max·tan φ (the tension cut-off must cut the
    /// Coulomb cone before its apex).
    pub shear_strength: f64,
    /// G_f,n > 0 (J/m² = N/m): fracture energy in tension; matrix 4.996e-4 kN/cm = 49.96.
    pub normal_fracture_energy: f64,
    /// G_f,t > 0 (J/m²): fracture energy in shear; matrix 5.988e-3 kN/cm = 598.8.
    pub shear_fracture_energy: f64,
    /// φ ∈ [0, π/2): friction angle of the Coulomb surface; matrix 26.6°.
    pub friction_angle: f64,
    /// γ ∈ [0, π/2), γ + φ < π/2: inclination of the tension cut-off against the σ_t axis;
    /// matrix 10°.
    pub cutoff_angle: f64,
    /// ψ ∈ [0, φ]: dilatancy angle of the Coulomb plastic potential; matrix 0.
    pub dilatancy_angle: f64,
}

impl InterfaceSpec {
    /// The matrix phase of the concrete of Section 6.2.3 in SI (see the type's docs for
    /// the units): k_n = 2e12 N/m³, k_t = 6e11 N/m³, σ_n^max = 4e5 Pa, σ_t^max = 1.2e6 Pa,
    /// G_f,n = 49.96 J/m², G_f,t = 598.8 J/m², φ = 26.6°, γ = 10°, ψ = 0.
    ///
    /// ```
    /// # use dem_cohesion::InterfaceSpec;
    /// let s = InterfaceSpec::concrete_matrix();
    /// assert_eq!((s.normal_stiffness, s.tensile_strength), (2e12, 4e5));
    /// ```
    pub fn concrete_matrix() -> Self {
        Self {
            normal_stiffness: 2e12,
            tangential_stiffness: 6e11,
            tensile_strength: 4e5,
            shear_strength: 1.2e6,
            normal_fracture_energy: 49.96,
            shear_fracture_energy: 598.8,
            friction_angle: 26.6f64.to_radians(),
            cutoff_angle: 10f64.to_radians(),
            dilatancy_angle: 0.0,
        }
    }

    /// The spec with k_n, k_t and both strengths multiplied by the given ratios (the phase
    /// ratios of van Mier et al. in Section 6.2.3: bond/matrix 0.1, 0.4, 0.25;
    /// aggregate/matrix 2.8, 2.8, 100). Fracture energies and angles are kept.
    ///
    /// ```
    /// # use dem_cohesion::InterfaceSpec;
    /// let bond = InterfaceSpec::concrete_matrix().scaled(0.1, 0.4, 0.25);
    /// assert_eq!((bond.normal_stiffness, bond.shear_strength), (2e11, 3e5));
    /// ```
    pub fn scaled(self, normal_stiffness: f64, tangential_stiffness: f64, strength: f64) -> Self {
        Self {
            normal_stiffness: self.normal_stiffness * normal_stiffness,
            tangential_stiffness: self.tangential_stiffness * tangential_stiffness,
            tensile_strength: self.tensile_strength * strength,
            shear_strength: self.shear_strength * strength,
            ..self
        }
    }
}

/// The checked parameters of a softening interface (see [`InterfaceSpec`] for the
/// meaning, units and ranges). They serialise as an [`InterfaceSpec`] and are checked
/// again when read.
///
/// ```
/// use dem_cohesion::{InterfaceParameters, InterfaceSpec};
/// let p = InterfaceParameters::concrete_matrix();
/// assert_eq!(p.spec(), InterfaceSpec::concrete_matrix());
/// let bad = InterfaceSpec { dilatancy_angle: 0.6, ..InterfaceSpec::concrete_matrix() };
/// assert_eq!(InterfaceParameters::new(bad).unwrap_err().to_string(),
///     "SofteningInterface: `dilatancy_angle` = 0.6 is invalid: must lie in [0, friction_angle]");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "InterfaceSpec", into = "InterfaceSpec")]
pub struct InterfaceParameters {
    spec: InterfaceSpec,
}

impl TryFrom<InterfaceSpec> for InterfaceParameters {
    type Error = CohesionError;
    fn try_from(spec: InterfaceSpec) -> Result<Self, CohesionError> {
        Self::new(spec)
    }
}

impl From<InterfaceParameters> for InterfaceSpec {
    fn from(p: InterfaceParameters) -> Self {
        p.spec
    }
}

impl InterfaceParameters {
    /// Checks `spec`: stiffnesses, strengths and fracture energies positive and finite;
    /// 0 ≤ φ < π/2; 0 ≤ γ with γ + φ < π/2; 0 ≤ ψ ≤ φ; σ_t^max > σ_n^max·tan φ.
    ///
    /// ```
    /// # use dem_cohesion::{InterfaceParameters, InterfaceSpec};
    /// let bad = InterfaceSpec { shear_strength: 1e5, ..InterfaceSpec::concrete_matrix() };
    /// assert_eq!(InterfaceParameters::new(bad).unwrap_err().to_string(),
    ///     "SofteningInterface: `shear_strength` = 100000 is invalid: \
    ///      must exceed tensile_strength·tan(friction_angle)");
    /// ```
    pub fn new(spec: InterfaceSpec) -> Result<Self, CohesionError> {
        const M: &str = SofteningInterface::NAME;
        use std::f64::consts::FRAC_PI_2;
        InvalidValue::positive(M, "normal_stiffness", spec.normal_stiffness)?;
        InvalidValue::positive(M, "tangential_stiffness", spec.tangential_stiffness)?;
        InvalidValue::positive(M, "tensile_strength", spec.tensile_strength)?;
        InvalidValue::positive(M, "shear_strength", spec.shear_strength)?;
        InvalidValue::positive(M, "normal_fracture_energy", spec.normal_fracture_energy)?;
        InvalidValue::positive(M, "shear_fracture_energy", spec.shear_fracture_energy)?;
        let phi = spec.friction_angle;
        InvalidValue::require(
            M,
            "friction_angle",
            phi,
            (0.0..FRAC_PI_2).contains(&phi),
            "must lie in [0, π/2)",
        )?;
        let gam = spec.cutoff_angle;
        InvalidValue::require(
            M,
            "cutoff_angle",
            gam,
            gam >= 0.0 && gam + phi < FRAC_PI_2,
            "must be non-negative with cutoff_angle + friction_angle < π/2",
        )?;
        let psi = spec.dilatancy_angle;
        InvalidValue::require(
            M,
            "dilatancy_angle",
            psi,
            (0.0..=phi).contains(&psi),
            "must lie in [0, friction_angle]",
        )?;
        InvalidValue::require(
            M,
            "shear_strength",
            spec.shear_strength,
            spec.shear_strength > spec.tensile_strength * phi.tan(),
            "must exceed tensile_strength·tan(friction_angle)",
        )?;
        Ok(Self { spec })
    }

    /// [`InterfaceSpec::concrete_matrix`], checked.
    ///
    /// ```
    /// # use dem_cohesion::InterfaceParameters;
    /// assert!(!InterfaceParameters::concrete_matrix().is_locally_brittle());
    /// ```
    pub fn concrete_matrix() -> Self {
        Self {
            spec: InterfaceSpec::concrete_matrix(),
        }
    }

    /// The parameters as plain data.
    ///
    /// ```
    /// # use dem_cohesion::InterfaceParameters;
    /// assert_eq!(InterfaceParameters::concrete_matrix().spec().dilatancy_angle, 0.0);
    /// ```
    pub fn spec(&self) -> InterfaceSpec {
        self.spec
    }

    /// Both strengths multiplied by `factor` > 0 (e.g. a ±10 % random variation per bond),
    /// everything else kept.
    ///
    /// ```
    /// # use dem_cohesion::InterfaceParameters;
    /// let p = InterfaceParameters::concrete_matrix().with_strength_factor(1.1).unwrap();
    /// assert!((p.spec().tensile_strength - 4.4e5).abs() < 1e-9);
    /// assert!(InterfaceParameters::concrete_matrix().with_strength_factor(0.0).is_err());
    /// ```
    pub fn with_strength_factor(&self, factor: f64) -> Result<Self, CohesionError> {
        let f = InvalidValue::positive(SofteningInterface::NAME, "strength factor", factor)?;
        Self::new(InterfaceSpec {
            tensile_strength: self.spec.tensile_strength * f,
            shear_strength: self.spec.shear_strength * f,
            ..self.spec
        })
    }

    /// Whether an integration point would snap back: its softening is steeper than its
    /// elasticity (k_n ≤ σ_n^max/ū_n with ū_n = 2G_f,n/σ_n^max, the same in shear, or the
    /// coupled corner problem is not a P-matrix). Such points fail brittly: at first
    /// yield κ jumps to 1 (see [`SofteningInterface`]). The paper's aggregate phase
    /// (strengths × 100 with unchanged fracture energies) is brittle in this sense.
    ///
    /// ```
    /// # use dem_cohesion::{InterfaceParameters, InterfaceSpec};
    /// let aggregate = InterfaceSpec::concrete_matrix().scaled(2.8, 2.8, 100.0);
    /// assert!(InterfaceParameters::new(aggregate).unwrap().is_locally_brittle());
    /// ```
    pub fn is_locally_brittle(&self) -> bool {
        Constants::new(&self.spec).brittle
    }
}
