//! The distance problems' equations: the Lagrange systems of an end point and of a line
//! with their parameters, their variable groups, the 2-homogeneous projective chart the
//! generic solves (and the fallbacks) track in, and the paper's Fritz John system for the
//! segment (for its Bézout count). [`super::DistanceSolver`] builds on these.

use crate::poly::Poly;

use super::super::C64;
use super::super::multihom::multidegrees;
use super::super::rng::Rng;
use super::super::solve::Coordinates;
use super::super::system::PolySystem;
use super::DistanceKind;

fn embed_all(eqs: &[Poly], total: usize, n: usize) -> Vec<Poly> {
    let map: Vec<usize> = (0..n).collect();
    eqs.iter().map(|f| f.embed(total, &map)).collect()
}

/// The distance system as polynomials in its variables followed by its parameters.
pub(super) fn distance_polys_with_params(
    eqs: &[Poly],
    kind: DistanceKind,
) -> (Vec<Poly>, usize, usize) {
    let n = eqs[0].n_vars();
    let k = eqs.len();
    let (n_vars, n_params) = match kind {
        DistanceKind::Endpoint => (n + k, n),
        DistanceKind::Line => (n + k + 1, 2 * n),
    };
    let total = n_vars + n_params;
    let var = |i: usize| Poly::var(total, i);
    let w = |i: usize| var(i);
    let lambda = |j: usize| var(n + j);
    let s = var(n + k);
    // c_i (end point) or c0_i + s u_i (line)
    let point = |i: usize| match kind {
        DistanceKind::Endpoint => var(n_vars + i),
        DistanceKind::Line => &var(n_vars + i) + &(&s * &var(n_vars + n + i)),
    };
    let f = embed_all(eqs, total, n);
    let mut polys = f.clone();
    let mut residuals = Vec::with_capacity(n);
    for i in 0..n {
        let mut e = &point(i) - &w(i);
        for (j, fj) in f.iter().enumerate() {
            e = &e - &(&lambda(j) * &fj.derivative(i));
        }
        polys.push(e);
        residuals.push(&point(i) - &w(i));
    }
    if kind == DistanceKind::Line {
        let mut e = Poly::zero(total);
        for (i, r) in residuals.iter().enumerate() {
            e = &e + &(r * &var(n_vars + n + i));
        }
        polys.push(e);
    }
    (polys, n_vars, n_params)
}

/// The variable groups of the distance system: (w, s) and λ.
pub fn variable_groups(n: usize, k: usize, kind: DistanceKind) -> Vec<Vec<usize>> {
    let mut first: Vec<usize> = (0..n).collect();
    if kind == DistanceKind::Line {
        first.push(n + k);
    }
    vec![first, (n..n + k).collect()]
}

/// The distance system in a random 2-homogeneous projective chart: each group gets a
/// homogenising variable (numbered after the variables, before the parameters) and a random
/// complex chart equation. Solutions that wander towards infinity in affine coordinates (large
/// λ or s on the way to a real target) stay bounded here.
pub(super) fn projective_system(
    eqs: &[Poly],
    kind: DistanceKind,
    rng: &mut Rng,
) -> (PolySystem, Coordinates, Vec<Vec<C64>>) {
    let (polys, n_vars, n_params) = distance_polys_with_params(eqs, kind);
    let n = eqs[0].n_vars();
    let groups = variable_groups(n, eqs.len(), kind);
    let n_groups = groups.len();
    let big_n = n_vars + n_groups;
    let mut system = PolySystem::new(big_n, n_params);
    for (p, degrees) in polys.iter().zip(multidegrees(&polys, &groups)) {
        let mut h = Poly::zero(big_n + n_params);
        for (e, coeff) in p.terms() {
            let mut e2 = e[..n_vars].to_vec();
            for (g, d) in groups.iter().zip(&degrees) {
                e2.push(d - g.iter().map(|&i| e[i]).sum::<u32>());
            }
            e2.extend_from_slice(&e[n_vars..]);
            h.add_term(e2, coeff);
        }
        system.push_poly(&h);
    }
    let charts: Vec<Vec<C64>> = groups
        .iter()
        .enumerate()
        .map(|(j, g)| {
            let mut a = vec![C64::default(); big_n];
            for &i in g.iter().chain([&(n_vars + j)]) {
                a[i] = rng.complex_normal();
            }
            a
        })
        .collect();
    for a in &charts {
        system.push_linear(a, C64::new(-1.0, 0.0));
    }
    let coords = Coordinates::Projective(
        groups
            .into_iter()
            .enumerate()
            .map(|(j, g)| (n_vars + j, g))
            .collect(),
    );
    (system, coords, charts)
}

/// An affine solution in the chart coordinates of [`projective_system`].
pub(super) fn to_chart(x: &[C64], coords: &Coordinates, charts: &[Vec<C64>]) -> Vec<C64> {
    let Coordinates::Projective(groups) = coords else {
        return x.to_vec();
    };
    let mut big = x.to_vec();
    big.extend(std::iter::repeat_n(C64::new(1.0, 0.0), groups.len()));
    for ((h, vars), a) in groups.iter().zip(charts) {
        let scale: C64 = vars.iter().chain([h]).map(|&i| a[i] * big[i]).sum();
        for &i in vars.iter().chain([h]) {
            big[i] /= scale;
        }
    }
    big
}

/// The distance system at fixed real parameters (`c`, or `c0 ++ u`), as polynomials in its
/// variables only: for independent solves (total-degree or multihomogeneous) of one instance.
pub fn distance_polys(eqs: &[Poly], kind: DistanceKind, params: &[f64]) -> Vec<Poly> {
    let (polys, _, n_params) = distance_polys_with_params(eqs, kind);
    assert_eq!(params.len(), n_params, "wrong number of parameters");
    polys.iter().map(|p| p.specialize_tail(params)).collect()
}

/// The line parameters c0 ++ u of the segment c0 → c1, u = (c1 − c0)/|c1 − c0|, and its
/// length |c1 − c0| (u is not finite for an empty segment).
pub fn segment_params(c0: &[f64], c1: &[f64]) -> (Vec<f64>, f64) {
    let len = c0
        .iter()
        .zip(c1)
        .map(|(a, b)| (b - a) * (b - a))
        .sum::<f64>()
        .sqrt();
    let mut params = c0.to_vec();
    params.extend(c0.iter().zip(c1).map(|(a, b)| (b - a) / len));
    (params, len)
}

/// The paper's Fritz John system J(w, t, λ) for the segment c(t) = (1 − t)c0 + t c1, with
/// λ = (λ_0, λ_1..λ_k, λ_{k+1}, λ_{k+2}) ∈ ℙ^{k+2} dehomogenised at λ_0 = 1. Variables in
/// order: w (n), t, λ_1..λ_{k+2}; equations: f(w) = 0, the n + 1 gradient equations
/// λ_0 ∇_{w,t}‖c(t) − w‖² + Σ_j λ_j ∇_{w,t} f_j + λ_{k+1} ∇t + λ_{k+2} ∇(1 − t), and the
/// complementarity conditions λ_{k+1} t = 0, λ_{k+2} (1 − t) = 0. Used to check the paper's
/// 2-homogeneous Bézout count (groups (w, t) and λ); the solver itself splits the problem into
/// end points and interior.
pub fn paper_fritz_john_system(eqs: &[Poly], c0: &[f64], c1: &[f64]) -> Vec<Poly> {
    let n = eqs[0].n_vars();
    let k = eqs.len();
    let total = n + 1 + k + 2;
    let var = |i: usize| Poly::var(total, i);
    let t = var(n);
    let lam = |j: usize| var(n + j); // j = 1..=k+2
    let f = embed_all(eqs, total, n);
    let mut polys = f.clone();
    // c(t) − w
    let diff: Vec<Poly> = (0..n)
        .map(|i| &(&Poly::constant(total, c0[i]) + &t.scale(c1[i] - c0[i])) - &var(i))
        .collect();
    // ∂/∂w_i: −2 (c_i(t) − w_i) + Σ λ_j ∂_i f_j
    for i in 0..n {
        let mut e = diff[i].scale(-2.0);
        for (j, fj) in f.iter().enumerate() {
            e = &e + &(&lam(j + 1) * &fj.derivative(i));
        }
        polys.push(e);
    }
    // ∂/∂t: 2 (c(t) − w)·(c1 − c0) + λ_{k+1} − λ_{k+2}
    let mut et = &lam(k + 1) - &lam(k + 2);
    for i in 0..n {
        et = &et + &diff[i].scale(2.0 * (c1[i] - c0[i]));
    }
    polys.push(et);
    polys.push(&lam(k + 1) * &t);
    polys.push(&lam(k + 2) * &(&Poly::constant(total, 1.0) - &t));
    polys
}
