//! The softening interface (paper Section 4.3).

use dem_geom::InvalidValue;
use glam::DVec2;
use serde::{Deserialize, Serialize};

use crate::check::power;

use crate::{
    BondGeometry, BondKinematics, BondResponse, BondStatus, BondStiffness, CohesionError,
    CohesionModel, central_difference_stiffness,
};

/// The largest number of integration points of an interface.
///
/// ```
/// use dem_cohesion::{InterfaceParameters, MAX_INTERFACE_POINTS, SofteningInterface};
/// let m = SofteningInterface::new(InterfaceParameters::concrete_matrix());
/// assert!(m.with_points(MAX_INTERFACE_POINTS).is_ok());
/// assert!(m.with_points(MAX_INTERFACE_POINTS + 1).is_err());
/// ```
pub const MAX_INTERFACE_POINTS: usize = 8;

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

/// Derived constants of one interface.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Constants {
    kn: f64,
    kt: f64,
    sn: f64,
    st: f64,
    /// ū_n = 2 G_f,n/σ_n^max, ū_t = 2 G_f,t/σ_t^max.
    un: f64,
    ut: f64,
    tan_phi: f64,
    tan_gamma: f64,
    tan_psi: f64,
    brittle: bool,
}

impl Constants {
    fn new(s: &InterfaceSpec) -> Self {
        let mut c = Self {
            kn: s.normal_stiffness,
            kt: s.tangential_stiffness,
            sn: s.tensile_strength,
            st: s.shear_strength,
            un: 2.0 * s.normal_fracture_energy / s.tensile_strength,
            ut: 2.0 * s.shear_fracture_energy / s.shear_strength,
            tan_phi: s.friction_angle.tan(),
            tan_gamma: s.cutoff_angle.tan(),
            tan_psi: s.dilatancy_angle.tan(),
            brittle: false,
        };
        let [a11, a12, a21, a22] = c.matrix(true);
        c.brittle = !(a11 > 0.0 && a22 > 0.0 && a11 * a22 - a12 * a21 > 0.0);
        c
    }

    /// The matrix A of the return map, f = f_trial − A·Δλ, with or without softening.
    #[inline]
    fn matrix(&self, softening: bool) -> [f64; 4] {
        let s = if softening { 1.0 } else { 0.0 };
        [
            self.kn - s * self.sn / self.un,
            self.kn * self.tan_psi + self.tan_gamma * self.kt - s * self.sn / self.ut,
            self.tan_phi * self.kn - s * self.st / self.un,
            self.kt + self.tan_phi * self.tan_psi * self.kn - s * self.st / self.ut,
        ]
    }

    /// f₁ (tension cut-off) and f₂ (Coulomb) at stress σ = (σ_n, σ_t) and softening κ.
    #[inline]
    fn yield_values(&self, s: [f64; 2], kappa: f64) -> [f64; 2] {
        let tau = s[1].abs();
        let r = 1.0 - kappa;
        [
            s[0] + self.tan_gamma * tau - r * self.sn,
            tau + self.tan_phi * s[0] - r * self.st,
        ]
    }

    /// The plastic multipliers (Δλ₁, Δλ₂) ≥ 0 solving the linear complementarity problem
    /// of the return map from the trial stress `tr` with trial yield values `f`.
    fn multipliers(&self, tr: [f64; 2], f: [f64; 2], softening: bool, tol: f64) -> [f64; 2] {
        let [a11, a12, a21, a22] = self.matrix(softening);
        let tau = tr[1].abs();
        // Tension cut-off alone (it leaves σ_t unchanged).
        if f[0] > tol && a11 > 0.0 {
            let l1 = f[0] / a11;
            if f[1] - a21 * l1 <= tol {
                return [l1, 0.0];
            }
        }
        // Coulomb alone, if it does not reverse the shear stress.
        if f[1] > tol && a22 > 0.0 {
            let l2 = f[1] / a22;
            if f[0] - a12 * l2 <= tol && self.kt * l2 <= tau * (1.0 + 1e-12) {
                return [0.0, l2];
            }
        }
        // The corner.
        let det = a11 * a22 - a12 * a21;
        if det > 0.0 {
            let l1 = (f[0] * a22 - a12 * f[1]) / det;
            let l2 = (a11 * f[1] - a21 * f[0]) / det;
            if l1 >= 0.0 && l2 >= 0.0 && self.kt * l2 <= tau * (1.0 + 1e-12) {
                return [l1, l2];
            }
        }
        // The apex of |σ_t|: the shear stress is released, the cut-off holds σ_n.
        let l2 = tau / self.kt;
        let l1 = if a11 > 0.0 {
            ((f[0] - a12 * l2) / a11).max(0.0)
        } else {
            0.0
        };
        [l1, l2]
    }

    /// The stress after the plastic multipliers `l` from the trial `tr`.
    #[inline]
    fn corrected(&self, tr: [f64; 2], l: [f64; 2]) -> [f64; 2] {
        let sign = if tr[1] < 0.0 { -1.0 } else { 1.0 };
        [
            tr[0] - self.kn * (l[0] + self.tan_psi * l[1]),
            sign * (tr[1].abs() - self.kt * l[1]).max(0.0),
        ]
    }

    /// Where the segment from the admissible stress `old` to the trial `tr` leaves the
    /// elastic domain of softening `kappa`. Along the segment σ(a) = old + a·(tr − old),
    /// both yield functions are linear in a except for the kink of |σ_t| where σ_t
    /// changes sign; on each linear piece the first root is found in closed form, and the
    /// exit is the first root of either function (max(f₁, f₂) is convex and negative at
    /// a = 0).
    fn entry(&self, old: [f64; 2], tr: [f64; 2], kappa: f64) -> [f64; 2] {
        let at = |a: f64| [old[0] + a * (tr[0] - old[0]), old[1] + a * (tr[1] - old[1])];
        let f0 = self.yield_values(old, kappa);
        if f0[0].max(f0[1]) >= 0.0 {
            return old;
        }
        // The pieces: [0, a_kink] and [a_kink, 1] if σ_t changes sign inside.
        let dt = tr[1] - old[1];
        let kink = if dt != 0.0 { -old[1] / dt } else { -1.0 };
        let mut ends = [0.0, 1.0, 1.0];
        if kink > 0.0 && kink < 1.0 {
            ends[1] = kink;
        }
        let mut lo = f0;
        for w in 0..2 {
            let (a0, a1) = (ends[w], ends[w + 1]);
            if a1 <= a0 {
                continue;
            }
            let hi = self.yield_values(at(a1), kappa);
            let mut first = f64::INFINITY;
            for c in 0..2 {
                if lo[c] < 0.0 && hi[c] >= 0.0 {
                    first = first.min(a0 + (a1 - a0) * (-lo[c] / (hi[c] - lo[c])));
                }
            }
            if first.is_finite() {
                return at(first.clamp(a0, a1));
            }
            lo = hi;
        }
        tr
    }

    /// One integration point: elastic predictor, plastic corrector. Returns the new state
    /// and the energy per unit area dissipated in the step.
    fn return_map(&self, old: &PointState, u: [f64; 2]) -> (PointState, f64) {
        let tr = [
            self.kn * (u[0] - old.plastic[0]),
            self.kt * (u[1] - old.plastic[1]),
        ];
        let k0 = old.softening;
        let tol = 1e-12 * (self.sn + self.st);
        let f = self.yield_values(tr, k0);
        if !(f[0] > tol || f[1] > tol) {
            // Elastic (also for a NaN trial, which leaves the history alone).
            return (PointState { stress: tr, ..*old }, 0.0);
        }
        let inv = |l: [f64; 2]| l[0] / self.un + l[1] / self.ut;
        let mut capped = true;
        let mut l = [0.0; 2];
        if !self.brittle && k0 < 1.0 {
            l = self.multipliers(tr, f, true, tol);
            capped = k0 + inv(l) >= 1.0;
        }
        if capped {
            l = self.multipliers(tr, self.yield_values(tr, 1.0), false, tol);
        }
        let stress = self.corrected(tr, l);
        let sign = if tr[1] < 0.0 { -1.0 } else { 1.0 };
        let dp = [l[0] + self.tan_psi * l[1], sign * l[1]];
        let new = PointState {
            plastic: [old.plastic[0] + dp[0], old.plastic[1] + dp[1]],
            softening: if capped { 1.0 } else { k0 + inv(l) },
            stress,
        };
        // Trapezoidal rule for ∫ σ·du_p from the entry into the yield surface; with the
        // cap, the softening part ends where κ reaches 1 and the rest is perfectly plastic.
        let start = self.entry(old.stress, tr, k0);
        let dot = |s: [f64; 2]| s[0] * dp[0] + s[1] * dp[1];
        let beta = if capped && !self.brittle && k0 < 1.0 {
            let dk = inv(l);
            if dk > 0.0 {
                ((1.0 - k0) / dk).clamp(0.0, 1.0)
            } else {
                0.0
            }
        } else if capped && k0 >= 1.0 {
            0.0
        } else {
            1.0
        };
        let dissipated = 0.5 * beta * (dot(start) + dot(stress)) + (1.0 - beta) * dot(stress);
        (new, dissipated.max(0.0))
    }
}

/// The state of one integration point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct PointState {
    /// u_n^p, u_t^p.
    plastic: [f64; 2],
    /// κ ∈ [0, 1].
    softening: f64,
    /// σ_n, σ_t after the last step.
    stress: [f64; 2],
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

/// Gauss–Lobatto nodes (increasing) and weights on [−1, 1] for `n` = 3..=8 points (other
/// `n` are clamped): the ends ±1 and the roots of P′ₙ₋₁, weights 2/(n(n−1)Pₙ₋₁(x)²).
fn lobatto(n: usize) -> ([f64; MAX_INTERFACE_POINTS], [f64; MAX_INTERFACE_POINTS]) {
    const Z: f64 = 0.0;
    match n {
        ..=3 => (
            [-1.0, 0.0, 1.0, Z, Z, Z, Z, Z],
            [1.0 / 3.0, 4.0 / 3.0, 1.0 / 3.0, Z, Z, Z, Z, Z],
        ),
        4 => {
            let a = 0.447_213_595_499_957_9;
            (
                [-1.0, -a, a, 1.0, Z, Z, Z, Z],
                [1.0 / 6.0, 5.0 / 6.0, 5.0 / 6.0, 1.0 / 6.0, Z, Z, Z, Z],
            )
        }
        5 => {
            let a = 0.654_653_670_707_977_2;
            let (w0, w1) = (32.0 / 45.0, 49.0 / 90.0);
            (
                [-1.0, -a, 0.0, a, 1.0, Z, Z, Z],
                [0.1, w1, w0, w1, 0.1, Z, Z, Z],
            )
        }
        6 => {
            let (a, b) = (0.285_231_516_480_645_1, 0.765_055_323_929_464_7);
            let (wa, wb) = (0.554_858_377_035_486_3, 0.378_474_956_297_847);
            let we = 1.0 / 15.0;
            (
                [-1.0, -b, -a, a, b, 1.0, Z, Z],
                [we, wb, wa, wa, wb, we, Z, Z],
            )
        }
        7 => {
            let (a, b) = (0.468_848_793_470_714_23, 0.830_223_896_278_567);
            let (w0, wa, wb) = (
                256.0 / 525.0,
                0.431_745_381_209_862_6,
                0.276_826_047_361_565_96,
            );
            let we = 1.0 / 21.0;
            (
                [-1.0, -b, -a, 0.0, a, b, 1.0, Z],
                [we, wb, wa, w0, wa, wb, we, Z],
            )
        }
        _ => {
            let (a, b, c) = (
                0.209_299_217_902_478_88,
                0.591_700_181_433_142_3,
                0.871_740_148_509_606_6,
            );
            let (wa, wb, wc) = (
                0.412_458_794_658_703_9,
                0.341_122_692_483_504_35,
                0.210_704_227_143_506_03,
            );
            let we = 1.0 / 28.0;
            (
                [-1.0, -c, -b, -a, a, b, c, 1.0],
                [we, wc, wb, wa, wa, wb, wc, we],
            )
        }
    }
}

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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
            constants: Constants::new(&parameters.spec),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entry_into_the_yield_surface_agrees_with_bisection() {
        // The closed form against 60 bisections of the convex max(f₁, f₂) on random
        // segments from inside the domain, also across σ_t = 0 and with softening.
        let c = Constants::new(&InterfaceSpec::concrete_matrix());
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        let mut rnd = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut crossed = 0;
        for _ in 0..2000 {
            let kappa = (rnd() + 0.5) * 0.9;
            let old = [2.0 * c.sn * rnd(), 2.0 * c.st * rnd()];
            let tr = [old[0] + 4.0 * c.sn * rnd(), old[1] + 6.0 * c.st * rnd()];
            let g = |s: [f64; 2]| {
                let f = c.yield_values(s, kappa);
                f[0].max(f[1])
            };
            if g(old) >= 0.0 || g(tr) <= 0.0 {
                continue;
            }
            crossed += usize::from(old[1] * tr[1] < 0.0);
            let at = |a: f64| [old[0] + a * (tr[0] - old[0]), old[1] + a * (tr[1] - old[1])];
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if g(at(mid)) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let (e, b) = (c.entry(old, tr, kappa), at(hi));
            let scale = (tr[0] - old[0]).abs() + (tr[1] - old[1]).abs();
            assert!(
                (e[0] - b[0]).abs() + (e[1] - b[1]).abs() < 1e-12 * scale,
                "{e:?} against {b:?}"
            );
            assert!(g(e).abs() < 1e-9 * (c.sn + c.st));
        }
        assert!(crossed > 50, "{crossed} segments across σ_t = 0");
    }

    #[test]
    fn lobatto_rules_are_sorted_and_exact_to_degree_2n_minus_3() {
        for n in 3..=MAX_INTERFACE_POINTS {
            let (x, w) = lobatto(n);
            for k in 1..n {
                assert!(x[k] > x[k - 1], "n = {n}: {x:?}");
            }
            for p in 0..=(2 * n - 3) {
                let q: f64 = (0..n).map(|k| w[k] * x[k].powi(p as i32)).sum();
                let exact = if p % 2 == 0 {
                    2.0 / (p as f64 + 1.0)
                } else {
                    0.0
                };
                assert!(
                    (q - exact).abs() < 1e-15,
                    "n = {n}, degree {p}: {q} vs {exact}"
                );
            }
        }
    }
}
