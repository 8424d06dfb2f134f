//! The 2-bottleneck equations of a variety F = 0 ⊂ ℝⁿ cut out by k polynomials: variables
//! z1, z2 ∈ ℝⁿ and multipliers λ, μ ∈ ℝᵏ with F(z1) = a, F(z2) = b, z1 − z2 − J_F(z1)ᵀλ = c,
//! z1 − z2 − J_F(z2)ᵀμ = e (the shifts a, b, c, e are the parameters; all zero is the real
//! target), the same system homogenised in a projective chart, and the swap σ that exchanges
//! the two ends. The search that solves them is [`super::wfs`]; the count of their generic
//! fibre is [`super::bottleneck_count`].

use crate::nag::{C64, PolySystem};
use crate::poly::Poly;

/// The swap σ(z1, z2, λ, μ) = (z2, z1, −μ, −λ) (n coordinates, k equations): it maps a
/// solution at parameters (a, b, c, e) to one at (b, a, −e, −c), so at symmetric parameters
/// (a = b, c = −e, the start and the real target) it permutes the solutions.
pub(crate) fn swap(x: &[C64], n: usize, k: usize) -> Vec<C64> {
    let (z1, rest) = x.split_at(n);
    let (z2, rest) = rest.split_at(n);
    let (lambda, mu) = rest.split_at(k);
    let mut y = z2.to_vec();
    y.extend_from_slice(z1);
    y.extend(mu.iter().map(|m| -m));
    y.extend(lambda.iter().map(|l| -l));
    y
}

/// The bottleneck system with its parameters: variables z1 (n), z2 (n), λ (k), μ (k);
/// parameters a (k), b (k), c (n), e (n).
pub(crate) fn bottleneck_system(f: &[Poly]) -> PolySystem {
    let (polys, nv, np) = bottleneck_polys(f);
    PolySystem::from_polys(&polys, nv, np)
}

/// The bottleneck system homogenised in its variables with a new last variable h (the
/// parameters stay coefficients), plus the chart `chart`·(x, h) = 1: nv + 1 equations in
/// nv + 1 variables, the same parameters. Paths that leave every bounded set as the
/// parameters reach the real target end with h → 0 and are classified at infinity, instead of
/// failing the endgame in affine coordinates (which cost a detour each).
pub(crate) fn projective_bottleneck_system(f: &[Poly], chart: &[C64]) -> PolySystem {
    let (polys, nv, np) = bottleneck_polys(f);
    let mut sys = PolySystem::new(nv + 1, np);
    for p in &polys {
        let d = p
            .terms()
            .map(|(e, _)| e[..nv].iter().sum::<u32>())
            .max()
            .unwrap_or(0);
        let terms: Vec<(C64, Vec<u32>)> = p
            .terms()
            .map(|(e, c)| {
                let mut e2 = e[..nv].to_vec();
                e2.push(d - e[..nv].iter().sum::<u32>());
                e2.extend_from_slice(&e[nv..]);
                (C64::new(c, 0.0), e2)
            })
            .collect();
        sys.push_terms(&terms);
    }
    sys.push_linear(chart, C64::new(-1.0, 0.0));
    sys
}

/// `x` (affine) in the chart of [`projective_bottleneck_system`].
pub(crate) fn to_chart(x: &[C64], chart: &[C64]) -> Vec<C64> {
    let mut y = x.to_vec();
    y.push(C64::new(1.0, 0.0));
    let s: C64 = chart.iter().zip(&y).map(|(a, v)| a * v).sum();
    y.iter().map(|v| v / s).collect()
}

/// The bottleneck polynomials in nv + np variables (variables first), nv and np.
// Index loops over the equations read best as index loops.
#[allow(clippy::needless_range_loop)]
pub(crate) fn bottleneck_polys(f: &[Poly]) -> (Vec<Poly>, usize, usize) {
    let n = f[0].n_vars();
    let k = f.len();
    let nv = 2 * n + 2 * k;
    let np = 2 * k + 2 * n;
    let tot = nv + np;
    let var = |i: usize| Poly::var(tot, i);
    let z1: Vec<usize> = (0..n).collect();
    let z2: Vec<usize> = (n..2 * n).collect();
    let f1: Vec<Poly> = f.iter().map(|p| p.embed(tot, &z1)).collect();
    let f2: Vec<Poly> = f.iter().map(|p| p.embed(tot, &z2)).collect();
    let mut polys = Vec::with_capacity(nv);
    for j in 0..k {
        polys.push(&f1[j] - &var(nv + j));
    }
    for j in 0..k {
        polys.push(&f2[j] - &var(nv + k + j));
    }
    for i in 0..n {
        let mut e = &var(i) - &var(n + i);
        for j in 0..k {
            e = &e - &(&var(2 * n + j) * &f1[j].derivative(i));
        }
        polys.push(&e - &var(nv + 2 * k + i));
    }
    for i in 0..n {
        let mut e = &var(i) - &var(n + i);
        for j in 0..k {
            e = &e - &(&var(2 * n + k + j) * &f2[j].derivative(n + i));
        }
        polys.push(&e - &var(nv + 2 * k + n + i));
    }
    (polys, nv, np)
}
