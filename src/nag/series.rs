//! Truncated power series over ℂ in one variable s (Taylor mode): the type the systems are
//! evaluated on for the tracker's Padé predictor ([`super::system::PolySystem`]'s
//! `evaluate_series_coeffs`, [`super::compiled`]'s expanded terms) and their products.

use super::C64;

/// Highest order of the truncated power series [`Series`].
pub const MAX_SERIES_ORDER: usize = 4;

/// A power series in s truncated after s^[`MAX_SERIES_ORDER`]: coefficient k at index k.
pub type Series = [C64; MAX_SERIES_ORDER + 1];

/// The series 0.
pub const SERIES_ZERO: Series = [C64::new(0.0, 0.0); MAX_SERIES_ORDER + 1];

/// a·b truncated after s^order (coefficients above `order` are left 0).
#[inline]
pub fn series_mul(a: &Series, b: &Series, order: usize) -> Series {
    let mut c = SERIES_ZERO;
    for i in 0..=order {
        let ai = a[i];
        for j in 0..=order - i {
            c[i + j] += ai * b[j];
        }
    }
    c
}

/// a·b truncated to N coefficients (unrolled for each N; `b` is read up to its N-th
/// coefficient, so a whole [`Series`] serves).
#[inline(always)]
pub(crate) fn series_mul_n<const N: usize>(a: &[C64; N], b: &[C64]) -> [C64; N] {
    let mut c = [C64::new(0.0, 0.0); N];
    for i in 0..N {
        for j in 0..N - i {
            c[i + j] += a[i] * b[j];
        }
    }
    c
}
