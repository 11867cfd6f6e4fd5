//! Small numerical helpers of the bond models.

/// Energy per time step as a power; zero for a time step that is not positive and finite
/// (a static evaluation), where only the bond's accumulated energy is meaningful.
#[inline]
pub(crate) fn power(energy: f64, dt: f64) -> f64 {
    if dt.is_finite() && dt > 0.0 {
        energy / dt
    } else {
        0.0
    }
}
