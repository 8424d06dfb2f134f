//! A* on a built roadmap: ours (`roadmap::graph::astar` on the CSR with a keep mask) against
//! petgraph's `algo::astar` on a `petgraph::csr::Csr` holding the same kept edges, the same
//! Euclidean heuristic, the same queries. Decides whether petgraph replaces our A*
//! (docs/benchmarks.md). Also ours with landmark bounds (`roadmap::graph::landmarks`). `cargo bench --bench astar -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, criterion_group, criterion_main};
use petgraph::csr::Csr;

use fivebar::model::Design;
use fivebar::roadmap::build::{BuildOptions, build_roadmap};
use fivebar::roadmap::graph::{DEFAULT_LANDMARKS, Landmarks, astar, directed_mask};

fn dist(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    (0..6).map(|i| (a[i] - b[i]).powi(2)).sum::<f64>().sqrt()
}

fn bench_astar(c: &mut Criterion) {
    let design = Design::builtin("case1").unwrap();
    let (b, _) = build_roadmap(
        &design,
        &BuildOptions {
            epsilon: Some(0.08),
            ..BuildOptions::default()
        },
        &mut |_| {},
    )
    .unwrap();
    let g = &b.graph();
    let mask = directed_mask(g, b.keep());
    let mut edges: Vec<(u32, u32, f64)> = Vec::new();
    for u in 0..g.nodes.len() {
        let row = g.offsets[u] as usize..g.offsets[u + 1] as usize;
        for ((&keep, &v), &len) in mask[row.clone()]
            .iter()
            .zip(&g.neighbors[row.clone()])
            .zip(&g.lengths[row])
        {
            if keep {
                edges.push((u as u32, v, f64::from(len)));
            }
        }
    }
    let csr: Csr<(), f64, petgraph::Directed, u32> =
        Csr::from_sorted_edges(&edges).expect("sorted by source, then target");
    // Queries between far-apart nodes of the largest input mode.
    let labels = fivebar::roadmap::graph::components(g, b.keep(), true).labels;
    let in_mode: Vec<usize> = (0..g.nodes.len())
        .filter(|&i| labels[i] == Some(0))
        .collect();
    let queries: Vec<(usize, usize)> = (0..16)
        .map(|k| {
            let s = in_mode[(k * 7919) % in_mode.len()];
            let t = *in_mode
                .iter()
                .max_by(|&&a, &&b2| {
                    dist(&g.nodes[a], &g.nodes[s]).total_cmp(&dist(&g.nodes[b2], &g.nodes[s]))
                })
                .unwrap();
            (s, t)
        })
        .collect();
    // Same lengths from both (an independent check that they solve the same problem).
    for &(s, t) in &queries {
        let ours = astar(g, &mask, s, t, None).map(|p| p.1);
        let theirs = petgraph::algo::astar(
            &csr,
            s as u32,
            |n| n == t as u32,
            |e| *e.weight(),
            |n| dist(&g.nodes[n as usize], &g.nodes[t]),
        )
        .map(|p| p.0);
        match (ours, theirs) {
            (Some(a), Some(b2)) => assert!((a - b2).abs() <= 1e-9 * a.max(1.0), "{a} vs {b2}"),
            (a, b2) => assert_eq!(a.is_some(), b2.is_some()),
        }
    }
    println!(
        "case1 ε = 0.08: {} nodes, {} kept directed edges, {} queries",
        g.nodes.len(),
        edges.len(),
        queries.len()
    );
    c.bench_function("astar_ours_16_queries", |bch| {
        bch.iter(|| {
            for &(s, t) in &queries {
                std::hint::black_box(astar(g, &mask, s, t, None));
            }
        })
    });
    let landmarks = Landmarks::select(g, &mask, |i| labels[i].is_some(), DEFAULT_LANDMARKS);
    for &(s, t) in &queries {
        let plain = astar(g, &mask, s, t, None).map(|p| p.1);
        let with = astar(g, &mask, s, t, Some(&landmarks)).map(|p| p.1);
        match (plain, with) {
            (Some(a), Some(b2)) => assert!((a - b2).abs() <= 1e-9 * a.max(1.0), "{a} vs {b2}"),
            (a, b2) => assert_eq!(a.is_some(), b2.is_some()),
        }
    }
    c.bench_function("astar_ours_landmarks_16_queries", |bch| {
        bch.iter(|| {
            for &(s, t) in &queries {
                std::hint::black_box(astar(g, &mask, s, t, Some(&landmarks)));
            }
        })
    });
    c.bench_function("astar_petgraph_16_queries", |bch| {
        bch.iter(|| {
            for &(s, t) in &queries {
                std::hint::black_box(petgraph::algo::astar(
                    &csr,
                    s as u32,
                    |n| n == t as u32,
                    |e| *e.weight(),
                    |n| dist(&g.nodes[n as usize], &g.nodes[t]),
                ));
            }
        })
    });
}

criterion_group!(benches, bench_astar);
criterion_main!(benches);
