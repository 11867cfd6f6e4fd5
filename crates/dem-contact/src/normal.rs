//! Normal contact laws (paper Section 3.1).

use serde::{Deserialize, Serialize};

use crate::params::validated_serde;

use crate::{ContactInput, InvalidValue, NormalForce, NormalLaw};

/// Tillemans–Herrmann normal law (eq. 5):
/// `f_n = t·E_n·A₀/d_c − M_eff·γ_n·v_n`, clamped at zero.
///
/// * `stiffness` E_n⁽¹⁾: a modulus (Pa in SI; the paper's 100 kN/cm² = 1e9 Pa); the elastic
///   force for a slab of thickness t is `t·E_n·A₀/d_c`.
/// * `damping` γ_n (1/s): viscous damping rate on the effective mass.
/// * d_c is the pair's characteristic length of eq. 6, 1/d_c = 1/d_c,i + 1/d_c,j with
///   d_c,i the equal-area diameter; **against a wall** it is the particle's own equal-area
///   diameter (a wall is an infinitely large body), so a particle pressed on a wall feels
///   half the stiffness it feels against an equal particle
///   ([`PairProperties::against_wall`](crate::PairProperties::against_wall)). The law reads
///   d_c from [`ContactInput::characteristic_length`].
/// * A face contact of length b₀ and overlap depth δ (A₀ ≈ b₀·δ) has the normal stiffness
///   `k = t·E_n·b₀/d_c` (N/m in SI).
///
/// The elastic part has no potential (the force is not the gradient of a function of the
/// configuration once contacts rotate): total energy is not conserved even without
/// damping. It reports no stored energy.
///
/// **Choosing Δt with damping.** A particle feels the dashpots of all its contacts at once:
/// with k contacts of effective mass M/2 its damping rate is about k·γ_n/2. The Gear
/// predictor–corrector is stable for strong damping only while that rate times Δt stays
/// below about 0.16 (`dem-integrate` docs: ζωΔt ≲ 0.08); velocity Verlet allows about
/// twenty times more. With the paper's γ_n = 1e5 1/s and Δt = 1e-6 s a dense pack (k ≈ 6)
/// is beyond the Gear limit — use Verlet there, or a smaller step (see `docs/biaxial.md`).
///
/// ```
/// use dem_contact::{ContactInput, ContactPair, NormalLaw, TillemansHerrmann};
/// use dem_geom::{Overlap, glam::DVec2};
/// let law = TillemansHerrmann::new(1e9, 0.0).unwrap();
/// let o = Overlap { area: 1e-6, normal: DVec2::X, ..Default::default() };
/// let c = ContactInput { overlap: &o, relative_velocity: DVec2::ZERO, effective_mass: 1.0,
///     characteristic_length: 0.01, thickness: 1.0, dt: 1e-6, pair: ContactPair::Particles(0, 1) };
/// assert!((law.normal_force(&c, &mut ()).total - 1e5).abs() < 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ThData", into = "ThData")]
pub struct TillemansHerrmann {
    stiffness: f64,
    damping: f64,
}

validated_serde!(TillemansHerrmann, ThData, stiffness, damping);

impl TillemansHerrmann {
    const NAME: &'static str = "TillemansHerrmann";

    /// The law with modulus `stiffness` (E_n⁽¹⁾ > 0) and damping rate `damping` (γ_n ≥ 0).
    ///
    /// ```
    /// # use dem_contact::TillemansHerrmann;
    /// assert!(TillemansHerrmann::new(1e9, 1e5).is_ok());
    /// assert!(TillemansHerrmann::new(1e9, f64::NAN).is_err());
    /// ```
    pub fn new(stiffness: f64, damping: f64) -> Result<Self, InvalidValue> {
        Ok(Self {
            stiffness: InvalidValue::positive(Self::NAME, "stiffness", stiffness)?,
            damping: InvalidValue::non_negative(Self::NAME, "damping", damping)?,
        })
    }

    /// E_n⁽¹⁾.
    ///
    /// ```
    /// # use dem_contact::TillemansHerrmann;
    /// assert_eq!(TillemansHerrmann::new(2.0, 0.0).unwrap().stiffness(), 2.0);
    /// ```
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// γ_n.
    ///
    /// ```
    /// # use dem_contact::TillemansHerrmann;
    /// assert_eq!(TillemansHerrmann::new(2.0, 3.0).unwrap().damping(), 3.0);
    /// ```
    pub fn damping(&self) -> f64 {
        self.damping
    }
}

impl NormalLaw for TillemansHerrmann {
    type State = ();

    #[inline]
    fn normal_force(&self, c: &ContactInput<'_>, _: &mut ()) -> NormalForce {
        let v_n = c.normal_velocity();
        let elastic = c.thickness * self.stiffness * c.overlap.area / c.characteristic_length;
        let viscous = -c.effective_mass * self.damping * v_n;
        NormalForce::spring_dashpot(elastic, viscous, v_n, 0.0)
    }

    fn validate(&self) -> Result<(), InvalidValue> {
        Self::new(self.stiffness, self.damping).map(|_| ())
    }

    /// Eq. 5 is no gradient of a potential (its force is not the derivative of an energy
    /// of the overlap): no energy is reported.
    fn has_potential(&self) -> bool {
        false
    }
}

/// Feng–Owen type normal law (eq. 7): `f_n = t·E_n·A₀·b₀ − M_eff·γ_n·v_n`, clamped at zero.
///
/// * `stiffness` E_n⁽²⁾ (N/m⁴ in SI; the paper's 1.0e2 N/cm⁴ = 1e10 N/m⁴): a force per
///   unit thickness per unit of A₀·b₀ (m³), so no characteristic length enters, against a
///   particle or a wall alike.
/// * `damping` γ_n (1/s); the dashpot acts on M_eff, which is the particle's mass against a
///   wall.
/// * A face contact of length b₀ (A₀ ≈ b₀·δ) has the normal stiffness `k = t·E_n·b₀²`
///   (N/m in SI).
///
/// The elastic part is the derivative of the potential `W = ½·t·E_n·A₀²` (dA₀/dδ = b₀, and
/// the geometry of [`mod@dem_geom::overlap`] makes the normal and contact point exactly those of
/// the gradient), so without damping the total energy, kinetic + W, is conserved up to the
/// integrator's error. W is reported as the stored energy.
///
/// ```
/// use dem_contact::{ContactInput, ContactPair, FengOwen, NormalLaw};
/// use dem_geom::{Overlap, glam::DVec2};
/// let law = FengOwen::new(1e10, 0.0).unwrap();
/// let o = Overlap { area: 1e-6, contact_line_length: 0.01, normal: DVec2::X, ..Default::default() };
/// let c = ContactInput { overlap: &o, relative_velocity: DVec2::ZERO, effective_mass: 1.0,
///     characteristic_length: 0.01, thickness: 1.0, dt: 1e-6, pair: ContactPair::Particles(0, 1) };
/// let f = law.normal_force(&c, &mut ());
/// assert!((f.total - 100.0).abs() < 1e-9);
/// assert!((f.energy - 0.5 * 1e10 * 1e-12).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "FoData", into = "FoData")]
pub struct FengOwen {
    stiffness: f64,
    damping: f64,
}

validated_serde!(FengOwen, FoData, stiffness, damping);

impl FengOwen {
    const NAME: &'static str = "FengOwen";

    /// The law with stiffness `stiffness` (E_n⁽²⁾ > 0) and damping rate `damping` (γ_n ≥ 0).
    ///
    /// ```
    /// # use dem_contact::FengOwen;
    /// assert!(FengOwen::new(1e10, 0.0).is_ok());
    /// assert_eq!(FengOwen::new(0.0, 0.0).unwrap_err().name, "stiffness");
    /// ```
    pub fn new(stiffness: f64, damping: f64) -> Result<Self, InvalidValue> {
        Ok(Self {
            stiffness: InvalidValue::positive(Self::NAME, "stiffness", stiffness)?,
            damping: InvalidValue::non_negative(Self::NAME, "damping", damping)?,
        })
    }

    /// E_n⁽²⁾.
    ///
    /// ```
    /// # use dem_contact::FengOwen;
    /// assert_eq!(FengOwen::new(2.0, 0.0).unwrap().stiffness(), 2.0);
    /// ```
    pub fn stiffness(&self) -> f64 {
        self.stiffness
    }

    /// γ_n.
    ///
    /// ```
    /// # use dem_contact::FengOwen;
    /// assert_eq!(FengOwen::new(2.0, 3.0).unwrap().damping(), 3.0);
    /// ```
    pub fn damping(&self) -> f64 {
        self.damping
    }
}

impl NormalLaw for FengOwen {
    type State = ();

    #[inline]
    fn normal_force(&self, c: &ContactInput<'_>, _: &mut ()) -> NormalForce {
        let v_n = c.normal_velocity();
        let a0 = c.overlap.area;
        let k = c.thickness * self.stiffness;
        let elastic = k * a0 * c.overlap.contact_line_length;
        let viscous = -c.effective_mass * self.damping * v_n;
        NormalForce::spring_dashpot(elastic, viscous, v_n, 0.5 * k * a0 * a0)
    }

    fn validate(&self) -> Result<(), InvalidValue> {
        Self::new(self.stiffness, self.damping).map(|_| ())
    }
}
