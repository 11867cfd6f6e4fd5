//! The Gauss–Lobatto points along an interface.

/// The largest number of integration points of an interface.
///
/// ```
/// use dem_cohesion::{InterfaceParameters, MAX_INTERFACE_POINTS, SofteningInterface};
/// let m = SofteningInterface::new(InterfaceParameters::concrete_matrix());
/// assert!(m.with_points(MAX_INTERFACE_POINTS).is_ok());
/// assert!(m.with_points(MAX_INTERFACE_POINTS + 1).is_err());
/// ```
pub const MAX_INTERFACE_POINTS: usize = 8;

/// Gauss–Lobatto nodes (increasing) and weights on [−1, 1] for `n` = 3..=8 points (other
/// `n` are clamped): the ends ±1 and the roots of P′ₙ₋₁, weights 2/(n(n−1)Pₙ₋₁(x)²).
pub(super) fn lobatto(n: usize) -> ([f64; MAX_INTERFACE_POINTS], [f64; MAX_INTERFACE_POINTS]) {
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

#[cfg(test)]
mod tests {
    use super::*;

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
