//! The contact-law traits and the data a law sees.

use dem_geom::{Overlap, glam::DVec2};

use crate::InvalidValue;

/// The two sides of a contact: two particles, or a particle and a wall. Laws may use the
/// indices to look up per-particle data of their own (e.g. a softer particle).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum ContactPair {
    /// Particles `i < j`; the normal points from `i` to `j`.
    Particles(u32, u32),
    /// A particle and a wall; the normal points from the particle into the wall.
    Wall {
        /// Index of the particle.
        particle: u32,
        /// Index of the wall.
        wall: u32,
    },
}

/// Everything a contact law sees of one contact at one step: the overlap geometry (paper
/// Fig. 1) and the kinematics and properties of the pair.
///
/// Forces are returned for the slab of out-of-plane thickness [`thickness`](Self::thickness):
/// a law whose paper form gives a force per unit thickness (eqs. 5, 7, 9) multiplies by it.
///
/// ```
/// use dem_contact::{ContactInput, ContactPair};
/// use dem_geom::{Overlap, glam::DVec2};
/// let overlap = Overlap { area: 1e-6, normal: DVec2::X, contact_line_length: 0.01,
///                         ..Default::default() };
/// let c = ContactInput {
///     overlap: &overlap,
///     relative_velocity: DVec2::new(-0.1, 0.2),
///     effective_mass: 0.5,
///     characteristic_length: 0.02,
///     thickness: 1.0,
///     dt: 1e-6,
///     pair: ContactPair::Particles(0, 1),
/// };
/// assert_eq!(c.normal_velocity(), -0.1);    // approaching
/// assert_eq!(c.tangential_velocity(), 0.2); // along t = n turned by +90°
/// ```
#[derive(Clone, Copy, Debug)]
pub struct ContactInput<'a> {
    /// The overlap: area A₀, contact line length b₀, normal **n** (from the first particle
    /// to the second, or from the particle into the wall), contact point.
    pub overlap: &'a Overlap,
    /// Velocity of the second body relative to the first at the contact point.
    pub relative_velocity: DVec2,
    /// M_eff = MᵢMⱼ/(Mᵢ + Mⱼ) (eq. 6); the particle's mass against a wall.
    pub effective_mass: f64,
    /// d_c with 1/d_c = 1/d_c,i + 1/d_c,j (eq. 6), d_c,i the equal-area diameter; the
    /// particle's own diameter against a wall.
    pub characteristic_length: f64,
    /// Out-of-plane thickness t of the contact (the smaller of the two particles').
    pub thickness: f64,
    /// The time step.
    pub dt: f64,
    /// Which bodies touch.
    pub pair: ContactPair,
}

/// What one body brings to its contacts: its mass, its characteristic length and its
/// out-of-plane thickness.
///
/// ```
/// use dem_contact::BodyProperties;
/// let nut = BodyProperties { mass: 0.0095, diameter: 0.0155, thickness: 0.005 };
/// assert_eq!(nut.mass, 0.0095);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BodyProperties {
    /// Mass M = ρ·A·t (kg in SI).
    pub mass: f64,
    /// Characteristic length d_c,i: the equal-area diameter (m in SI).
    pub diameter: f64,
    /// Out-of-plane thickness t (m in SI).
    pub thickness: f64,
}

/// The properties of a pair that a contact law sees, formed from its two bodies' (the
/// "physics" stage of YADE's geometry → physics → law sequence): the effective mass and
/// the characteristic length of eq. 6 and the thickness of the contact.
///
/// [`ContactLaw::pair_properties`] forms them, by default with
/// [`between`](Self::between) and [`against_wall`](Self::against_wall); a law may mix its
/// pairs otherwise.
///
/// ```
/// use dem_contact::{BodyProperties, PairProperties};
/// let a = BodyProperties { mass: 2.0, diameter: 0.02, thickness: 1.0 };
/// let b = BodyProperties { mass: 2.0, diameter: 0.02, thickness: 0.5 };
/// let p = PairProperties::between(&a, &b);
/// assert_eq!((p.effective_mass, p.characteristic_length, p.thickness), (1.0, 0.01, 0.5));
/// assert_eq!(PairProperties::against_wall(&a).effective_mass, 2.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PairProperties {
    /// M_eff (kg in SI).
    pub effective_mass: f64,
    /// d_c (m in SI).
    pub characteristic_length: f64,
    /// Out-of-plane thickness of the contact (m in SI).
    pub thickness: f64,
}

impl PairProperties {
    /// Two particles (eq. 6): M_eff = MᵢMⱼ/(Mᵢ + Mⱼ), d_c = dᵢdⱼ/(dᵢ + dⱼ) (that is,
    /// 1/d_c = 1/dᵢ + 1/dⱼ), and the thinner particle's thickness.
    ///
    /// ```
    /// # use dem_contact::{BodyProperties, PairProperties};
    /// let a = BodyProperties { mass: 1.0, diameter: 1.0, thickness: 1.0 };
    /// let b = BodyProperties { mass: 3.0, diameter: 3.0, thickness: 1.0 };
    /// assert_eq!(PairProperties::between(&a, &b).effective_mass, 0.75);
    /// ```
    #[inline]
    pub fn between(i: &BodyProperties, j: &BodyProperties) -> Self {
        Self {
            effective_mass: i.mass * j.mass / (i.mass + j.mass),
            characteristic_length: i.diameter * j.diameter / (i.diameter + j.diameter),
            thickness: i.thickness.min(j.thickness),
        }
    }

    /// A particle and a rigid wall: the wall is infinitely heavy and flat, so M_eff is the
    /// particle's mass and d_c the particle's own diameter.
    ///
    /// ```
    /// # use dem_contact::{BodyProperties, PairProperties};
    /// let a = BodyProperties { mass: 1.0, diameter: 0.1, thickness: 0.2 };
    /// let p = PairProperties::against_wall(&a);
    /// assert_eq!((p.effective_mass, p.characteristic_length, p.thickness), (1.0, 0.1, 0.2));
    /// ```
    #[inline]
    pub fn against_wall(i: &BodyProperties) -> Self {
        Self {
            effective_mass: i.mass,
            characteristic_length: i.diameter,
            thickness: i.thickness,
        }
    }
}

impl<'a> ContactInput<'a> {
    /// The input of one contact from its geometry, kinematics and pair properties.
    ///
    /// ```
    /// use dem_contact::{ContactInput, ContactPair, PairProperties};
    /// use dem_geom::{Overlap, glam::DVec2};
    /// let o = Overlap { area: 1e-6, normal: DVec2::X, ..Default::default() };
    /// let props = PairProperties { effective_mass: 0.5, characteristic_length: 0.02, thickness: 1.0 };
    /// let c = ContactInput::new(&o, DVec2::ZERO, props, 1e-6, ContactPair::Particles(0, 1));
    /// assert_eq!(c.effective_mass, 0.5);
    /// ```
    #[inline]
    pub fn new(
        overlap: &'a Overlap,
        relative_velocity: DVec2,
        properties: PairProperties,
        dt: f64,
        pair: ContactPair,
    ) -> Self {
        Self {
            overlap,
            relative_velocity,
            effective_mass: properties.effective_mass,
            characteristic_length: properties.characteristic_length,
            thickness: properties.thickness,
            dt,
            pair,
        }
    }
}

impl ContactInput<'_> {
    /// v_n = **v**·**n**: positive when the bodies separate.
    ///
    /// ```
    /// # use dem_contact::{ContactInput, ContactPair};
    /// # use dem_geom::{Overlap, glam::DVec2};
    /// # let o = Overlap { normal: DVec2::Y, ..Default::default() };
    /// # let c = ContactInput { overlap: &o, relative_velocity: DVec2::new(1.0, 2.0),
    /// #   effective_mass: 1.0, characteristic_length: 1.0, thickness: 1.0, dt: 1.0,
    /// #   pair: ContactPair::Particles(0, 1) };
    /// assert_eq!(c.normal_velocity(), 2.0);
    /// ```
    #[inline]
    pub fn normal_velocity(&self) -> f64 {
        self.relative_velocity.dot(self.overlap.normal)
    }

    /// v_t = **v**·**t** with **t** the normal turned by +90°.
    ///
    /// ```
    /// # use dem_contact::{ContactInput, ContactPair};
    /// # use dem_geom::{Overlap, glam::DVec2};
    /// # let o = Overlap { normal: DVec2::Y, ..Default::default() };
    /// # let c = ContactInput { overlap: &o, relative_velocity: DVec2::new(1.0, 2.0),
    /// #   effective_mass: 1.0, characteristic_length: 1.0, thickness: 1.0, dt: 1.0,
    /// #   pair: ContactPair::Particles(0, 1) };
    /// assert_eq!(c.tangential_velocity(), -1.0);
    /// ```
    #[inline]
    pub fn tangential_velocity(&self) -> f64 {
        self.relative_velocity.dot(self.overlap.tangent())
    }
}

/// The normal force of a contact. The force on the second body is `total·n`; a contact
/// never pulls, so `total ≥ 0`.
///
/// A law with a spring and a dashpot builds it with
/// [`spring_dashpot`](Self::spring_dashpot), which applies the no-tension clamp and books
/// the dissipation of the part of the dashpot actually applied.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NormalForce {
    /// The force applied, ≥ 0.
    pub total: f64,
    /// Stored elastic energy (0 for a law without a potential).
    pub energy: f64,
    /// Power dissipated by damping, ≥ 0 (from the viscous part actually applied).
    pub damping_power: f64,
}

impl NormalForce {
    /// A spring (force `elastic` ≥ 0, stored `energy`) in parallel with a dashpot (force
    /// `viscous`, e.g. `−M_eff·γ_n·v_n`) at normal velocity `normal_velocity` (`v_n`,
    /// positive when the bodies separate), clamped so that the contact never pulls:
    /// `total = max(0, elastic + viscous)`. The dissipated power is that of the viscous
    /// part actually applied, `−(total − elastic)·v_n`, so that a contact that lets go
    /// while separating fast books no more than the spring gave back.
    ///
    /// ```
    /// use dem_contact::NormalForce;
    /// // Approaching at 0.1 m/s: spring 50 N, dashpot 10 N.
    /// let f = NormalForce::spring_dashpot(50.0, 10.0, -0.1, 0.0);
    /// assert_eq!(f.total, 60.0);
    /// assert!((f.damping_power - 1.0).abs() < 1e-15);
    /// // Separating at 10 m/s: the dashpot would pull 100 N; only 50 N are applied.
    /// let f = NormalForce::spring_dashpot(50.0, -100.0, 10.0, 0.0);
    /// assert_eq!(f.total, 0.0);
    /// assert_eq!(f.damping_power, 500.0);
    /// ```
    #[inline]
    pub fn spring_dashpot(elastic: f64, viscous: f64, normal_velocity: f64, energy: f64) -> Self {
        let total = (elastic + viscous).max(0.0);
        let applied_viscous = total - elastic;
        Self {
            total,
            energy,
            damping_power: -applied_viscous * normal_velocity,
        }
    }
}

/// The tangential force of a contact: the force on the second body is `force·t`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TangentialForce {
    /// Signed force along **t**.
    pub force: f64,
    /// Stored elastic energy (the tangential spring of eq. 9).
    pub energy: f64,
    /// Power dissipated by friction, ≥ 0.
    pub friction_power: f64,
}

/// What a [`ContactLaw`] returns for one contact and step: the force and the energy
/// terms the ledger books.
///
/// The force on the second body is `normal·n + tangential·t`, applied at the contact point;
/// the first body receives the opposite.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactResponse {
    /// Normal force on the second body along **n**, ≥ 0.
    pub normal: f64,
    /// Tangential force on the second body along **t**.
    pub tangential: f64,
    /// Elastic energy stored in the contact (for the energy ledger).
    pub energy: f64,
    /// Power dissipated by viscous damping, ≥ 0.
    pub damping_power: f64,
    /// Power dissipated by friction, ≥ 0.
    pub friction_power: f64,
}

/// A law for the normal direction (Section 3.1).
///
/// ```
/// use dem_contact::{ContactInput, ContactPair, NormalForce, NormalLaw};
/// /// A linear spring on the overlap area: f = k·A₀·t (no potential kept track of).
/// struct AreaSpring { k: f64 }
/// impl NormalLaw for AreaSpring {
///     type State = ();
///     fn normal_force(&self, c: &ContactInput<'_>, _: &mut ()) -> NormalForce {
///         let f = self.k * c.overlap.area * c.thickness;
///         NormalForce { total: f, ..Default::default() }
///     }
/// }
/// # let o = dem_geom::Overlap { area: 2.0, ..Default::default() };
/// # let c = ContactInput { overlap: &o, relative_velocity: Default::default(), effective_mass: 1.0,
/// #   characteristic_length: 1.0, thickness: 1.0, dt: 1.0, pair: ContactPair::Particles(0, 1) };
/// assert_eq!(AreaSpring { k: 3.0 }.normal_force(&c, &mut ()).total, 6.0);
/// ```
pub trait NormalLaw: Send + Sync {
    /// Per-contact history (zero-sized for memoryless laws).
    type State: Default + Clone + Send + Sync + std::fmt::Debug;
    /// The normal force for this step; may update the history.
    fn normal_force(&self, c: &ContactInput<'_>, state: &mut Self::State) -> NormalForce;
    /// Checks the parameters (called when a simulation is built).
    fn validate(&self) -> Result<(), InvalidValue> {
        Ok(())
    }
    /// Whether the law derives from a potential and reports the elastic energy it stores
    /// in [`NormalForce::energy`] (default `true`). A law without one (eq. 5,
    /// [`TillemansHerrmann`](crate::TillemansHerrmann)) returns `false`: the energy
    /// balance of a scene cannot then tell energy created by an instability from energy
    /// its contacts stored unreported, and checks built on it are skipped.
    ///
    /// ```
    /// use dem_contact::{FengOwen, NormalLaw, TillemansHerrmann};
    /// assert!(FengOwen::new(1e10, 0.0).unwrap().has_potential());
    /// assert!(!TillemansHerrmann::new(1e9, 0.0).unwrap().has_potential());
    /// ```
    fn has_potential(&self) -> bool {
        true
    }
}

/// A law for the tangential direction (Section 3.2), given the normal force.
///
/// ```
/// use dem_contact::{ContactInput, ContactPair, TangentialForce, TangentialLaw};
/// /// Coulomb friction without regularisation: always slides.
/// struct Sliding { mu: f64 }
/// impl TangentialLaw for Sliding {
///     type State = ();
///     fn tangential_force(&self, c: &ContactInput<'_>, f_n: f64, _: &mut ()) -> TangentialForce {
///         let vt = c.tangential_velocity();
///         let f = -vt.signum() * self.mu * f_n;
///         TangentialForce { force: f, energy: 0.0, friction_power: -f * vt }
///     }
/// }
/// # let o = dem_geom::Overlap { normal: dem_geom::glam::DVec2::X, ..Default::default() };
/// # let c = ContactInput { overlap: &o, relative_velocity: dem_geom::glam::DVec2::Y,
/// #   effective_mass: 1.0, characteristic_length: 1.0, thickness: 1.0, dt: 1.0,
/// #   pair: ContactPair::Particles(0, 1) };
/// assert_eq!(Sliding { mu: 0.5 }.tangential_force(&c, 2.0, &mut ()).force, -1.0);
/// ```
pub trait TangentialLaw: Send + Sync {
    /// Per-contact history (e.g. the elastic tangential displacement of eq. 9).
    type State: Default + Clone + Send + Sync + std::fmt::Debug;
    /// The tangential force for this step given the normal force `normal` (≥ 0).
    fn tangential_force(
        &self,
        c: &ContactInput<'_>,
        normal: f64,
        state: &mut Self::State,
    ) -> TangentialForce;
    /// Checks the parameters (called when a simulation is built).
    fn validate(&self) -> Result<(), InvalidValue> {
        Ok(())
    }
}

/// The law the simulation calls for every contact. A [`NormalLaw`] and a [`TangentialLaw`]
/// compose into one with [`Composite`]; a law may also implement this trait directly.
///
/// The history lives while the bodies overlap: the simulation resets it to
/// `State::default()` when the contact opens.
pub trait ContactLaw: Send + Sync {
    /// Per-contact history, kept across steps and neighbour-list rebuilds.
    type State: Default + Clone + Send + Sync + std::fmt::Debug;
    /// The contact force for this step; may update the history.
    fn force(&self, c: &ContactInput<'_>, state: &mut Self::State) -> ContactResponse;
    /// Checks the parameters (called when a simulation is built).
    fn validate(&self) -> Result<(), InvalidValue> {
        Ok(())
    }
    /// Whether the law reports all the elastic energy it stores (see
    /// [`NormalLaw::has_potential`]; default `true`).
    ///
    /// ```
    /// use dem_contact::{Composite, ContactLaw, Frictionless, TillemansHerrmann};
    /// let law = Composite::new(TillemansHerrmann::new(1e9, 0.0).unwrap(), Frictionless);
    /// assert!(!law.has_potential());
    /// ```
    fn has_potential(&self) -> bool {
        true
    }
    /// The properties of a pair from its bodies' (`j` is `None` for a wall): by default
    /// eq. 6, [`PairProperties::between`] and [`PairProperties::against_wall`]. Override it
    /// for another mixing rule (e.g. a characteristic length of one's own).
    ///
    /// ```
    /// use dem_contact::{BodyProperties, Composite, ContactLaw, FengOwen, Frictionless};
    /// let law = Composite::new(FengOwen::new(1e10, 0.0).unwrap(), Frictionless);
    /// let a = BodyProperties { mass: 1.0, diameter: 0.01, thickness: 1.0 };
    /// assert_eq!(law.pair_properties(&a, Some(&a)).effective_mass, 0.5);
    /// assert_eq!(law.pair_properties(&a, None).effective_mass, 1.0);
    /// ```
    #[inline]
    fn pair_properties(&self, i: &BodyProperties, j: Option<&BodyProperties>) -> PairProperties {
        match j {
            Some(j) => PairProperties::between(i, j),
            None => PairProperties::against_wall(i),
        }
    }
}

/// A normal law and a tangential law composed into a [`ContactLaw`]; its history is the
/// pair of the two histories (zero-sized when both are).
///
/// ```
/// use dem_contact::{Composite, ContactLaw, FengOwen, CoulombSpring};
/// let law = Composite::new(FengOwen::new(1e6, 0.0).unwrap(), CoulombSpring::new(2.9e6, 0.29).unwrap());
/// assert!(law.validate().is_ok());
/// assert_eq!(std::mem::size_of::<<Composite<FengOwen, CoulombSpring> as ContactLaw>::State>(), 8);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Composite<N, T> {
    /// The law for the normal direction.
    pub normal: N,
    /// The law for the tangential direction.
    pub tangential: T,
}

impl<N, T> Composite<N, T> {
    /// Composes `normal` and `tangential`.
    ///
    /// ```
    /// use dem_contact::{Composite, Frictionless, TillemansHerrmann};
    /// let law = Composite::new(TillemansHerrmann::new(1e9, 1e5).unwrap(), Frictionless);
    /// assert_eq!(law.tangential, Frictionless);
    /// ```
    pub const fn new(normal: N, tangential: T) -> Self {
        Self { normal, tangential }
    }
}

impl<N: NormalLaw, T: TangentialLaw> ContactLaw for Composite<N, T> {
    type State = (N::State, T::State);

    #[inline]
    fn force(&self, c: &ContactInput<'_>, state: &mut Self::State) -> ContactResponse {
        let n = self.normal.normal_force(c, &mut state.0);
        let t = self.tangential.tangential_force(c, n.total, &mut state.1);
        ContactResponse {
            normal: n.total,
            tangential: t.force,
            energy: n.energy + t.energy,
            damping_power: n.damping_power,
            friction_power: t.friction_power,
        }
    }

    fn validate(&self) -> Result<(), InvalidValue> {
        self.normal.validate()?;
        self.tangential.validate()
    }

    fn has_potential(&self) -> bool {
        self.normal.has_potential()
    }
}
