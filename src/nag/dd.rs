//! Double-double numbers: a value as the unevaluated sum hi + lo of two f64 with
//! |lo| ≤ ½ ulp(hi), about 32 significant digits (unit roundoff 2⁻¹⁰⁶ ≈ 1.2e-32), from
//! error-free transformations (Knuth's two-sum, the fused multiply-add's exact product
//! error), after Hida, Li and Bailey's QD library ("Library for double-double and quad-double
//! arithmetic", 2001; the "sloppy" addition is not used). [`Cdd`] is the complex type on top.
//!
//! For the few paths double precision cannot follow ([`super::precise`]): nothing in the hot
//! loops uses these.

use std::ops::{Add, Div, Mul, Neg, Sub};

use super::C64;

/// A double-double real: hi + lo.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dd {
    /// The leading part (the value rounded to f64).
    pub hi: f64,
    /// The trailing part.
    pub lo: f64,
}

/// s + e = a + b exactly, s = fl(a + b).
#[inline]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// s + e = a + b exactly for |a| ≥ |b|.
#[inline]
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// p + e = a·b exactly (the fused multiply-add's residual).
#[inline]
fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl Dd {
    /// Zero.
    pub const ZERO: Dd = Dd { hi: 0.0, lo: 0.0 };
    /// One.
    pub const ONE: Dd = Dd { hi: 1.0, lo: 0.0 };

    /// An f64, exactly.
    pub fn from_f64(v: f64) -> Self {
        Self { hi: v, lo: 0.0 }
    }

    /// The value rounded to f64.
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }

    /// |self|.
    pub fn abs(self) -> Self {
        if self.hi < 0.0 { -self } else { self }
    }

    /// √self (one Newton step on the f64 root: double-double accurate); 0 for self ≤ 0.
    pub fn sqrt(self) -> Self {
        if self.hi <= 0.0 {
            return Self::ZERO;
        }
        let x = self.hi.sqrt();
        let x_dd = Dd::from_f64(x);
        let (sq, sq_err) = two_prod(x, x);
        let r = (self - Dd { hi: sq, lo: sq_err }).to_f64();
        x_dd + Dd::from_f64(r / (2.0 * x))
    }

    /// Whether both parts are finite.
    pub fn is_finite(self) -> bool {
        self.hi.is_finite() && self.lo.is_finite()
    }
}

impl Add for Dd {
    type Output = Dd;
    #[inline]
    fn add(self, b: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }
}

impl Neg for Dd {
    type Output = Dd;
    #[inline]
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Dd;
    #[inline]
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl Mul for Dd {
    type Output = Dd;
    #[inline]
    fn mul(self, b: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, b.hi);
        let e = e + (self.hi * b.lo + self.lo * b.hi);
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }
}

impl Div for Dd {
    type Output = Dd;
    /// Long division in three f64 quotient digits.
    fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self - b * Dd::from_f64(q1);
        let q2 = r.hi / b.hi;
        let r = r - b * Dd::from_f64(q2);
        let q3 = r.hi / b.hi;
        let (hi, lo) = quick_two_sum(q1, q2);
        Dd { hi, lo } + Dd::from_f64(q3)
    }
}

/// A double-double complex number.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cdd {
    /// Real part.
    pub re: Dd,
    /// Imaginary part.
    pub im: Dd,
}

impl Cdd {
    /// Zero.
    pub const ZERO: Cdd = Cdd {
        re: Dd::ZERO,
        im: Dd::ZERO,
    };
    /// One.
    pub const ONE: Cdd = Cdd {
        re: Dd::ONE,
        im: Dd::ZERO,
    };

    /// A double-precision complex number, exactly.
    pub fn from_c64(z: C64) -> Self {
        Self {
            re: Dd::from_f64(z.re),
            im: Dd::from_f64(z.im),
        }
    }

    /// A real double-double.
    pub fn from_dd(re: Dd) -> Self {
        Self { re, im: Dd::ZERO }
    }

    /// Rounded to double precision.
    pub fn to_c64(self) -> C64 {
        C64::new(self.re.to_f64(), self.im.to_f64())
    }

    /// |z|².
    pub fn norm_sqr(self) -> Dd {
        self.re * self.re + self.im * self.im
    }

    /// |z| in double precision (for norms and step control).
    pub fn norm(self) -> f64 {
        let (re, im) = (self.re.to_f64(), self.im.to_f64());
        (re * re + im * im).sqrt()
    }

    /// |re| + |im| in double precision (pivoting).
    pub fn l1_norm(self) -> f64 {
        self.re.hi.abs() + self.im.hi.abs()
    }

    /// The conjugate.
    pub fn conj(self) -> Self {
        Self {
            re: self.re,
            im: -self.im,
        }
    }

    /// z·v for a real double-double v.
    pub fn scale(self, v: Dd) -> Self {
        Self {
            re: self.re * v,
            im: self.im * v,
        }
    }

    /// Whether both parts are finite.
    pub fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}

impl Add for Cdd {
    type Output = Cdd;
    #[inline]
    fn add(self, b: Cdd) -> Cdd {
        Cdd {
            re: self.re + b.re,
            im: self.im + b.im,
        }
    }
}

impl Sub for Cdd {
    type Output = Cdd;
    #[inline]
    fn sub(self, b: Cdd) -> Cdd {
        Cdd {
            re: self.re - b.re,
            im: self.im - b.im,
        }
    }
}

impl Neg for Cdd {
    type Output = Cdd;
    #[inline]
    fn neg(self) -> Cdd {
        Cdd {
            re: -self.re,
            im: -self.im,
        }
    }
}

impl Mul for Cdd {
    type Output = Cdd;
    #[inline]
    fn mul(self, b: Cdd) -> Cdd {
        Cdd {
            re: self.re * b.re - self.im * b.im,
            im: self.re * b.im + self.im * b.re,
        }
    }
}

impl Div for Cdd {
    type Output = Cdd;
    fn div(self, b: Cdd) -> Cdd {
        let d = b.norm_sqr();
        let n = self * b.conj();
        Cdd {
            re: n.re / d,
            im: n.im / d,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dd(v: f64) -> Dd {
        Dd::from_f64(v)
    }

    /// 1/3 · 3 = 1 and (1 + 2⁻⁴⁰)² − 1 − 2⁻³⁹ = 2⁻⁸⁰ to double-double accuracy: digits that
    /// f64 loses entirely.
    #[test]
    fn arithmetic_keeps_about_32_digits() {
        let third = Dd::ONE / dd(3.0);
        let back = third * dd(3.0) - Dd::ONE;
        assert!(back.to_f64().abs() < 1e-31, "{back:?}");
        let tiny = 2f64.powi(-40);
        let a = Dd::ONE + dd(tiny);
        let r = a * a - Dd::ONE - dd(2.0 * tiny);
        assert_eq!(r.to_f64(), tiny * tiny);
        // In f64 the same is 0.
        assert_eq!((1.0 + tiny) * (1.0 + tiny) - 1.0 - 2.0 * tiny, 0.0);
        let two = dd(2.0).sqrt();
        let err = two * two - dd(2.0);
        assert!(err.to_f64().abs() < 1e-31, "{err:?}");
    }

    /// Complex products and quotients agree with f64's where f64 is exact, and z/z = 1 to
    /// double-double accuracy.
    #[test]
    fn complex_arithmetic() {
        let a = Cdd::from_c64(C64::new(1.5, -2.0));
        let b = Cdd::from_c64(C64::new(-0.25, 4.0));
        assert_eq!((a * b).to_c64(), C64::new(1.5, -2.0) * C64::new(-0.25, 4.0));
        let z = Cdd::from_c64(C64::new(0.3, 0.7)) / Cdd::from_c64(C64::new(1.1, -0.9));
        let w = Cdd::from_c64(C64::new(1.1, -0.9));
        let back = z * w - Cdd::from_c64(C64::new(0.3, 0.7));
        assert!(back.norm() < 1e-31, "{back:?}");
        assert_eq!((a.conj() * a).im.to_f64(), 0.0);
    }
}
