//! Homotopy continuation: a total-degree solve and the five-bar's clearance homotopies.
//! Run: `cargo bench --bench nag`. (The `fivebar bench nag` command covers the larger systems.)

use criterion::{Criterion, criterion_group, criterion_main};
use fivebar::model::Design;
use fivebar::nag::systems::katsura;
use fivebar::nag::{Parallelism, SolveOptions, solve_total_degree};
use fivebar::roadmap::clearance::ClearanceSolver;
use std::hint::black_box;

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
    targets = bench
}
criterion_main!(benches);
