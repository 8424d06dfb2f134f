//! Homotopy continuation: a total-degree solve and the five-bar's clearance homotopies.
//! Run: `cargo bench --bench nag`. (The `fivebar bench nag` command covers the larger systems.)

use criterion::{Criterion, criterion_group, criterion_main};
use fivebar::model::Design;
use fivebar::nag::benchmark_systems::katsura;
use fivebar::nag::linalg::Lu;
use fivebar::nag::{C64, Parallelism, Rng, SolveOptions, solve_total_degree};
use fivebar::roadmap::clearance::ClearanceSolver;
use std::hint::black_box;

/// LU factorisation and solve at the sizes the tracker meets: 11 (end points), 12 (lines),
/// 20 (the bottleneck system of the W search).
fn bench_lu(c: &mut Criterion) {
    let mut rng = Rng::new(3);
    for n in [11, 12, 20] {
        let a: Vec<C64> = (0..n * n).map(|_| rng.complex_normal()).collect();
        let rhs: Vec<C64> = (0..n).map(|_| rng.complex_normal()).collect();
        let mut lu = Lu::new(n);
        c.bench_function(&format!("lu_factor_n{n}"), |b| {
            b.iter(|| lu.factor(black_box(&a)))
        });
        assert!(lu.factor(&a));
        let mut x = rhs.clone();
        c.bench_function(&format!("lu_solve_n{n}"), |b| {
            b.iter(|| {
                x.copy_from_slice(&rhs);
                lu.solve(black_box(&mut x))
            })
        });
    }
}

fn bench(c: &mut Criterion) {
    let k6 = katsura(6);
    let o = SolveOptions::default();
    c.bench_function("katsura6_total_degree_64_paths_1thread", |b| {
        b.iter(|| solve_total_degree(black_box(&k6), 1, &o, Parallelism::Sequential))
    });
    let d = Design::builtin("case1").unwrap();
    let solver = ClearanceSolver::new(&d, 1, &o).unwrap();
    let a = d.forward_kinematics(1.0, 2.0).unwrap()[0].config;
    let b2 = d.forward_kinematics(1.03, 1.98).unwrap()[0].config;
    c.bench_function("fivebar_endpoint_24_paths", |b| {
        b.iter(|| solver.point(black_box(&a), Parallelism::Sequential))
    });
    c.bench_function("fivebar_segment_interior_36_paths", |b| {
        let f = d.frame();
        let (za, zb) = (f.z_to_canonical(&a.z), f.z_to_canonical(&b2.z));
        b.iter(|| {
            solver
                .line_solver()
                .solve_segment(black_box(&za), &zb, Parallelism::Sequential)
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench_lu, bench
}
criterion_main!(benches);
