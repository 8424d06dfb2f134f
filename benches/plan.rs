//! What a plan click costs on a kept planner (`roadmap::plan_bench` measures the same over
//! random pairs, `fivebar bench plan`): building the planner once, then one query — A* and
//! shortening on C without the exact check — and one whole plan with the exact check, on a
//! Case 1 roadmap at ε = 0.08. `cargo bench --bench plan -- --warm-up-time 1
//! --measurement-time 5`

use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};

use fivebar::model::{Config, Design};
use fivebar::progress::Control;
use fivebar::roadmap::build::{BuildOptions, build_roadmap};
use fivebar::roadmap::plan::Planner;
use fivebar::roadmap::shorten::{ShortenOptions, Shortener};

fn bench_plan(c: &mut Criterion) {
    let design = Design::builtin("case1").unwrap();
    let (roadmap, _) = build_roadmap(
        &design,
        &BuildOptions {
            epsilon: Some(0.08),
            ..BuildOptions::default()
        },
        &mut |_| {},
    )
    .unwrap();
    let roadmap = Arc::new(roadmap);
    let t = roadmap.threshold();
    let nodes = &roadmap.graph().nodes;
    let labels = &roadmap.modes().input.labels;
    // The two nodes of the largest input mode farthest apart among every 50th.
    let in_mode: Vec<usize> = (0..nodes.len())
        .filter(|&i| labels[i] == Some(0))
        .step_by(50)
        .collect();
    let dist = |a: usize, b: usize| fivebar::model::config::distance(&nodes[a], &nodes[b]);
    let (s, g) = in_mode
        .iter()
        .flat_map(|&a| in_mode.iter().map(move |&b| (a, b)))
        .max_by(|x, y| dist(x.0, x.1).total_cmp(&dist(y.0, y.1)))
        .unwrap();
    let (start, goal) = (Config { z: nodes[s] }, Config { z: nodes[g] });
    c.bench_function("planner_new", |b| {
        b.iter(|| std::hint::black_box(Planner::new(&design, roadmap.clone())))
    });
    let planner = Planner::new(&design, roadmap.clone());
    let unchecked = Shortener::new(
        &design,
        ShortenOptions {
            exact_check: false,
            ..ShortenOptions::new(t)
        },
    )
    .unwrap();
    let checked = Shortener::new(&design, ShortenOptions::new(t)).unwrap();
    c.bench_function("plan_query_avoiding", |b| {
        b.iter(|| {
            planner
                .plan_shortened(&start, &goal, true, &unchecked, &Control::default())
                .unwrap()
        })
    });
    c.bench_function("plan_checked_avoiding", |b| {
        b.iter(|| {
            planner
                .plan_shortened(&start, &goal, true, &checked, &Control::default())
                .unwrap()
        })
    });
}

criterion_group!(benches, bench_plan);
criterion_main!(benches);
