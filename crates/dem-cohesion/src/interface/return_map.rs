//! The two-surface Mohr–Coulomb return map of one integration point, with linear
//! softening (paper Section 4.3).

use serde::{Deserialize, Serialize};

use super::InterfaceSpec;

/// Derived constants of one interface.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Constants {
    pub(super) kn: f64,
    pub(super) kt: f64,
    pub(super) sn: f64,
    pub(super) st: f64,
    /// ū_n = 2 G_f,n/σ_n^max, ū_t = 2 G_f,t/σ_t^max.
    un: f64,
    ut: f64,
    tan_phi: f64,
    tan_gamma: f64,
    tan_psi: f64,
    pub(super) brittle: bool,
}

impl Constants {
    pub(super) fn new(s: &InterfaceSpec) -> Self {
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
    pub(super) fn return_map(&self, old: &PointState, u: [f64; 2]) -> (PointState, f64) {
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
pub(super) struct PointState {
    /// u_n^p, u_t^p.
    pub(super) plastic: [f64; 2],
    /// κ ∈ [0, 1].
    pub(super) softening: f64,
    /// σ_n, σ_t after the last step.
    pub(super) stress: [f64; 2],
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
}
