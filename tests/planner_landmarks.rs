//! A* with the planner's landmark bounds finds shortest graph paths as the Euclidean bound
//! alone does: on a Case 2 roadmap, for seeded pairs of nodes in one input mode (avoiding) and
//! in one component of the whole graph (not avoiding), the same lengths and node paths before
//! and after `Planner::prepare_for_queries` (which also builds the node tree every snap then
//! uses: the same start and goal nodes); each bound is checked against the true graph
//! distance (Dijkstra) from the goal.

use fivebar::model::{Config, Design};
use fivebar::roadmap::build::{BuildOptions, build_roadmap};
use fivebar::roadmap::graph::{DEFAULT_LANDMARKS, Landmarks, dijkstra, directed_mask};
use fivebar::roadmap::plan::Planner;

#[test]
fn landmark_bounds_keep_the_shortest_paths_and_bound_the_graph_distance() {
    let design = Design::builtin("case2").unwrap();
    let opts = BuildOptions {
        epsilon: Some(0.15),
        ..BuildOptions::default()
    };
    let (roadmap, _) = build_roadmap(&design, &opts, &mut |_| {}).unwrap();
    let roadmap = std::sync::Arc::new(roadmap);
    let planner = Planner::new(&design, roadmap.clone());
    let nodes = &roadmap.graph().nodes;
    let labels = planner.input_modes().labels.clone();
    let members: Vec<usize> = (0..nodes.len()).filter(|&i| labels[i].is_some()).collect();
    let mut rng = fivebar::nag::Rng::new(33);
    let mut pairs = Vec::new();
    while pairs.len() < 12 {
        let pick = |rng: &mut fivebar::nag::Rng| {
            members[((rng.uniform() * members.len() as f64) as usize).min(members.len() - 1)]
        };
        let (i, j) = (pick(&mut rng), pick(&mut rng));
        if labels[i] == labels[j] && i != j {
            pairs.push((i, j));
        }
    }
    let plan_all = |planner: &Planner| -> Vec<(bool, Vec<usize>, f64)> {
        let mut out = Vec::new();
        for &(i, j) in &pairs {
            let (s, g) = (Config { z: nodes[i] }, Config { z: nodes[j] });
            for avoid in [true, false] {
                let p = planner.plan(&s, &g, avoid).unwrap();
                out.push((avoid, p.nodes, p.node_path_length));
            }
        }
        out
    };
    let euclidean = plan_all(&planner);
    let ms = planner.prepare_for_queries();
    assert!(ms > 0.0);
    assert_eq!(planner.prepare_for_queries(), 0.0, "prepared once");
    let with_landmarks = plan_all(&planner);
    for (a, b) in euclidean.iter().zip(&with_landmarks) {
        assert!(
            (a.2 - b.2).abs() <= 1e-12 * a.2,
            "avoid {}: {} vs {}",
            a.0,
            a.2,
            b.2
        );
        assert_eq!(a.1, b.1, "avoid {}: another path of the same length", a.0);
    }
    // The bound itself: at most the graph distance to each pair's goal, over every node of
    // the goal's mode.
    let mask = directed_mask(roadmap.graph(), roadmap.keep());
    let landmarks = Landmarks::select(
        roadmap.graph(),
        &mask,
        |i| labels[i].is_some(),
        DEFAULT_LANDMARKS,
    );
    assert_eq!(landmarks.sources().len(), DEFAULT_LANDMARKS);
    for &(_, goal) in pairs.iter().take(4) {
        let exact = dijkstra(roadmap.graph(), &mask, goal);
        let towards = landmarks.towards(goal);
        let mut tight = 0;
        for v in 0..nodes.len() {
            if labels[v] != labels[goal] {
                continue;
            }
            let bound = landmarks.lower_bound(&towards, v);
            assert!(
                bound <= exact[v] * (1.0 + 1e-12),
                "{v}: {bound} > {}",
                exact[v]
            );
            let euclid = Config { z: nodes[v] }.distance(&Config { z: nodes[goal] });
            tight += usize::from(bound > euclid);
        }
        assert!(tight > 0, "the landmarks never beat the Euclidean bound");
    }
}
