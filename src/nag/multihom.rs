//! Multihomogeneous homotopies: variables split into groups, each homogenised in its own
//! projective space with its own random chart, and a start system of products of random linear
//! forms whose solution count is the multihomogeneous Bézout number.
//!
//! For equations with multidegrees d_ij (degree of equation i in group j) and groups of n_j
//! affine variables, the Bézout number is the sum, over assignments of equations to groups
//! that give group j exactly n_j equations, of Π_i d_{i,j(i)}. The start system is
//! G_i = Π_j Π_{k ≤ d_ij} ℓ_ijk; a start solution picks, for each equation, its group j(i) and
//! one factor ℓ_{i,j(i),k}, and solves one small linear system per group (with its chart).

use crate::poly::Poly;

use super::C64;
use super::homotopy::{LinearProducts, StartSystem, StraightLineHomotopy};
use super::linalg::Lu;
use super::rng::Rng;
use super::solve::{Coordinates, Parallelism, SolveOptions, SolveResult, track_paths};
use super::system::PolySystem;

/// d_ij: the degree of each polynomial in each group of variables.
pub fn multidegrees(polys: &[Poly], groups: &[Vec<usize>]) -> Vec<Vec<u32>> {
    polys
        .iter()
        .map(|p| {
            groups
                .iter()
                .map(|g| {
                    p.terms()
                        .map(|(e, _)| g.iter().map(|&i| e[i]).sum::<u32>())
                        .max()
                        .unwrap_or(0)
                })
                .collect()
        })
        .collect()
}

/// Enumerates assignments of equations to groups with `capacity[j]` equations each, calling
/// `visit` with the assignment.
fn assignments(
    degrees: &[Vec<u32>],
    capacity: &mut [usize],
    current: &mut Vec<usize>,
    visit: &mut dyn FnMut(&[usize]),
) {
    let i = current.len();
    if i == degrees.len() {
        visit(current);
        return;
    }
    for j in 0..capacity.len() {
        if capacity[j] > 0 && degrees[i][j] > 0 {
            capacity[j] -= 1;
            current.push(j);
            assignments(degrees, capacity, current, visit);
            current.pop();
            capacity[j] += 1;
        }
    }
}

/// The multihomogeneous Bézout number.
pub fn bezout_number(degrees: &[Vec<u32>], group_sizes: &[usize]) -> u128 {
    let mut capacity = group_sizes.to_vec();
    let mut total: u128 = 0;
    assignments(degrees, &mut capacity, &mut Vec::new(), &mut |a| {
        total += a
            .iter()
            .enumerate()
            .map(|(i, &j)| u128::from(degrees[i][j]))
            .product::<u128>();
    });
    total
}

/// Homogenises `p` (n variables) group by group; group j's new variable is `n + j`.
fn homogenize_groups(p: &Poly, groups: &[Vec<usize>], degrees: &[u32]) -> Poly {
    let n = p.n_vars();
    let mut out = Poly::zero(n + groups.len());
    for (e, c) in p.terms() {
        let mut e2 = e.clone();
        for (j, g) in groups.iter().enumerate() {
            let dj: u32 = g.iter().map(|&i| e[i]).sum();
            e2.push(degrees[j] - dj);
        }
        out.add_term(e2, c);
    }
    out
}

/// A multihomogeneous homotopy for a square real system in n variables with the variable
/// partition `groups`. Returns the homotopy, its start solutions (as many as the Bézout
/// number) and the coordinates.
pub fn multihomogeneous_homotopy(
    polys: &[Poly],
    groups: &[Vec<usize>],
    rng: &mut Rng,
) -> (StraightLineHomotopy, Vec<Vec<C64>>, Coordinates) {
    let n = polys.len();
    assert!(
        polys.iter().all(|p| p.n_vars() == n),
        "square system needed"
    );
    let mut seen = vec![false; n];
    for g in groups {
        for &i in g {
            assert!(!seen[i], "variable {i} in two groups");
            seen[i] = true;
        }
    }
    assert!(seen.iter().all(|&s| s), "groups must cover every variable");
    let n_groups = groups.len();
    let big_n = n + n_groups;
    let degrees = multidegrees(polys, groups);
    // Projective coordinates of group j: its variables and its homogenising variable n + j.
    let coords_of = |j: usize| -> Vec<usize> {
        let mut v = groups[j].clone();
        v.push(n + j);
        v
    };
    let charts: Vec<Vec<C64>> = (0..n_groups)
        .map(|j| {
            let mut a = vec![C64::default(); big_n];
            for i in coords_of(j) {
                a[i] = rng.complex_normal();
            }
            a
        })
        .collect();
    let mut target = PolySystem::new(big_n, 0);
    for (p, d) in polys.iter().zip(&degrees) {
        target.push_poly(&homogenize_groups(p, groups, d));
    }
    for a in &charts {
        target.push_linear(a, C64::new(-1.0, 0.0));
    }
    // Random linear forms ℓ_ijk.
    let forms: Vec<Vec<Vec<Vec<C64>>>> = degrees
        .iter()
        .map(|di| {
            (0..n_groups)
                .map(|j| {
                    (0..di[j])
                        .map(|_| {
                            let mut a = vec![C64::default(); big_n];
                            for i in coords_of(j) {
                                a[i] = rng.complex_normal();
                            }
                            a
                        })
                        .collect()
                })
                .collect()
        })
        .collect();
    let mut equations: Vec<Vec<(Vec<C64>, C64)>> = forms
        .iter()
        .map(|fi| {
            fi.iter()
                .flatten()
                .map(|a| (a.clone(), C64::default()))
                .collect()
        })
        .collect();
    for a in &charts {
        equations.push(vec![(a.clone(), C64::new(-1.0, 0.0))]);
    }
    let start = LinearProducts {
        n_vars: big_n,
        equations,
    };
    // Start solutions.
    let sizes: Vec<usize> = groups.iter().map(Vec::len).collect();
    let mut starts = Vec::new();
    let mut capacity = sizes.clone();
    assignments(&degrees, &mut capacity, &mut Vec::new(), &mut |assign| {
        // Mixed-radix loop over the factor choices k_i < d_{i, j(i)}.
        let radix: Vec<u32> = assign
            .iter()
            .enumerate()
            .map(|(i, &j)| degrees[i][j])
            .collect();
        let mut k = vec![0u32; n];
        loop {
            let mut x = vec![C64::default(); big_n];
            let mut ok = true;
            for j in 0..n_groups {
                let cj = coords_of(j);
                let m = cj.len();
                let mut mat = Vec::with_capacity(m * m);
                let mut rhs = Vec::with_capacity(m);
                for (i, &ji) in assign.iter().enumerate() {
                    if ji == j {
                        let a = &forms[i][j][k[i] as usize];
                        mat.extend(cj.iter().map(|&c| a[c]));
                        rhs.push(C64::default());
                    }
                }
                mat.extend(cj.iter().map(|&c| charts[j][c]));
                rhs.push(C64::new(1.0, 0.0));
                let mut lu = Lu::new(m);
                if !lu.factor(&mat) {
                    ok = false;
                    break;
                }
                lu.solve(&mut rhs);
                for (&c, v) in cj.iter().zip(&rhs) {
                    x[c] = *v;
                }
            }
            if ok {
                starts.push(x);
            }
            let mut pos = 0;
            loop {
                if pos == n {
                    return;
                }
                k[pos] += 1;
                if k[pos] < radix[pos] {
                    break;
                }
                k[pos] = 0;
                pos += 1;
            }
        }
    });
    let homotopy = StraightLineHomotopy {
        start: StartSystem::LinearProducts(start),
        target,
        gamma: rng.unit_complex(),
    };
    let coords =
        Coordinates::Projective((0..n_groups).map(|j| (n + j, groups[j].clone())).collect());
    (homotopy, starts, coords)
}

/// Solves a square real system by the multihomogeneous homotopy for `groups`.
pub fn solve_multihomogeneous(
    polys: &[Poly],
    groups: &[Vec<usize>],
    seed: u64,
    options: &SolveOptions,
    par: Parallelism,
) -> SolveResult {
    let mut rng = Rng::new(seed);
    let (h, starts, coords) = multihomogeneous_homotopy(polys, groups, &mut rng);
    track_paths(&h, &starts, &coords, options, par)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bezout_of_a_bilinear_system() {
        // Two bilinear equations in (x) and (y), one variable each: 2 solutions... each
        // equation has multidegree (1, 1): assignments x←eq0,y←eq1 or the reverse: 2.
        let degrees = vec![vec![1, 1], vec![1, 1]];
        assert_eq!(bezout_number(&degrees, &[1, 1]), 2);
        // Total degree as one group: 2 · 2 = 4.
        assert_eq!(bezout_number(&[vec![2], vec![2]], &[2]), 4);
    }
}
