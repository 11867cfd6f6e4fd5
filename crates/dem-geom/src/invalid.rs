//! The one error of a number out of its range, shared by every crate of the workspace.
//!
//! Every checked parameter of the workspace — a law's stiffness, a bond's strength, a
//! lattice's spacing, the time step — is refused with an [`InvalidValue`] that names its
//! owner (the law, model or builder it belongs to), the parameter, the value given and what
//! it must satisfy. The crates' own error enums wrap it (`#[from]`), so that a scene file
//! can be mended from the message alone, whichever layer refused it.
//!
//! It lives in `dem-geom`, the bottom of the dependency graph, so that every crate can use
//! it without depending on another model crate.

use glam::DVec2;

/// A number out of its range: its owner, its name, the value given and what it must
/// satisfy.
///
/// ```
/// use dem_geom::InvalidValue;
/// let err = InvalidValue::positive("FengOwen", "stiffness", -1.0).unwrap_err();
/// assert_eq!((err.owner, err.name, err.value), ("FengOwen", "stiffness", -1.0));
/// assert_eq!(err.to_string(), "FengOwen: `stiffness` = -1 is invalid: must be positive and finite");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("{owner}: `{name}` = {value} is invalid: {reason}")]
pub struct InvalidValue {
    /// What the parameter belongs to: a law, a model, a generator or the simulation.
    pub owner: &'static str,
    /// The parameter's name.
    pub name: &'static str,
    /// The value given (for a vector, its offending component).
    pub value: f64,
    /// What the value must satisfy.
    pub reason: &'static str,
}

impl InvalidValue {
    /// The reason given by [`positive`](Self::positive).
    pub const POSITIVE: &'static str = "must be positive and finite";
    /// The reason given by [`non_negative`](Self::non_negative).
    pub const NON_NEGATIVE: &'static str = "must be non-negative and finite";
    /// The reason given by [`finite`](Self::finite).
    pub const FINITE: &'static str = "must be finite";

    /// The error itself.
    ///
    /// ```
    /// # use dem_geom::InvalidValue;
    /// let e = InvalidValue::new("Lattice", "seed", 3.0, "no such seed");
    /// assert_eq!(e.reason, "no such seed");
    /// ```
    pub const fn new(
        owner: &'static str,
        name: &'static str,
        value: f64,
        reason: &'static str,
    ) -> Self {
        Self {
            owner,
            name,
            value,
            reason,
        }
    }

    /// `value` when `ok` holds and `value` is finite (NaN never passes), else the error
    /// with `reason`.
    ///
    /// ```
    /// # use dem_geom::InvalidValue;
    /// let ratio = |v: f64| InvalidValue::require("Beam", "ratio", v, v > 1.0, "must exceed 1");
    /// assert_eq!(ratio(2.0), Ok(2.0));
    /// assert!(ratio(0.5).is_err() && ratio(f64::INFINITY).is_err());
    /// ```
    pub fn require(
        owner: &'static str,
        name: &'static str,
        value: f64,
        ok: bool,
        reason: &'static str,
    ) -> Result<f64, Self> {
        if ok && value.is_finite() {
            Ok(value)
        } else {
            Err(Self::new(owner, name, value, reason))
        }
    }

    /// `value` if it is finite and > 0.
    ///
    /// ```
    /// # use dem_geom::InvalidValue;
    /// assert_eq!(InvalidValue::positive("Law", "k", 1.0), Ok(1.0));
    /// assert!(InvalidValue::positive("Law", "k", 0.0).is_err());
    /// assert!(InvalidValue::positive("Law", "k", f64::NAN).is_err());
    /// ```
    pub fn positive(owner: &'static str, name: &'static str, value: f64) -> Result<f64, Self> {
        Self::require(owner, name, value, value > 0.0, Self::POSITIVE)
    }

    /// `value` if it is finite and ≥ 0.
    ///
    /// ```
    /// # use dem_geom::InvalidValue;
    /// assert_eq!(InvalidValue::non_negative("Law", "mu", 0.0), Ok(0.0));
    /// assert!(InvalidValue::non_negative("Law", "mu", -0.1).is_err());
    /// ```
    pub fn non_negative(owner: &'static str, name: &'static str, value: f64) -> Result<f64, Self> {
        Self::require(owner, name, value, value >= 0.0, Self::NON_NEGATIVE)
    }

    /// `value` if it is finite.
    ///
    /// ```
    /// # use dem_geom::InvalidValue;
    /// assert_eq!(InvalidValue::finite("Pose", "angle", -2.0), Ok(-2.0));
    /// assert!(InvalidValue::finite("Pose", "angle", f64::INFINITY).is_err());
    /// ```
    pub fn finite(owner: &'static str, name: &'static str, value: f64) -> Result<f64, Self> {
        Self::require(owner, name, value, true, Self::FINITE)
    }

    /// `v` if both its components are finite; the error carries the first component that
    /// is not.
    ///
    /// ```
    /// # use dem_geom::{InvalidValue, glam::DVec2};
    /// assert!(InvalidValue::finite_vector("Simulation", "gravity", DVec2::Y).is_ok());
    /// let e = InvalidValue::finite_vector("Simulation", "gravity", DVec2::new(0.0, f64::NAN))
    ///     .unwrap_err();
    /// assert!(e.value.is_nan());
    /// ```
    pub fn finite_vector(owner: &'static str, name: &'static str, v: DVec2) -> Result<DVec2, Self> {
        let bad = if v.x.is_finite() { v.y } else { v.x };
        if v.is_finite() {
            Ok(v)
        } else {
            Err(Self::new(owner, name, bad, Self::FINITE))
        }
    }
}
