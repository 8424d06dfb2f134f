//! Root counts of standard systems by the total-degree homotopy, with residual checks and a
//! second solve with another γ and chart whose solution set must match.

use fivebar::nag::benchmark_systems::{cyclic, dense_random, katsura};
use fivebar::nag::rng::Rng;
use fivebar::nag::{C64, Parallelism, SolveOptions, SolveResult, solve_total_degree};
use fivebar::poly::Poly;

/// max_i |f_i(x)| / (Σ|c_α| · (1 + ‖x‖∞)^{d_i}): the normwise backward error of x for f_i.
/// (Relative to the coefficient norm, not to the terms at x: at a solution with a zero
/// coordinate every term of some equation can vanish, leaving no scale of its own.)
/// The polynomials are evaluated here term by term in plain complex arithmetic, not by the
/// solver's compiled evaluator (an independent route to the residual).
fn relative_residual(polys: &[Poly], x: &[C64]) -> f64 {
    let v: Vec<C64> = polys
        .iter()
        .map(|p| {
            p.terms()
                .map(|(e, c)| {
                    e.iter()
                        .zip(x)
                        .fold(C64::new(c, 0.0), |acc, (&k, xi)| acc * xi.powu(k))
                })
                .sum()
        })
        .collect();
    let xn = 1.0 + x.iter().map(|z| z.norm()).fold(0.0, f64::max);
    polys
        .iter()
        .zip(&v)
        .map(|(p, vi)| {
            let coeff_norm: f64 = p.terms().map(|(_, c)| c.abs()).sum();
            vi.norm() / (coeff_norm * xn.powi(p.degree() as i32))
        })
        .fold(0.0, f64::max)
}

/// Every solution of `a` has a partner in `b` (and vice versa, by equal counts).
fn same_solution_sets(a: &[Vec<C64>], b: &[Vec<C64>], tol: f64) -> bool {
    a.len() == b.len()
        && a.iter().all(|x| {
            b.iter().any(|y| {
                x.iter()
                    .zip(y)
                    .map(|(p, q)| (p - q).norm())
                    .fold(0.0, f64::max)
                    <= tol * (1.0 + x.iter().map(|v| v.norm()).fold(0.0, f64::max))
            })
        })
}

fn distinct(sols: &[Vec<C64>], tol: f64) -> usize {
    let mut kept: Vec<&Vec<C64>> = Vec::new();
    for s in sols {
        if !kept.iter().any(|k| {
            k.iter()
                .zip(s)
                .map(|(p, q)| (p - q).norm())
                .fold(0.0, f64::max)
                <= tol
        }) {
            kept.push(s);
        }
    }
    kept.len()
}

fn check_count(name: &str, polys: &[Poly], expected: usize) -> SolveResult {
    let opts = SolveOptions::default();
    let r1 = solve_total_degree(polys, 1, &opts, Parallelism::Rayon);
    let r2 = solve_total_degree(polys, 2, &opts, Parallelism::Rayon);
    let (c1, c2) = (r1.counts(), r2.counts());
    println!("{name}: {c1:?}\n{name} (second γ): {c2:?}");
    for (r, c) in [(&r1, c1), (&r2, c2)] {
        assert_eq!(c.failed, 0, "{name}: failed paths: {c:?}");
        assert_eq!(c.nonsingular, expected, "{name}: {c:?}");
        let sols = r.nonsingular_solutions();
        assert_eq!(
            distinct(&sols, 1e-6),
            expected,
            "{name}: duplicate solutions"
        );
        for s in &sols {
            let res = relative_residual(polys, s);
            assert!(res < 1e-12, "{name}: residual {res:e}");
        }
    }
    assert!(same_solution_sets(
        &r1.nonsingular_solutions(),
        &r2.nonsingular_solutions(),
        1e-8
    ));
    r1
}

#[test]
fn katsura_n_has_two_to_the_n_solutions() {
    for n in 2..=6 {
        check_count(&format!("katsura-{n}"), &katsura(n), 1 << n);
    }
}

#[test]
fn cyclic5_has_70_solutions() {
    let r = check_count("cyclic-5", &cyclic(5), 70);
    // The other 50 of the 120 paths go to infinity (cyclic-5 has no other finite solutions).
    let c = r.counts();
    assert_eq!(c.at_infinity + c.singular, 50, "{c:?}");
}

#[test]
fn cyclic6_has_156_solutions() {
    let r = check_count("cyclic-6", &cyclic(6), 156);
    // Cyclic-6 has no positive-dimensional solution set (cyclic-4 and -8 do), so the other
    // 6! − 156 = 564 total-degree paths all go to infinity (none ends at a finite singular
    // point, none is lost).
    let c = r.counts();
    assert_eq!(c.at_infinity + c.singular, 564, "{c:?}");
    assert_eq!(c.singular, 0, "{c:?}");
}

#[test]
fn dense_random_systems_reach_the_bezout_number() {
    let mut rng = Rng::new(42);
    for degrees in [vec![2, 2], vec![3, 2, 2], vec![2, 2, 2, 2], vec![4, 3]] {
        let polys = dense_random(&degrees, &mut rng);
        let expected: usize = degrees.iter().map(|&d| d as usize).product();
        check_count(&format!("dense {degrees:?}"), &polys, expected);
    }
}

#[test]
fn sequential_and_parallel_runs_are_identical() {
    let polys = katsura(4);
    let opts = SolveOptions::default();
    let a = solve_total_degree(&polys, 9, &opts, Parallelism::Sequential);
    let b = solve_total_degree(&polys, 9, &opts, Parallelism::Threads(2));
    assert_eq!(a, b);
}
