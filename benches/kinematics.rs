//! Closed-form kinematics and polynomial evaluation on the paper's Case 1.
//! Run: `cargo bench --bench kinematics`.

use criterion::{Criterion, criterion_group, criterion_main};
use fivebar::model::{Config, Design, FiveBarSystem};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let d = Design::builtin("case1").unwrap();
    let sys = FiveBarSystem::new(&d);
    let cfg: Config = d.forward_kinematics(1.0, 2.0).unwrap()[0].config;
    let zc = d.frame().z_to_canonical(&cfg.z);
    c.bench_function("fk_both_branches", |b| {
        b.iter(|| d.forward_kinematics(black_box(1.0), black_box(2.0)))
    });
    c.bench_function("ik_four_modes", |b| {
        b.iter(|| d.inverse_kinematics(black_box(-0.1), black_box(0.4)))
    });
    c.bench_function("eval_f_sparse", |b| b.iter(|| sys.eval_f(black_box(&zc))));
    c.bench_function("jacobian_dxy_dphipsi", |b| {
        b.iter(|| d.jacobian(&sys, black_box(&cfg)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
