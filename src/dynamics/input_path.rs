//! A C² path in the inputs: q(s) = (φ(s), ψ(s)) as a natural cubic spline through knots, on
//! one assembly branch, so that every s is a configuration of C by closed-form FK.
//!
//! Conventions: angles in radians, unwrapped (continuous along the path); s is any increasing
//! parameter (the planner uses arc length in ℝ⁶ of the path it smooths, so ṡ is a speed on
//! C). The spline interpolates every knot; its second derivative is continuous and zero at
//! both ends (natural end conditions).

use serde::Serialize;

/// Why a spline cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InputPathError {
    /// Fewer than two knots.
    #[error("an input path needs at least two knots, got {0}")]
    TooFewKnots(usize),
    /// Knots not strictly increasing in s, or not finite.
    #[error(
        "knot {index}: s = {s} does not increase strictly from the knot before (or is not finite)"
    )]
    BadKnot {
        /// Which knot.
        index: usize,
        /// Its s.
        s: f64,
    },
}

/// q, q′ = dq/ds and q″ = d²q/ds² at one s.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PathPoint {
    /// The parameter.
    pub s: f64,
    /// (φ, ψ), radians.
    pub q: [f64; 2],
    /// dq/ds.
    pub dq: [f64; 2],
    /// d²q/ds².
    pub ddq: [f64; 2],
}

/// The spline.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputPath {
    s: Vec<f64>,
    q: Vec<[f64; 2]>,
    /// Second derivatives at the knots.
    m: Vec<[f64; 2]>,
    /// Assembly branch (±1) every point of the path is on.
    pub branch: i8,
}

impl InputPath {
    /// The natural cubic spline through `(s[k], q[k])` on `branch`.
    pub fn natural(s: Vec<f64>, q: Vec<[f64; 2]>, branch: i8) -> Result<Self, InputPathError> {
        let n = s.len();
        if n < 2 || q.len() != n {
            return Err(InputPathError::TooFewKnots(n.min(q.len())));
        }
        for k in 0..n {
            let bad = !s[k].is_finite()
                || q[k].iter().any(|v| !v.is_finite())
                || (k > 0 && s[k] <= s[k - 1]);
            if bad {
                return Err(InputPathError::BadKnot { index: k, s: s[k] });
            }
        }
        // Tridiagonal system for the interior second derivatives (Thomas algorithm).
        let mut m = vec![[0.0; 2]; n];
        if n > 2 {
            let h: Vec<f64> = s.windows(2).map(|w| w[1] - w[0]).collect();
            let inner = n - 2;
            let mut diag = vec![0.0; inner];
            let mut upper = vec![0.0; inner];
            let mut rhs = vec![[0.0; 2]; inner];
            for i in 0..inner {
                let k = i + 1;
                diag[i] = 2.0 * (h[k - 1] + h[k]);
                upper[i] = h[k];
                for c in 0..2 {
                    rhs[i][c] =
                        6.0 * ((q[k + 1][c] - q[k][c]) / h[k] - (q[k][c] - q[k - 1][c]) / h[k - 1]);
                }
            }
            for i in 1..inner {
                let lower = h[i];
                let w = lower / diag[i - 1];
                diag[i] -= w * upper[i - 1];
                let before = rhs[i - 1];
                for (r, b) in rhs[i].iter_mut().zip(before) {
                    *r -= w * b;
                }
            }
            for i in (0..inner).rev() {
                for c in 0..2 {
                    let next = if i + 1 < inner { m[i + 2][c] } else { 0.0 };
                    m[i + 1][c] = (rhs[i][c] - upper[i] * next) / diag[i];
                }
            }
        }
        Ok(Self { s, q, m, branch })
    }

    /// The parameter at the first and last knot.
    pub fn range(&self) -> (f64, f64) {
        (self.s[0], self.s[self.s.len() - 1])
    }

    /// The knots' parameters.
    pub fn knots(&self) -> &[f64] {
        &self.s
    }

    /// The knots' inputs.
    pub fn knot_inputs(&self) -> &[[f64; 2]] {
        &self.q
    }

    /// q, q′, q″ at `s` (clamped to the range).
    pub fn at(&self, s: f64) -> PathPoint {
        let (lo, hi) = self.range();
        let s = s.clamp(lo, hi);
        let k = match self.s.partition_point(|&x| x <= s) {
            0 => 0,
            i => (i - 1).min(self.s.len() - 2),
        };
        let h = self.s[k + 1] - self.s[k];
        let a = (self.s[k + 1] - s) / h;
        let b = (s - self.s[k]) / h;
        let mut out = PathPoint {
            s,
            q: [0.0; 2],
            dq: [0.0; 2],
            ddq: [0.0; 2],
        };
        for c in 0..2 {
            let (y0, y1) = (self.q[k][c], self.q[k + 1][c]);
            let (m0, m1) = (self.m[k][c], self.m[k + 1][c]);
            out.q[c] =
                a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
            out.dq[c] = (y1 - y0) / h - (3.0 * a * a - 1.0) * h * m0 / 6.0
                + (3.0 * b * b - 1.0) * h * m1 / 6.0;
            out.ddq[c] = a * m0 + b * m1;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_reproduces_cubics_with_zero_end_curvature() {
        // A straight line is reproduced exactly (natural ends agree with it).
        let s: Vec<f64> = vec![0.0, 0.3, 0.5, 1.2, 2.0];
        let q: Vec<[f64; 2]> = s.iter().map(|&x| [1.0 + 2.0 * x, -x]).collect();
        let p = InputPath::natural(s.clone(), q, 1).unwrap();
        for k in 0..=40 {
            let x = 2.0 * k as f64 / 40.0;
            let pt = p.at(x);
            assert!((pt.q[0] - (1.0 + 2.0 * x)).abs() < 1e-13);
            assert!((pt.dq[0] - 2.0).abs() < 1e-12 && (pt.dq[1] + 1.0).abs() < 1e-12);
            assert!(pt.ddq[0].abs() < 1e-12);
        }
        // sin through many knots: value, slope and curvature near the independent ones
        let s: Vec<f64> = (0..=200).map(|k| k as f64 * 0.01).collect();
        let q: Vec<[f64; 2]> = s.iter().map(|&x| [x.sin(), x.cos()]).collect();
        let p = InputPath::natural(s, q, -1).unwrap();
        for x in [0.5, 1.0, 1.37] {
            let pt = p.at(x);
            assert!((pt.q[0] - x.sin()).abs() < 1e-8);
            assert!((pt.dq[0] - x.cos()).abs() < 1e-5);
            assert!((pt.ddq[0] + x.sin()).abs() < 1e-3);
        }
        // C²: second derivative continuous across a knot
        let (l, r) = (p.at(1.0 - 1e-9), p.at(1.0 + 1e-9));
        assert!((l.ddq[0] - r.ddq[0]).abs() < 1e-6);
        assert_eq!(p.at(0.0).ddq, [0.0, 0.0]);
    }

    #[test]
    fn bad_knots_are_refused() {
        assert_eq!(
            InputPath::natural(vec![0.0], vec![[0.0; 2]], 1),
            Err(InputPathError::TooFewKnots(1))
        );
        assert_eq!(
            InputPath::natural(vec![0.0, 1.0, 1.0], vec![[0.0; 2]; 3], 1),
            Err(InputPathError::BadKnot { index: 2, s: 1.0 })
        );
    }
}
