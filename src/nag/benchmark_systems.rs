//! Standard benchmark systems with known root counts, for tests and benchmarks.
//!
//! - katsura-n: n + 1 unknowns, 2^n isolated solutions, all of the Bézout number.
//! - cyclic-n: the cyclic n-roots problem; cyclic-5 has 70 and cyclic-6 156 isolated solutions
//!   (Bézout 120 and 720), cyclic-7 has 924 (Bézout 5040).
//! - dense random: every monomial up to each degree with random coefficients; Π dᵢ solutions.

use crate::poly::Poly;

use super::rng::Rng;

/// katsura-n (n + 1 variables x_0..x_n).
pub fn katsura(n: usize) -> Vec<Poly> {
    let nv = n + 1;
    let x = |k: isize| -> Poly {
        let k = k.unsigned_abs();
        if k <= n {
            Poly::var(nv, k)
        } else {
            Poly::zero(nv)
        }
    };
    let mut eqs = Vec::with_capacity(nv);
    let mut lin = Poly::constant(nv, -1.0);
    for i in -(n as isize)..=(n as isize) {
        lin = &lin + &x(i);
    }
    eqs.push(lin);
    for m in 0..n as isize {
        let mut e = -&x(m);
        for i in -(n as isize)..=(n as isize) {
            e = &e + &(&x(i) * &x(m - i));
        }
        eqs.push(e);
    }
    eqs
}

/// cyclic-n.
pub fn cyclic(n: usize) -> Vec<Poly> {
    let z: Vec<Poly> = (0..n).map(|i| Poly::var(n, i)).collect();
    let mut eqs = Vec::with_capacity(n);
    for k in 1..n {
        let mut e = Poly::zero(n);
        for i in 0..n {
            let mut m = Poly::constant(n, 1.0);
            for j in 0..k {
                m = &m * &z[(i + j) % n];
            }
            e = &e + &m;
        }
        eqs.push(e);
    }
    let prod = z.iter().fold(Poly::constant(n, 1.0), |acc, v| &acc * v);
    eqs.push(&prod - &Poly::constant(n, 1.0));
    eqs
}

/// A dense system: equation i has every monomial of degree ≤ degrees[i] with a standard normal
/// coefficient.
pub fn dense_random(degrees: &[u32], rng: &mut Rng) -> Vec<Poly> {
    let n = degrees.len();
    degrees
        .iter()
        .map(|&d| {
            let mut p = Poly::zero(n);
            for e in monomials_up_to(n, d) {
                p.add_term(e, rng.normal());
            }
            p
        })
        .collect()
}

/// All exponent vectors in n variables of total degree ≤ d.
fn monomials_up_to(n: usize, d: u32) -> Vec<Vec<u32>> {
    fn rec(n: usize, d: u32, prefix: &mut Vec<u32>, out: &mut Vec<Vec<u32>>) {
        if prefix.len() == n {
            out.push(prefix.clone());
            return;
        }
        for k in 0..=d {
            prefix.push(k);
            rec(n, d - k, prefix, out);
            prefix.pop();
        }
    }
    let mut out = Vec::new();
    rec(n, d, &mut Vec::new(), &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes() {
        let k = katsura(3);
        assert_eq!(k.len(), 4);
        assert_eq!(k[0].degree(), 1);
        assert!(k[1..].iter().all(|p| p.degree() == 2));
        let c = cyclic(5);
        let degs: Vec<u32> = c.iter().map(Poly::degree).collect();
        assert_eq!(degs, [1, 2, 3, 4, 5]);
        assert_eq!(monomials_up_to(2, 2).len(), 6);
    }
}
