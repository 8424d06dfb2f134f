//! The `fivebar` binary: JSON schemas and error handling, as a user meets them.

mod common;

use serde_json::Value;

use common::cli::{fivebar, fivebar_json as json};

/// Every configuration object carries the documented fields.
fn assert_configuration_schema(c: &Value) {
    let z = c["z"].as_array().expect("z");
    assert_eq!(z.len(), 6);
    for key in [
        "phi",
        "psi",
        "x",
        "y",
        "g",
        "output_acp",
        "output_bdf",
        "input_cdf",
        "residual",
    ] {
        assert!(c[key].is_number(), "missing number `{key}` in {c}");
    }
    assert_eq!(c["x"], z[0]);
    assert_eq!(c["y"], z[1]);
    let e = &c["ellipse"];
    assert!(e.is_null() || (e["semi_major"].is_number() && e["major_axis_angle_rad"].is_number()));
}

#[test]
fn fk_json_has_two_branches_on_c() {
    let v = json(&["fk", "case1", "--phi", "1.0", "--psi", "2.0", "--json"]);
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 2);
    for s in sols {
        assert_configuration_schema(&s["configuration"]);
        assert!(s["configuration"]["residual"].as_f64().unwrap() < 1e-12);
        // The branch label is the sign of g.
        let g = s["configuration"]["g"].as_f64().unwrap();
        assert_eq!(s["branch"].as_i64().unwrap(), g.signum() as i64);
    }
}

#[test]
fn ik_json_round_trips_through_fk() {
    // Take an FK point, ask IK for it, and find the same inputs among the working modes.
    let fk = json(&["fk", "case2", "--phi", "-1.2", "--psi", "-0.4", "--json"]);
    let c = &fk["solutions"][0]["configuration"];
    let (x, y) = (c["x"].as_f64().unwrap(), c["y"].as_f64().unwrap());
    let ik = json(&[
        "ik",
        "case2",
        "--x",
        &x.to_string(),
        "--y",
        &y.to_string(),
        "--json",
    ]);
    let sols = ik["solutions"].as_array().unwrap();
    assert!(!sols.is_empty() && sols.len() <= 4);
    let best = sols
        .iter()
        .map(|s| {
            let d = &s["configuration"];
            (d["phi"].as_f64().unwrap() - c["phi"].as_f64().unwrap()).abs()
                + (d["psi"].as_f64().unwrap() - c["psi"].as_f64().unwrap()).abs()
        })
        .fold(f64::INFINITY, f64::min);
    assert!(best < 1e-9, "{best}");
    for s in sols {
        assert_configuration_schema(&s["configuration"]);
        assert!(s["left"].is_i64() && s["right"].is_i64());
    }
}

#[test]
fn info_json_describes_the_system() {
    let v = json(&["info", "case1", "--json"]);
    assert_eq!(v["name"], "case1");
    assert_eq!(v["params"]["l4"], 0.411);
    let polys = v["polynomials"].as_array().unwrap();
    let names: Vec<&str> = polys.iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["F1", "F2", "F3", "F4", "g"]);
    assert!(polys.iter().all(|p| p["degree"] == 2));
}

#[test]
fn design_files_load_and_errors_are_plain() {
    let dir = std::env::temp_dir().join(format!("fivebar-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.toml");
    std::fs::write(
        &good,
        "a_x = 0\na_y = 0\nb_x = 1\nb_y = 0\nl1 = 1\nl2 = 1\nl3 = 1\nl4 = 1\np = 0.5\nq = 0.2\n",
    )
    .unwrap();
    let (ok, out, _) = fivebar(&["info", good.to_str().unwrap()]);
    assert!(ok && out.contains("F2"));

    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "a_x = 0\na_y = 0\nb_x = 1\nb_y = 0\nl1 = -1\nl2 = 1\nl3 = 1\nl4 = 1\np = 0.5\nq = 0\n",
    )
    .unwrap();
    let (ok, _, err) = fivebar(&["info", bad.to_str().unwrap()]);
    assert!(!ok);
    assert!(err.contains("`l1` must be positive"), "{err}");

    let (ok, _, err) = fivebar(&["info", "/nonexistent/x.toml"]);
    assert!(!ok && err.contains("cannot read design file"), "{err}");
    let (ok, _, err) = fivebar(&["info", "case7"]);
    assert!(!ok && err.contains("built-in"), "{err}");
    let (ok, _, err) = fivebar(&["ik", "case1", "--x", "5", "--y", "5"]);
    assert!(!ok && err.contains("out of reach"), "{err}");
    let (ok, _, err) = fivebar(&["fk", "case1", "--phi", "NaN", "--psi", "0"]);
    assert!(!ok && err.contains("not finite"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `time` refuses a bad `[dynamics]` table or motor limit by name, before any roadmap is
/// built (the cache folder stays empty).
#[test]
fn time_refuses_bad_dynamics_and_limits_at_once() {
    let dir = std::env::temp_dir().join(format!("fivebar-cli-time-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cache = dir.join("cache");
    let base =
        "a_x = 0\na_y = 0\nb_x = 1\nb_y = 0\nl1 = 1\nl2 = 1\nl3 = 1\nl4 = 1\np = 0.5\nq = 0.2\n";
    let ends = ["--start-fk", "0.3,0.2,+", "--goal-fk", "0.5,0.1,+"];
    for (table, names) in [
        ("[dynamics]\npayload_mass = -1.0\n", "payload_mass"),
        ("[dynamics]\nmass = 1.0\n", "unknown key `mass`"),
        ("[dynamics.motors]\nmax_torque = 0\n", "max_torque"),
        ("[dynamics.link_cf]\ninertia = nan\n", "not a finite number"),
        ("dynamics = 3\n", "a table"),
    ] {
        let file = dir.join("design.toml");
        std::fs::write(&file, format!("{base}{table}")).unwrap();
        let mut args = vec![
            "time",
            file.to_str().unwrap(),
            "--cache",
            cache.to_str().unwrap(),
        ];
        args.extend(ends);
        let (ok, _, err) = fivebar(&args);
        assert!(!ok && err.contains(names), "{table}: {err}");
    }
    let file = dir.join("design.toml");
    std::fs::write(&file, base).unwrap();
    for (flag, value, names) in [
        ("--max-torque", "-1", "max_torque: must be positive"),
        ("--max-speed", "inf", "max_speed: not a finite number"),
        ("--grid", "2", "at least 3 points"),
        ("--rate", "0", "positive number of Hz"),
    ] {
        let mut args = vec![
            "time",
            file.to_str().unwrap(),
            "--cache",
            cache.to_str().unwrap(),
            flag,
            value,
        ];
        args.extend(ends);
        let (ok, _, err) = fivebar(&args);
        assert!(!ok && err.contains(names), "{flag} {value}: {err}");
    }
    assert!(
        !cache.exists() || std::fs::read_dir(&cache).unwrap().next().is_none(),
        "a roadmap was built"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `bottleneck-count` (a 40-minute homotopy) refuses bad input before it starts: no design,
/// two designs, an unknown one, an unwritable design file.
#[test]
fn bottleneck_count_refuses_bad_input_at_once() {
    let (ok, _, err) = fivebar(&["bottleneck-count"]);
    assert!(!ok && err.contains("--random-design"), "{err}");
    let (ok, _, err) = fivebar(&["bottleneck-count", "case1", "--random-design", "1"]);
    assert!(!ok && err.contains("cannot be used with"), "{err}");
    let (ok, _, err) = fivebar(&["bottleneck-count", "case7"]);
    assert!(!ok && err.contains("built-in"), "{err}");
    let (ok, _, err) = fivebar(&[
        "bottleneck-count",
        "--random-design",
        "1",
        "--write-design",
        "/nonexistent/dir/random.toml",
    ]);
    assert!(
        !ok && err.contains("writing /nonexistent/dir/random.toml"),
        "{err}"
    );
}

fn config_arg(design: &str, phi: f64, psi: f64) -> String {
    let v = json(&[
        "fk",
        design,
        "--phi",
        &phi.to_string(),
        "--psi",
        &psi.to_string(),
        "--json",
    ]);
    let z = v["solutions"][0]["configuration"]["z"]
        .as_array()
        .unwrap()
        .clone();
    z.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

#[test]
fn solve_distance_json_reports_counts_and_the_nearest_point() {
    let z = config_arg("case1", 1.0, 2.0);
    let v = json(&["solve-distance", "case1", "--point", &z, "--json"]);
    for key in [
        "paths",
        "finite",
        "nonsingular",
        "real",
        "at_infinity",
        "failed",
    ] {
        assert!(v[key].is_u64(), "missing `{key}`: {v}");
    }
    assert_eq!(v["paths"], 24);
    assert_eq!(v["failed"], 0);
    let d = v["min_distance"].as_f64().unwrap();
    let w: Vec<f64> = v["argmin"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(w.len(), 6);
    // The reported distance is the distance to the reported point.
    let p: Vec<f64> = z.split(',').map(|s| s.parse().unwrap()).collect();
    let dd = p
        .iter()
        .zip(&w)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!((dd - d).abs() < 1e-9, "{dd} vs {d}");
    // And that point is on I: on C (F = 0) with C, D, F collinear (g = 0), checked with the
    // closed-form model, not the homotopy's equations.
    let design = fivebar::model::Design::builtin("case1").unwrap();
    let on = fivebar::model::Config {
        z: w.clone().try_into().unwrap(),
    };
    let residual = design.relative_residual(&design.system(), &on);
    assert!(residual < 1e-9, "argmin off C: {residual:e}");
    let cdf = design.singularities(&on).input_cdf;
    assert!(
        cdf.abs() < 1e-9,
        "argmin not input-singular: C, D, F area {cdf:e}"
    );

    let z2 = config_arg("case1", 1.05, 1.95);
    let v = json(&[
        "solve-distance",
        "case1",
        "--point",
        &z,
        "--to",
        &z2,
        "--json",
    ]);
    assert_eq!(v["interior"]["paths"], 36);
    let t = v["t_min"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&t));
    assert!(v["min_distance"].as_f64().unwrap() <= d + 1e-12);
}

#[test]
fn solve_distance_rejects_malformed_points() {
    let (ok, _, err) = fivebar(&["solve-distance", "case1", "--point", "1,2,3"]);
    assert!(!ok && err.contains("expected 6"), "{err}");
    let (ok, _, err) = fivebar(&["solve-distance", "case1", "--point", "1,2,3,4,5,inf"]);
    assert!(!ok && err.contains("not finite"), "{err}");
}

#[test]
fn sample_writes_csv() {
    let dir = std::env::temp_dir().join(format!("fivebar-sample-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("s.csv");
    let v = json(&[
        "sample",
        "case1",
        "--eps",
        "0.1",
        "--out",
        csv.to_str().unwrap(),
        "--json",
    ]);
    let n = v["points"].as_u64().unwrap() as usize;
    assert!(n > 100);
    assert!(v["max_relative_residual"].as_f64().unwrap() < 1e-12);
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x,y,cos_phi,sin_phi,cos_psi,sin_psi"));
    assert_eq!(lines.clone().count(), n);
    let first: Vec<f64> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.parse().unwrap())
        .collect();
    assert_eq!(first.len(), 6);
    let (ok, _, err) = fivebar(&["sample", "case1", "--eps", "-1"]);
    assert!(!ok && err.contains("positive"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn build_writes_the_cache_that_plan_reads() {
    let dir = std::env::temp_dir().join(format!("fivebar-cli-cache-{}", std::process::id()));
    let cache = dir.to_str().unwrap();
    let common = ["--eps", "0.45", "--threshold", "0", "--cache", cache];
    let mut build = vec!["build", "case2"];
    build.extend(common);
    let (ok, stdout, stderr) = fivebar(&build);
    assert!(ok, "{stderr}");
    assert!(stderr.contains("saved the roadmap to"), "{stderr}");
    assert!(
        stdout
            .contains("clearance homotopies: 24 end-point and 36 line paths (the generic counts)"),
        "{stdout}"
    );
    let fk = json(&["fk", "case2", "--phi", "1.2", "--psi", "-0.5", "--json"]);
    let z = |k: usize| -> String {
        fk["solutions"][k]["configuration"]["z"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap().to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let s = z(0);
    let fk2 = json(&["fk", "case2", "--phi", "0.5", "--psi", "-0.5", "--json"]);
    let g: String = fk2["solutions"][0]["configuration"]["z"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap().to_string())
        .collect::<Vec<_>>()
        .join(",");
    let mut plan = vec![
        "plan",
        "case2",
        "--start",
        &s,
        "--goal",
        &g,
        "--no-shorten",
        "--json",
    ];
    plan.extend(common);
    let (ok, stdout, stderr) = fivebar(&plan);
    assert!(ok, "the plan failed: {stderr}");
    assert!(
        stderr.contains("loaded the roadmap from"),
        "plan rebuilt instead of loading build's file: {stderr}"
    );
    // A real pair: the path starts and ends at them, on C, no shorter than their distance.
    let v: Value = serde_json::from_str(&stdout).expect("plan JSON");
    let path = v["path"].as_array().unwrap();
    let ends = |p: &Value, z: &str| {
        let a: Vec<f64> = p
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let b: Vec<f64> = z.split(',').map(|x| x.parse().unwrap()).collect();
        a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-9)
    };
    assert!(ends(&path[0], &s) && ends(path.last().unwrap(), &g));
    let ambient = v["ambient_distance"].as_f64().unwrap();
    assert!(ambient > 0.5, "{ambient}");
    assert!(v["path_length"].as_f64().unwrap() >= ambient - 1e-9);
    // `bench plan --json` on the same cached roadmap: every pair planned or counted as failed.
    let mut bench = vec!["bench", "plan", "case2", "--pairs", "3", "--json"];
    bench.extend(common);
    let b = json(&bench);
    for side in ["avoiding", "free"] {
        let planned = b[side]["planned"].as_u64().unwrap();
        let failed = b[side]["failed"].as_array().unwrap().len() as u64;
        assert_eq!(planned + failed, 3, "{side}: {b}");
        // Order statistics of the same timings: median ≤ p95 ≤ max, and A* is part of the
        // query (its median at most the query's max).
        let q = &b[side]["query"];
        let (median, p95, max) = (
            q["median_ms"].as_f64().unwrap(),
            q["p95_ms"].as_f64().unwrap(),
            q["max_ms"].as_f64().unwrap(),
        );
        assert!(median <= p95 && p95 <= max, "{side}: {q}");
        assert!(
            b[side]["astar"]["median_ms"].as_f64().unwrap() <= max,
            "{side}: {b}"
        );
    }
    assert!(b["load_ms"].as_f64().unwrap() > 0.0 && b["file_bytes"].as_u64().unwrap() > 0);
    assert!(
        b["prepare_ms"].as_f64().unwrap() > 0.0,
        "prepared by default: {b}"
    );
    let mut plain = vec![
        "bench",
        "plan",
        "case2",
        "--pairs",
        "3",
        "--unprepared",
        "--json",
    ];
    plain.extend(common);
    let p = json(&plain);
    assert_eq!(p["prepare_ms"].as_f64(), Some(0.0), "{p}");
    assert_eq!(p["avoiding"]["planned"], b["avoiding"]["planned"]);
    // `build --json` (it always builds, then saves) parses, with consistent counts.
    let mut build_json = vec!["build", "case2", "--json"];
    build_json.extend(common);
    let r = json(&build_json);
    assert_eq!(r["nodes"], b["nodes"]);
    assert!(r["edges_pruned"].as_u64().unwrap() <= r["edges"].as_u64().unwrap());
    assert!(
        r["topology"]["input"]["exact"].as_u64().is_some(),
        "{}",
        r["topology"]
    );
    // `topology --json`: Case 2 has two input modes, the two sheets of C minus I.
    let t = json(&["topology", "case2", "--n", "200", "--json"]);
    assert_eq!(t["input"]["count"], 2, "{t}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `--json` is global: accepted before or after the command, and it changes the output of the
/// commands whose default is text into one JSON document (checked on the cheap ones; the
/// curves' points are closed-form configurations, so each is on C).
#[test]
fn json_is_global_and_every_output_parses() {
    let before = json(&["--json", "info", "case2"]);
    let after = json(&["info", "case2", "--json"]);
    assert_eq!(before, after);

    let (ok, text, _) = fivebar(&["curves", "case2", "--spacing", "0.05"]);
    assert!(ok && text.contains("input (g = 0)") && serde_json::from_str::<Value>(&text).is_err());
    let curves = json(&["curves", "case2", "--spacing", "0.05", "--json"]);
    let input = curves["input"].as_array().expect("input curves");
    assert!(!input.is_empty());
    let z = &input[0][0];
    let point = (0..6)
        .map(|k| z[k].as_f64().unwrap().to_string())
        .collect::<Vec<_>>()
        .join(",");
    // The exported system at a point of I: a Bertini file and its parts.
    let sys = json(&[
        "export-distance-system",
        "case2",
        "--point",
        &point,
        "--json",
    ]);
    assert_eq!(sys["variables"].as_array().unwrap().len(), 11);
    let text = sys["bertini_input"].as_str().unwrap();
    assert!(text.contains("variable_group w0,") && text.trim_end().ends_with("END;"));
    for f in sys["functions"].as_array().unwrap() {
        assert!(text.contains(f.as_str().unwrap()));
    }
    let (ok, plain, _) = fivebar(&["export-distance-system", "case2", "--point", &point]);
    assert!(ok);
    assert_eq!(plain, text);
}

/// `--start-ik X,Y,MODE` and `--goal-fk PHI,PSI,BRANCH` give the same plan as the six-number
/// forms of the configurations `ik` and `fk` print; a mode or branch that does not exist at
/// the point is refused with the ones that do.
#[test]
fn plan_accepts_ik_and_fk_forms_of_start_and_goal() {
    let ik = json(&["ik", "case2", "--x", "0.9", "--y", "-0.2", "--json"]);
    let sol = ik["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["left"] == -1 && s["right"] == 1)
        .expect("mode -+ reaches (0.9, -0.2)");
    let z_of = |c: &Value| {
        (0..6)
            .map(|k| c["z"][k].as_f64().unwrap().to_string())
            .collect::<Vec<_>>()
            .join(",")
    };
    let start = z_of(&sol["configuration"]);
    let fk = json(&["fk", "case2", "--phi", "-0.9", "--psi", "-1.9", "--json"]);
    let goal_sol = fk["solutions"]
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["branch"] == 1)
        .expect("branch + at (-0.9, -1.9)");
    let goal = z_of(&goal_sol["configuration"]);
    let dir = std::env::temp_dir().join(format!("fivebar-cli-forms-{}", std::process::id()));
    let cache = dir.to_str().unwrap();
    let common = [
        "--eps",
        "0.45",
        "--threshold",
        "0",
        "--no-shorten",
        "--no-avoid",
        "--cache",
        cache,
        "--json",
    ];
    let run = |ends: [&str; 4]| {
        let mut args = vec!["plan", "case2"];
        args.extend(ends);
        args.extend(common);
        json(&args)
    };
    let by_numbers = run(["--start", &start, "--goal", &goal]);
    std::fs::create_dir_all(&dir).unwrap();
    let csv_path = dir.join("trajectory.csv");
    let by_forms = {
        let mut args = vec![
            "plan",
            "case2",
            "--start-ik",
            "0.9,-0.2,-+",
            "--goal-fk",
            "-0.9,-1.9,+",
            "--trajectory",
            csv_path.to_str().unwrap(),
        ];
        args.extend(common);
        json(&args)
    };
    // The trajectory CSV follows the path: it starts at the start's P in mode -+, ends at
    // the goal's, its angles are continuous, and its mode changes are the crossings counted.
    let csv = std::fs::read_to_string(&csv_path).unwrap();
    let rows: Vec<Vec<String>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(
        csv.lines().next().unwrap(),
        "s,t,phi_rad,psi_rad,x,y,working_mode"
    );
    let f = |r: &Vec<String>, k: usize| r[k].parse::<f64>().unwrap();
    let path = by_forms["path"].as_array().unwrap();
    assert!(rows.len() >= path.len());
    let (first, last) = (&rows[0], rows.last().unwrap());
    assert!((f(first, 4) - 0.9).abs() < 1e-9 && (f(first, 5) + 0.2).abs() < 1e-9);
    assert_eq!(first[6], "-+");
    let goal_p = &path[path.len() - 1];
    assert!((f(last, 4) - goal_p[0].as_f64().unwrap()).abs() < 1e-9);
    assert!((f(last, 1) - 1.0).abs() < 1e-12);
    for w in rows.windows(2) {
        assert!((f(&w[1], 2) - f(&w[0], 2)).abs() < 0.5, "φ continuous");
        assert!(f(&w[1], 0) >= f(&w[0], 0));
    }
    // Each sign change of ACP or of BDF in the CSV's mode column is one crossing counted by
    // the plan (both densify the path at the same spacing): the counts are equal.
    let changes: usize = rows
        .windows(2)
        .map(|w| {
            let (a, b) = (w[0][6].as_bytes(), w[1][6].as_bytes());
            usize::from(a[0] != b[0]) + usize::from(a[1] != b[1])
        })
        .sum();
    let crossed = by_forms["output_crossings"]["total"].as_u64().unwrap() as usize;
    assert_eq!(changes, crossed);
    assert!(by_numbers["path_length"].as_f64().unwrap() > 0.0);
    assert!(by_numbers["path"].as_array().unwrap().len() > 2);
    assert_eq!(by_numbers["path_length"], by_forms["path_length"]);
    assert_eq!(by_numbers["path"], by_forms["path"]);

    let (ok, _, err) = fivebar(&[
        "plan",
        "case2",
        "--start-ik",
        "0.9,-0.2,+-",
        "--goal-ik",
        "-0.2,-0.9,-+",
    ]);
    assert!(!ok);
    assert!(
        err.contains("not in working mode +-") && err.contains("-+, --"),
        "{err}"
    );
    let (ok, _, err) = fivebar(&[
        "plan",
        "case2",
        "--start-fk",
        "0.4,1.0,x",
        "--goal-ik",
        "-0.2,-0.9,-+",
    ]);
    assert!(!ok && err.contains("the branch is + or -"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
