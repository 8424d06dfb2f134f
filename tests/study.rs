//! Design studies: the study file's validation, the runner's files (identical on 1 and 2
//! threads, resumed after an interruption, a damaged file computed again), a design that does
//! not assemble recorded and the study going on, status and collect, and the shipped examples.

mod common;

use std::path::{Path, PathBuf};

use common::cli::fivebar;
use fivebar::progress::Control;
use fivebar::study::runner::{collect, prepare_folder, result_path, run_designs, status};
use fivebar::study::{Study, StudyError};

fn study(text: &str) -> Result<Study, StudyError> {
    Study::from_toml_str(text, Path::new("."))
}

const SMALL: &str = r#"
[study]
name = "small"
base = "case1"
[vary]
l1 = [0.49, 2.0]
l2 = [0.33, 0.37]
[sampling]
plan = "grid"
points = 2
[settings]
epsilon = 0.15
topology_grid = 100
[measures]
compute = ["workspace_area", "roadmap"]
"#;

fn out_dir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::remove_dir_all(&d).ok();
    d
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir.join("results"))
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

fn run_on(threads: usize, s: &Study, dir: &Path) -> fivebar::study::RunSummary {
    prepare_folder(s, dir).unwrap();
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| run_designs(s, dir, 0..s.len(), &Control::default(), &|_| {}))
        .unwrap()
}

#[test]
fn bad_study_files_get_specific_errors() {
    let cases: [(&str, &str, &str); 10] = [
        (
            "l1 = [0.4, 0.5]",
            "l9 = [0.4, 0.5]",
            "unknown dimension `l9`",
        ),
        (
            "l1 = [0.4, 0.5]",
            "l1 = [-0.5, 0.4]",
            "l1 = [-0.5, 0.4]: the lower bound -0.5 is not a length",
        ),
        ("l1 = [0.4, 0.5]", "l1 = [0.5, 0.5]", "is empty"),
        ("l1 = [0.4, 0.5]", "l1 = [0.4]", "range [lo, hi]"),
        ("points = 3", "points = 0", "points ≥ 1"),
        (
            "compute = [\"roadmap\"]",
            "compute = [\"rodmap\"]",
            "rodmap",
        ),
        (
            "compute = [\"roadmap\"]",
            "compute = [\"plan\"]",
            "needs a [plan] table",
        ),
        (
            "epsilon = 0.15",
            "epsilon = 0.15\nfactor = 0.5",
            "both epsilon and factor",
        ),
        ("epsilon = 0.15", "epsilon = -1.0", "must be finite and > 0"),
        (
            "base = \"case1\"",
            "base = \"case9\"",
            "base design `case9`",
        ),
    ];
    let good = r#"
[study]
name = "t"
base = "case1"
[vary]
l1 = [0.4, 0.5]
[sampling]
plan = "grid"
points = 3
[settings]
epsilon = 0.15
[measures]
compute = ["roadmap"]
"#;
    assert_eq!(study(good).unwrap().len(), 3);
    for (from, to, message) in cases {
        let text = good.replace(from, to);
        let e = study(&text).expect_err(to).to_string();
        assert!(e.contains(message), "{to}: `{e}` lacks `{message}`");
    }
    let plan = good.replace("compute = [\"roadmap\"]", "compute = [\"plan\"]")
        + "[plan]\nstart = { x = 0.0, y = 0.3, mode = \"++\" }\ngoal = { x = 0.0, y = 0.3, mode = \"+x\" }\n";
    assert!(
        study(&plan)
            .unwrap_err()
            .to_string()
            .contains("`+x` is not one of")
    );
    let big = good.replace("points = 3", "points = 2001");
    let s = study(&big).unwrap();
    assert!(matches!(
        s.check_size(false),
        Err(StudyError::TooLarge { designs: 2001, .. })
    ));
    assert!(s.check_size(true).is_ok());
    let e = Study::load(Path::new("/no/such/study.toml")).unwrap_err();
    assert!(e.to_string().contains("/no/such/study.toml"), "{e}");
}

#[test]
fn runs_are_identical_on_any_thread_count_resume_and_record_failures() {
    let s = study(SMALL).unwrap();
    assert_eq!(s.len(), 4);
    let (one, two) = (out_dir("study-1-thread"), out_dir("study-2-threads"));
    let a = run_on(1, &s, &one);
    assert_eq!((a.designs, a.computed, a.already_done), (4, 4, 0));
    // l1 = 2.0 cannot assemble (|CD| ≥ l1 − l3 − |AB| = 1.55 > l2 + l4 ≈ 0.76): recorded,
    // and the study went on.
    assert_eq!(a.failed, 2);
    run_on(2, &s, &two);
    assert_eq!(
        files(&one),
        files(&two),
        "results differ between 1 and 2 threads"
    );

    // A rerun computes nothing; a lost and a damaged file are computed again, to the same bytes.
    let again = run_on(2, &s, &two);
    assert_eq!((again.computed, again.already_done), (0, 4));
    let keys: Vec<u64> = (0..4).map(|i| s.result_key(&s.design(i).params)).collect();
    std::fs::remove_file(result_path(&two, keys[1])).unwrap();
    std::fs::write(result_path(&two, keys[3]), b"{ not json").unwrap();
    let st = status(&two).unwrap();
    assert_eq!(
        (st.done, st.missing, st.first_missing.clone()),
        (2, 2, vec![1, 3])
    );
    let resumed = run_on(2, &s, &two);
    assert_eq!((resumed.computed, resumed.already_done), (2, 2));
    assert_eq!(files(&one), files(&two));

    // The folder holds this study only.
    let other = study(&SMALL.replace("points = 2", "points = 3")).unwrap();
    assert!(matches!(
        prepare_folder(&other, &two),
        Err(StudyError::OtherStudy(_))
    ));

    let c = collect(&two).unwrap();
    assert_eq!(
        (c.status.done, c.status.failed, c.status.missing),
        (4, 2, 0)
    );
    let lines: Vec<&str> = c.csv.lines().collect();
    assert_eq!(lines.len(), 5, "{}", c.csv);
    let header: Vec<&str> = lines[0].split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for row in &lines[1..] {
        let f: Vec<&str> = row.split(',').collect();
        let l1: f64 = f[col("l1")].parse().unwrap();
        if l1 > 1.0 {
            assert_eq!(f[col("assemblable")], "0");
            assert!(row.contains("design: "), "{row}");
            assert_eq!(f[col("nodes")], "");
        } else {
            assert_eq!(f[col("assemblable")], "1");
            assert!(f[col("nodes")].parse::<usize>().unwrap() > 100);
            let area: f64 = f[col("workspace_area")].parse().unwrap();
            assert!(area > 0.1 && area < 4.0, "workspace area {area}");
            // The exact topology's io modes of a Case 1 neighbour: at least the two input
            // modes' worth, each split by the output singularities.
            assert!(f[col("io_modes_exact")].parse::<usize>().unwrap() >= 2);
        }
    }

    // The plot (`fivebar study plot` and the app's window): the two designs without nodes
    // are left out, and each point names its row of the results; an unknown column is named.
    #[cfg(feature = "gui")]
    {
        let base = *s.base.params();
        let (plot, rows) =
            fivebar::render::views::study_plot_of(&c, &base, ["l1", "nodes", "io_modes"], Some(3))
                .unwrap();
        assert_eq!(rows.len(), 2, "{rows:?}");
        assert_eq!(plot.points.len(), 2);
        for (point, &row) in plot.points.iter().zip(&rows) {
            let r = &c.results[row].1;
            assert_eq!(
                point.0,
                [r.column("l1").unwrap(), r.column("nodes").unwrap()]
            );
        }
        assert_eq!(plot.selected, rows.iter().position(|&r| r == 3));
        let err =
            fivebar::render::views::study_plot_of(&c, &base, ["l1", "nodez", "io_modes"], None)
                .unwrap_err();
        assert!(
            err.to_string().starts_with("y `nodez` is not a column"),
            "{err}"
        );
    }
}

/// The workspace area per working mode against an independent count: Monte-Carlo IK over a
/// box that holds the workspace.
#[test]
fn workspace_areas_agree_with_monte_carlo_ik() {
    let area = |grid: usize| {
        let text = SMALL
            .replace("l1 = [0.49, 2.0]", "l1 = [0.46, 0.47]")
            .replace("topology_grid = 100", &format!("topology_grid = {grid}"))
            .replace("[\"workspace_area\", \"roadmap\"]", "[\"workspace_area\"]");
        let s = study(&text).unwrap();
        let (r, _) =
            fivebar::study::measures::measure_design(&s, &s.design(0).params, &Control::default())
                .unwrap();
        r.workspace.unwrap()
    };
    let fine = area(800);
    // An independent count: Monte-Carlo IK over the box |P − A| ≤ l1 + |CP| (which holds the
    // workspace), 400 000 seeded points; each working mode's area is the box's area times the
    // fraction of points it reaches.
    let s = study(&SMALL.replace("l1 = [0.49, 2.0]", "l1 = [0.46, 0.47]")).unwrap();
    let design = fivebar::model::Design::new("mc", s.design(0).params).unwrap();
    let p = *design.params();
    let reach = p.l1 + p.p.hypot(p.q);
    let box_area = (2.0 * reach) * (2.0 * reach);
    let n = 400_000;
    let mut rng = common::Rng::new(7);
    let mut hits = [0usize; 4];
    let mut any = 0usize;
    for _ in 0..n {
        let (x, y) = (
            p.a_x + rng.uniform(-reach, reach),
            p.a_y + rng.uniform(-reach, reach),
        );
        if let Ok(sols) = design.inverse_kinematics(x, y) {
            any += 1;
            for sol in sols {
                let k = match (sol.left > 0, sol.right > 0) {
                    (true, true) => 0,
                    (true, false) => 1,
                    (false, true) => 2,
                    (false, false) => 3,
                };
                hits[k] += 1;
            }
        }
    }
    // Four standard errors of the binomial count, and the grid's boundary cells: at 800² a
    // cell is h = 2·reach/800 wide, and a boundary of length ≲ 4π·reach straddles ~ its
    // length / h cells, each off by at most half its area on average.
    let h = 2.0 * reach / 800.0;
    let boundary = 0.5 * 4.0 * std::f64::consts::PI * reach * h;
    let check = |what: &str, grid: f64, count: usize| {
        let frac = count as f64 / n as f64;
        let mc = box_area * frac;
        let se = box_area * (frac * (1.0 - frac) / n as f64).sqrt();
        assert!(grid > 0.0, "{what}: nothing reachable");
        assert!(
            (grid - mc).abs() <= 4.0 * se + boundary,
            "{what}: grid {grid}, Monte-Carlo {mc} ± {se} (boundary {boundary})"
        );
    };
    for (k, (&grid, &count)) in fine.area_per_working_mode.iter().zip(&hits).enumerate() {
        check(&format!("working mode {k}"), grid, count);
    }

    check("reachable", fine.area_reachable, any);
    let sum: f64 = fine.area_per_output_mode.iter().sum();
    let all: f64 = fine.area_per_working_mode.iter().sum();
    assert!(
        sum <= all * (1.0 + 1e-12) && sum >= 0.95 * all,
        "{sum} of {all}"
    );
}

#[test]
fn the_shipped_studies_are_valid_and_their_first_design_runs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/studies");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let path = e.unwrap().path();
        let s = Study::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(!s.is_empty());
        n += 1;
    }
    assert!(n >= 2);
    let s = Study::load(&dir.join("case1-links.toml")).unwrap();
    // Design 4 is the middle of the 3 × 3 grid, next to Case 1 itself.
    let (r, _) =
        fivebar::study::measures::measure_design(&s, &s.design(4).params, &Control::default())
            .unwrap();
    assert!(r.errors.is_empty(), "{:?}", r.errors);
    let plan = r.plan.unwrap();
    assert!(
        plan.error_avoiding.is_none() && plan.error_free.is_none(),
        "{plan:?}"
    );
    // Both working-mode signs flip at one workspace point: both paths cross ACP and BDF; the
    // one that avoids I keeps T by its exact clearance, and is no shorter than the free one.
    assert!(plan.output_crossings_avoiding.unwrap() >= 2);
    assert!(plan.output_crossings_free.unwrap() >= 2);
    let clearance = plan.min_clearance_avoiding.unwrap();
    assert!(
        clearance >= r.roadmap.as_ref().unwrap().threshold,
        "{plan:?}"
    );
    assert_eq!(plan.failed_paths_avoiding, Some(0));
    // The switch is timed under the default motors, at most at the torque limit.
    assert!(plan.timing_errors.is_empty(), "{:?}", plan.timing_errors);
    let t = plan.switch_time_avoiding.unwrap();
    assert!(t > 0.0 && t.is_finite(), "{t}");
    assert!(
        plan.peak_torque_avoiding.unwrap()
            <= fivebar::dynamics::mass_model::DEFAULT_MAX_TORQUE * (1.0 + 1e-9)
    );
    assert!(plan.switch_time_free.is_some());
    let tests_study = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/studies/slurm-small.toml");
    assert_eq!(Study::load(&tests_study).unwrap().len(), 6);
}

/// The CLI end to end on a tiny study: run, a rerun, status, collect and a plot with a
/// column that does not exist, each with `--json` parsed.
#[test]
fn the_study_commands_print_their_json() {
    let dir = out_dir("study-cli");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("tiny.toml");
    std::fs::write(
        &file,
        SMALL
            .replace("l1 = [0.49, 2.0]", "l1 = [0.45, 0.48]")
            .replace("[\"workspace_area\", \"roadmap\"]", "[\"workspace_area\"]"),
    )
    .unwrap();
    let out = dir.join("out");
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    let json = |s: &str| serde_json::from_str::<serde_json::Value>(s).unwrap();
    let (ok, stdout, stderr) = fivebar(&["--json", "study", "run", f, "--out", o]);
    assert!(ok, "{stderr}");
    assert_eq!(json(&stdout)["computed"], 4);
    let (ok, stdout, _) = fivebar(&["--json", "study", "run", f, "--out", o]);
    assert!(ok);
    assert_eq!(json(&stdout)["already_done"], 4);
    let (ok, stdout, _) = fivebar(&["--json", "study", "status", o]);
    assert!(ok);
    assert_eq!(
        (
            json(&stdout)["done"].clone(),
            json(&stdout)["missing"].clone()
        ),
        (4.into(), 0.into())
    );
    let (ok, stdout, _) = fivebar(&["--json", "study", "collect", o]);
    assert!(ok);
    let c = json(&stdout);
    assert!(
        c["columns"]
            .as_array()
            .unwrap()
            .iter()
            .any(|col| col["column"] == "workspace_area")
    );
    assert_eq!(
        std::fs::read_to_string(out.join("study.csv"))
            .unwrap()
            .lines()
            .count(),
        5
    );
    // Task 2 of chunks of 2 is past the 4 designs; a missing folder is not a study.
    let (ok, _, stderr) = fivebar(&[
        "study", "task", f, "--out", o, "--index", "2", "--chunk", "2",
    ]);
    assert!(
        !ok && stderr.contains("past the study's 4 designs"),
        "{stderr}"
    );
    let (ok, _, stderr) = fivebar(&["study", "status", "/no/such/folder"]);
    assert!(!ok && stderr.contains("not a study folder"), "{stderr}");
    if cfg!(feature = "gui") {
        let png = dir.join("p.png");
        let (ok, _, stderr) = fivebar(&[
            "study",
            "plot",
            o,
            "--color",
            "nodez",
            "--out",
            png.to_str().unwrap(),
        ]);
        assert!(
            !ok && stderr.contains("`nodez` is not a column"),
            "{stderr}"
        );
        let (ok, stdout, stderr) = fivebar(&[
            "--json",
            "study",
            "plot",
            o,
            "--color",
            "workspace_area",
            "--width",
            "300",
            "--height",
            "240",
            "--out",
            png.to_str().unwrap(),
        ]);
        assert!(ok, "{stderr}");
        let p = json(&stdout);
        assert_eq!(
            (p["designs"].clone(), p["with_value"].clone()),
            (4.into(), 4.into())
        );
        assert_eq!(p["color"], "workspace_area");
        assert_eq!(p["out"].as_str().map(PathBuf::from), Some(png.clone()));
        let img = image::open(&png).unwrap().to_rgba8();
        assert_eq!(img.dimensions(), (300, 240));
    }
}
