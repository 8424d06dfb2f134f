//! The JSON of the commands that `tests/cli.rs` does not cover, each parsed and checked against
//! what `docs/cli-json.md` says and against facts the numbers must satisfy: `demo` (coarse ε,
//! no images), `converge` (two coarse ε), `bench nag --quick`, `bottleneck-count --paths`, and
//! with the GUI stack `render`, `animate` and `bench render --quick` (software adapter).
//! `build`, `topology`, `bench plan`, `plan` and the cheap commands are in `tests/cli.rs`,
//! `tour` in `tests/render.rs`, the `study` commands in `tests/study.rs`.

mod common;

use serde_json::Value;

use common::cli::fivebar_json;

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::remove_dir_all(&d).ok();
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn demo_json_is_the_report_it_writes() {
    let dir = tmp("cli-json-demo");
    let (out, cache) = (dir.join("out"), dir.join("cache"));
    let r = fivebar_json(&[
        "--json",
        "demo",
        "case2",
        "--out",
        out.to_str().unwrap(),
        "--eps",
        "0.15",
        "--no-images",
        "--cache",
        cache.to_str().unwrap(),
    ]);
    let written: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(r, written);
    assert_eq!(r["case"], "case2");
    assert_eq!(f(&r["epsilon"]), 0.15);
    assert_eq!(f(&r["threshold"]), 0.3, "T = 2ε by default");
    assert!(r["nodes"].as_u64().unwrap() > 500);
    let pairs = r["search"]["pairs"].as_array().unwrap();
    assert!(!pairs.is_empty() && r["search"]["qualifying_pairs"].as_u64().unwrap() >= 1);
    // Every listed pair is ordered by mean gap; the plans, where found, are no shorter than
    // the straight chord in ℝ⁶ between their ends, and their crossings add up.
    for w in pairs.windows(2) {
        assert!(f(&w[0]["gap_mean_abs"]) <= f(&w[1]["gap_mean_abs"]));
    }
    let ambient = f(&r["ambient_distance"]);
    // Both plans exist (the case pair is in one input mode, clear of the kerf at T = 0.3).
    assert_eq!(
        r["plan_errors"].as_array().unwrap().len(),
        0,
        "{}",
        r["plan_errors"]
    );
    for which in ["avoiding", "not_avoiding"] {
        let len = f(&r[format!("path_length_{which}")]);
        assert!(len >= ambient - 1e-9, "{which}: {len} < {ambient}");
        let c = &r[format!("output_crossings_{which}")];
        assert_eq!(
            c["total"].as_u64(),
            Some(c["acp"].as_u64().unwrap() + c["bdf"].as_u64().unwrap())
        );
    }
    assert!(
        r["images"].as_array().unwrap().is_empty(),
        "--no-images wrote images"
    );
    // Both switches timed under the default motors, and no faster than a motor allows: the
    // inputs' net turn |Δq| at most accelerating and braking at a_max takes ≥ 2√(|Δq|/a_max).
    assert_eq!(
        r["timing_errors"].as_array().unwrap().len(),
        0,
        "{}",
        r["timing_errors"]
    );
    let (start, goal) = (&r["start"], &r["goal"]);
    let angle = |z: &Value, k: usize| f(&z[k + 1]).atan2(f(&z[k]));
    let turn = |k: usize| {
        let d = angle(goal, k) - angle(start, k);
        (d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round()).abs()
    };
    let timing = &r["timing_avoiding"];
    let a_max = f(&timing["model"]["limits"]["max_acceleration"][0]);
    assert_eq!(a_max, 200.0, "the documented default");
    let lower = [2, 4]
        .map(|k| 2.0 * (turn(k) / a_max).sqrt())
        .into_iter()
        .fold(0.0, f64::max);
    for which in ["avoiding", "not_avoiding"] {
        let t = f(&r[format!("switch_time_{which}_s")]);
        assert!(t >= lower, "{which}: {t} s < {lower} s");
        let peaks = &r[format!("peak_torque_{which}")];
        assert!(f(&peaks[0]).max(f(&peaks[1])) <= 1.0 + 1e-9, "{peaks}");
    }
    assert!(
        f(&timing["smoothing"]["min_clearance"]) >= 0.3,
        "{}",
        timing["smoothing"]
    );
    assert!(f(&timing["smoothing"]["length_change"]).abs() < 0.01);

    // `fivebar time` between the same ends on the same cache: the same switch, and its CSV
    // starts at the start and ends at the goal.
    let csv = dir.join("switch.csv");
    let zs = |z: &Value| {
        (0..6)
            .map(|k| f(&z[k]).to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let t = fivebar_json(&[
        "--json",
        "time",
        "case2",
        "--start",
        &zs(start),
        "--goal",
        &zs(goal),
        "--eps",
        "0.15",
        "--out",
        csv.to_str().unwrap(),
        "--cache",
        cache.to_str().unwrap(),
    ]);
    assert_eq!(t["duration_s"], r["switch_time_avoiding_s"]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len() as u64, t["samples"].as_u64().unwrap());
    let num = |row: &[&str], k: usize| row[k].parse::<f64>().unwrap();
    let (first, last) = (&rows[0], &rows[rows.len() - 1]);
    assert_eq!(num(first, 0), 0.0);
    assert!((num(last, 0) - f(&t["duration_s"])).abs() < 1e-6);
    for (row, z) in [(first, start), (last, goal)] {
        assert!((num(row, 9) - f(&z[0])).abs() < 1e-6 && (num(row, 10) - f(&z[1])).abs() < 1e-6);
        for (col, k) in [(1, 2), (2, 4)] {
            let d = num(row, col) - angle(z, k);
            assert!((d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round()).abs() < 1e-6);
        }
        // at rest at both ends
        assert!(
            num(row, 3).abs() < 1e-9 && num(row, 4).abs() < 1e-9,
            "{row:?}"
        );
    }
    let ratio = f(&t["peak_torque_ratio_sampled"]);
    assert!(
        ratio < 1.02,
        "torque between grid points at {ratio} of the limit"
    );
    for row in &rows {
        assert!(num(row, 7).abs().max(num(row, 8).abs()) <= ratio + 1e-6);
    }
}

#[test]
fn converge_json_has_a_cell_per_epsilon_and_pair() {
    let dir = tmp("cli-json-converge");
    let r = fivebar_json(&[
        "--json",
        "converge",
        "case2",
        "--eps",
        "0.25,0.2",
        "--threshold",
        "0.1",
        "--pairs",
        "0",
        "--cache",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(f(&r["threshold"]), 0.1);
    let eps: Vec<f64> = r["epsilons"].as_array().unwrap().iter().map(f).collect();
    assert_eq!(eps, vec![0.25, 0.2], "coarsest first");
    let pairs = r["pairs"].as_array().unwrap().len();
    assert_eq!(pairs, 1, "the case-study pair only");
    let rows = r["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2 * pairs, "two rows (avoiding or not) per pair");
    for row in rows {
        let cells = row["cells"].as_array().unwrap();
        assert_eq!(cells.len(), 2);
        assert!(
            cells[1]["nodes"].as_u64() > cells[0]["nodes"].as_u64(),
            "finer ε, more nodes"
        );
        for c in cells {
            // Both plans exist at these ε (the case pair keeps T = 0.1 on both roadmaps), and
            // shortening never lengthens (the shortener's guard).
            assert!(c["error"].is_null(), "{}", c["error"]);
            let len = f(&c["path_length"]);
            assert!(len <= f(&c["path_length_graph"]) + 1e-9);
        }
    }
}

#[test]
fn bench_nag_quick_json_lists_its_systems() {
    let r = fivebar_json(&["--json", "bench", "nag", "--quick"]);
    let rows = r.as_array().unwrap();
    let names: Vec<&str> = rows.iter().map(|x| x["name"].as_str().unwrap()).collect();
    for want in ["katsura8", "cyclic6", "fivebar_endpoint", "fivebar_segment"] {
        assert!(names.contains(&want), "{names:?} lacks {want}");
    }
    for x in rows {
        assert!(f(&x["paths_per_s_all"]) > 0.0 && x["threads"].as_u64().unwrap() >= 1);
        let name = x["name"].as_str().unwrap();
        if name == "fivebar_endpoint" {
            assert_eq!(x["paths"], 24);
        }
        if name == "fivebar_segment" {
            assert_eq!(x["paths"], 36);
        }
    }
}

#[cfg(feature = "gui")]
#[test]
fn render_and_animate_json_name_the_files_they_wrote() {
    let dir = tmp("cli-json-render");
    let png = dir.join("ws.png");
    let r = fivebar_json(&[
        "--json",
        "render",
        "case2",
        "--view",
        "workspace",
        "--width",
        "320",
        "--height",
        "240",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(
        (r["width"].as_u64(), r["height"].as_u64()),
        (Some(320), Some(240))
    );
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (320, 240));
    assert!(r["points"].as_u64().unwrap() > 0);

    let gif = dir.join("path.gif");
    let cache = dir.join("cache");
    let a = fivebar_json(&[
        "--json",
        "animate",
        "case1",
        "--start-ik",
        "0.0,0.6,++",
        "--goal-ik",
        "0.0,0.6,--",
        "--eps",
        "0.15",
        "--threshold",
        "0",
        "--no-avoid",
        "--frames",
        "3",
        "--width",
        "240",
        "--height",
        "180",
        "--out",
        gif.to_str().unwrap(),
        "--cache",
        cache.to_str().unwrap(),
    ]);
    assert_eq!(a["frames"].as_u64(), Some(3));
    assert_eq!(a["avoid"], false);
    assert!(f(&a["path_length"]) > 0.0);
    assert_eq!(
        a["gif"].as_str().map(std::path::PathBuf::from),
        Some(gif.clone())
    );
    assert!(std::fs::metadata(&gif).unwrap().len() > 1000);
    assert!(a["frames_dir"].is_null());
}

/// A partial count (the first 200 of 345 600 paths) reports what it tracked, is not
/// certified, and its classes add up; the design it writes is the one it counted.
#[test]
fn bottleneck_count_json_of_a_partial_run() {
    let dir = tmp("cli-json-bottleneck-count");
    let design = dir.join("random-1.toml");
    let r = fivebar_json(&[
        "--json",
        "bottleneck-count",
        "--random-design",
        "1",
        "--paths",
        "200",
        "--write-design",
        design.to_str().unwrap(),
    ]);
    let c = &r["count"];
    assert_eq!(c["bezout"].as_u64(), Some(345_600), "{c}");
    assert_eq!(c["tracked"].as_u64(), Some(200), "{c}");
    assert_eq!(c["certified"], false, "a partial count is never certified");
    assert_eq!(r["options"]["max_paths"].as_u64(), Some(200));
    let classes: u64 = [
        "nonsingular",
        "duplicate_endpoints",
        "singular",
        "at_infinity",
        "failed",
    ]
    .iter()
    .map(|k| c[*k].as_u64().unwrap())
    .sum();
    assert_eq!(classes, 200, "{c}");
    assert!(
        c["at_infinity"].as_u64().unwrap() > 100,
        "most paths of the Bézout count go to infinity (341 906 of 345 600): {c}"
    );
    let info = fivebar_json(&["--json", "info", design.to_str().unwrap()]);
    let dims: Vec<f64> = r["dimensions"].as_array().unwrap().iter().map(f).collect();
    let p = &info["params"];
    let from_file: Vec<f64> = ["a_x", "a_y", "b_x", "b_y", "l1", "l2", "l3", "l4", "p", "q"]
        .iter()
        .map(|k| f(&p[*k]))
        .collect();
    assert_eq!(dims, from_file);
}

#[cfg(feature = "gui")]
#[test]
fn bench_render_quick_json_has_its_sizes_and_times() {
    let r = fivebar_json(&["--json", "bench", "render", "--quick"]);
    assert_eq!(r["quick"], true);
    assert_eq!(r["splats"].as_u64(), Some(10_000));
    assert_eq!(
        (r["width"].as_u64(), r["height"].as_u64()),
        (Some(640), Some(400))
    );
    assert_eq!(r["gif_frames"].as_u64(), Some(6));
    assert!(r["adapter"].as_str().is_some_and(|a| !a.is_empty()));
    for k in [
        "manifold_ms_per_frame",
        "composite_ms_per_frame",
        "gif_render_ms",
    ] {
        assert!(f(&r[k]) > 0.0, "{k}: {}", r[k]);
    }
    assert!(
        f(&r["gif_s"]) * 1e3 >= f(&r["gif_render_ms"]),
        "the GIF's time includes its render"
    );
}
