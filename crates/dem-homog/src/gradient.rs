//! The deformation gradients F, G and K of the gradient continuum (eq. 26), fitted by
//! least squares over an RVE's particles.

use glam::{DMat2, DVec2};
use serde::{Deserialize, Serialize};

use crate::RveIssue;

/// How far the Taylor expansion of eq. 26 is fitted.
///
/// | order | fitted | unknowns per component | exact for | particles needed |
/// |---|---|---|---|---|
/// | [`Linear`](Self::Linear) | F | 2 | affine fields (G = K = 0) | 3 |
/// | [`Quadratic`](Self::Quadratic) | F, G | 2 + 3 | quadratic fields (K = 0) | 6 |
/// | [`Cubic`](Self::Cubic) | F, G, K | 2 + 3 + 4 | cubic fields | 10 |
///
/// "Particles needed" counts the base particle, whose offset is zero and adds no equation:
/// the others' reference offsets must determine the monomials (not all on a line through
/// the base particle for F; not all on one conic through it for G; ...).
///
/// ```
/// use dem_homog::FitOrder;
/// assert_eq!(FitOrder::Quadratic.unknowns(), 5);
/// assert_eq!(FitOrder::Cubic.min_particles(), 10);
/// assert_eq!(FitOrder::default(), FitOrder::Linear);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FitOrder {
    /// No fit.
    Off,
    /// F alone.
    #[default]
    Linear,
    /// F and G.
    Quadratic,
    /// F, G and K.
    Cubic,
}

impl FitOrder {
    /// The number of unknowns per component of the position (0 for [`Off`](Self::Off)).
    ///
    /// ```
    /// use dem_homog::FitOrder;
    /// assert_eq!(FitOrder::Linear.unknowns(), 2);
    /// assert_eq!(FitOrder::Cubic.unknowns(), 9);
    /// ```
    pub fn unknowns(self) -> usize {
        match self {
            Self::Off => 0,
            Self::Linear => 2,
            Self::Quadratic => 5,
            Self::Cubic => 9,
        }
    }

    /// The smallest number of particles in an RVE (base particle included) for the fit.
    ///
    /// ```
    /// use dem_homog::FitOrder;
    /// assert_eq!(FitOrder::Linear.min_particles(), 3);
    /// assert_eq!(FitOrder::Quadratic.min_particles(), 6);
    /// ```
    pub fn min_particles(self) -> usize {
        self.unknowns() + 1
    }
}

/// The fitted deformation gradients of one RVE (eq. 26):
///
/// **x**ᴺ − **x**ᴹ ≈ **F**·Δ**x**₀ + **G** : Δ**x**₀ ⊗ Δ**x**₀ + **K** : Δ**x**₀ ⊗ Δ**x**₀ ⊗ Δ**x**₀,
///
/// with Δ**x**₀ = **X**ᴺ − **X**ᴹ the reference offset of particle N from the base particle
/// M, **x** the current centres. In index form
/// `Δx_a = F_ab Δ_b + G_abc Δ_b Δ_c + K_abcd Δ_b Δ_c Δ_d`, so G = ½ ∂²**x**/∂**X**² and
/// K = ⅙ ∂³**x**/∂**X**³ (the factorials of eq. 26 are inside the tensors). Only the parts
/// symmetric in the lower indices are determined; they are what is stored:
///
/// * `g[a]` is the symmetric matrix (G_abc)_bc;
/// * `k[a]` = [K_axxx, K_axxy, K_axyy, K_ayyy].
///
/// The fit is an unweighted least-squares fit over every particle of the RVE but the base
/// particle (which sits at Δ**x**₀ = 0 and is matched exactly: the expansion is about
/// its current centre **x**ᴹ, as in eq. 26). Orders not fitted are zero.
///
/// ```
/// use dem_homog::{FitOrder, GradientFit};
/// use dem_homog::glam::{DMat2, DVec2};
/// let fit = GradientFit { order: FitOrder::Linear, f: DMat2::from_diagonal(DVec2::new(1.1, 0.9)),
///                         g: [DMat2::ZERO; 2], k: [[0.0; 4]; 2], residual_rms: 0.0,
///                         residual_max: 0.0, points: 12 };
/// assert_eq!(fit.offset(DVec2::new(1.0, 1.0)), DVec2::new(1.1, 0.9));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GradientFit {
    /// The order fitted.
    pub order: FitOrder,
    /// The deformation gradient **F** (F_ab = `f.col(b)[a]`).
    pub f: DMat2,
    /// The second deformation gradient **G**: `g[a]` holds (G_abc)_bc, symmetric.
    pub g: [DMat2; 2],
    /// The third deformation gradient **K**: `k[a]` = [K_axxx, K_axxy, K_axyy, K_ayyy].
    pub k: [[f64; 4]; 2],
    /// Root mean square of the residual vectors **w̃** of eq. 26 over the fitted particles.
    pub residual_rms: f64,
    /// The largest residual |**w̃**|.
    pub residual_max: f64,
    /// Number of particles fitted (the RVE's particles but the base particle).
    pub points: usize,
}

impl GradientFit {
    /// The fitted offset **F**·Δ + **G**:Δ⊗Δ + **K**:Δ⊗Δ⊗Δ of a particle whose reference
    /// offset from the base particle is `d`.
    ///
    /// ```
    /// use dem_homog::{FitOrder, GradientFit};
    /// use dem_homog::glam::{DMat2, DVec2};
    /// // x = X + 0.1·X_x² ê_y: F = I, G_yxx = 0.1.
    /// let g = [DMat2::ZERO, DMat2::from_cols(DVec2::new(0.1, 0.0), DVec2::ZERO)];
    /// let fit = GradientFit { order: FitOrder::Quadratic, f: DMat2::IDENTITY, g,
    ///                         k: [[0.0; 4]; 2], residual_rms: 0.0, residual_max: 0.0, points: 9 };
    /// assert!((fit.offset(DVec2::new(2.0, 0.0)) - DVec2::new(2.0, 0.4)).length() < 1e-15);
    /// ```
    pub fn offset(&self, d: DVec2) -> DVec2 {
        let (x, y) = (d.x, d.y);
        let cubic = |k: &[f64; 4]| {
            k[0] * x * x * x + 3.0 * k[1] * x * x * y + 3.0 * k[2] * x * y * y + k[3] * y * y * y
        };
        self.f * d
            + DVec2::new(d.dot(self.g[0] * d), d.dot(self.g[1] * d))
            + DVec2::new(cubic(&self.k[0]), cubic(&self.k[1]))
    }
}

/// The monomials of a scaled offset ξ, in the order of the unknowns.
fn monomials(xi: DVec2, p: usize, out: &mut [f64; 9]) {
    let (x, y) = (xi.x, xi.y);
    let all = [
        x,
        y,
        x * x,
        x * y,
        y * y,
        x * x * x,
        x * x * y,
        x * y * y,
        y * y * y,
    ];
    out[..p].copy_from_slice(&all[..p]);
}

/// Least-squares fit of eq. 26 to `pairs` = (reference offset Δx₀, current offset Δx) of
/// the RVE's particles other than the base particle. `scale` (the RVE radius) scales the
/// offsets to order one for conditioning. `members` counts the base particle too.
pub(crate) fn fit(
    order: FitOrder,
    pairs: &[(DVec2, DVec2)],
    scale: f64,
    scratch: &mut Vec<f64>,
) -> Result<GradientFit, RveIssue> {
    let p = order.unknowns();
    let m = pairs.len();
    if m < p {
        return Err(RveIssue::TooFewMembers {
            order,
            needed: order.min_particles(),
            found: m + 1,
        });
    }
    // Householder QR of the m × p design matrix A (column-major in `scratch`), applied to
    // the two right-hand sides B (m × 2) stored after it.
    let inv = 1.0 / scale;
    design_matrix(pairs, p, inv, scratch);
    let diag = householder(scratch, m, p).ok_or(RveIssue::RankDeficient { order })?;
    let coef = back_substitution(scratch, m, p, &diag);
    // Residuals, in the scaled variables, then back to lengths.
    let mut sum2 = 0.0;
    let mut max2: f64 = 0.0;
    let mut row = [0.0; 9];
    for &(d0, d) in pairs {
        monomials(d0 * inv, p, &mut row);
        let model = DVec2::new(
            (0..p).map(|c| coef[0][c] * row[c]).sum(),
            (0..p).map(|c| coef[1][c] * row[c]).sum(),
        );
        let w2 = (d * inv - model).length_squared();
        sum2 += w2;
        max2 = max2.max(w2);
    }
    let (f, g, k) = unscaled_gradients(&coef, p, inv, scale);
    Ok(GradientFit {
        order,
        f,
        g,
        k,
        residual_rms: (sum2 / m as f64).sqrt() * scale,
        residual_max: max2.sqrt() * scale,
        points: m,
    })
}

/// Writes the m × p design matrix of the monomials of the scaled reference offsets and,
/// after it, the two columns of the scaled current offsets, column-major into `a`.
fn design_matrix(pairs: &[(DVec2, DVec2)], p: usize, inv: f64, a: &mut Vec<f64>) {
    let m = pairs.len();
    a.clear();
    a.resize(m * (p + 2), 0.0);
    let mut row = [0.0; 9];
    for (r, &(d0, d)) in pairs.iter().enumerate() {
        monomials(d0 * inv, p, &mut row);
        for (c, v) in row[..p].iter().enumerate() {
            a[c * m + r] = *v;
        }
        // The right-hand side is scaled too, so that all numbers are of order one.
        a[p * m + r] = d.x * inv;
        a[(p + 1) * m + r] = d.y * inv;
    }
}

/// Householder QR in place of the first `p` of the `p + 2` columns of the m-row,
/// column-major `a`, the reflections applied to the last two: R above the diagonal, Qᵀb
/// in the last columns. Returns R's diagonal, or `None` if a column is (relative to the
/// largest) zero, so the monomials are not determined.
fn householder(a: &mut [f64], m: usize, p: usize) -> Option<[f64; 9]> {
    let cols = p + 2;
    let col_norm_max = (0..p)
        .map(|c| a[c * m..(c + 1) * m].iter().map(|v| v * v).sum::<f64>())
        .fold(0.0, f64::max)
        .sqrt();
    let mut diag = [0.0; 9];
    for k in 0..p {
        let col = &a[k * m..(k + 1) * m];
        let norm = col[k..].iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm <= 1e-10 * col_norm_max {
            return None;
        }
        let alpha = if col[k] > 0.0 { -norm } else { norm };
        // v = x − α e₁ (rows k..m), kept in place of the column.
        a[k * m + k] -= alpha;
        let vnorm2: f64 = a[k * m + k..(k + 1) * m].iter().map(|v| v * v).sum();
        diag[k] = alpha;
        if vnorm2 == 0.0 {
            continue;
        }
        for c in k + 1..cols {
            let dot: f64 = (k..m).map(|r| a[k * m + r] * a[c * m + r]).sum();
            let s = 2.0 * dot / vnorm2;
            for r in k..m {
                a[c * m + r] -= s * a[k * m + r];
            }
        }
    }
    Some(diag)
}

/// Back substitution R c = Qᵀ b for both components, from the factorized `a` of
/// [`householder`] and its diagonal.
fn back_substitution(a: &[f64], m: usize, p: usize, diag: &[f64; 9]) -> [[f64; 9]; 2] {
    let mut coef = [[0.0; 9]; 2];
    for (comp, coef) in coef.iter_mut().enumerate() {
        let b = (p + comp) * m;
        for k in (0..p).rev() {
            let mut s = a[b + k];
            for (c, cc) in coef.iter().enumerate().take(p).skip(k + 1) {
                s -= a[c * m + k] * cc;
            }
            coef[k] = s / diag[k];
        }
    }
    coef
}

/// F, G and K from the coefficients of the scaled fit (zero for orders not fitted).
fn unscaled_gradients(
    coef: &[[f64; 9]; 2],
    p: usize,
    inv: f64,
    scale: f64,
) -> (DMat2, [DMat2; 2], [[f64; 4]; 2]) {
    let (s1, s2, s3) = (inv, inv * inv, inv * inv * inv);
    let f = DMat2::from_cols(
        DVec2::new(coef[0][0], coef[1][0]) * (s1 * scale),
        DVec2::new(coef[0][1], coef[1][1]) * (s1 * scale),
    );
    let mut g = [DMat2::ZERO; 2];
    let mut k = [[0.0; 4]; 2];
    for a in 0..2 {
        let c = &coef[a];
        if p >= 5 {
            let (gxx, gxy, gyy) = (
                c[2] * s2 * scale,
                0.5 * c[3] * s2 * scale,
                c[4] * s2 * scale,
            );
            g[a] = DMat2::from_cols(DVec2::new(gxx, gxy), DVec2::new(gxy, gyy));
        }
        if p >= 9 {
            let t = s3 * scale;
            k[a] = [c[5] * t, c[6] * t / 3.0, c[7] * t / 3.0, c[8] * t];
        }
    }
    (f, g, k)
}
