//! Renderer tests on the software adapter: snapshots of each view of a small built-in scene,
//! determinism, geometry checks that do not depend on stored images, and bad input.
#![cfg(feature = "gui")]

mod common;

use common::snapshot::{check_snapshot, diff_images};
use fivebar::model::{Config, Design};
use fivebar::render::coloring::by_working_mode;
use fivebar::render::views::compose;
use fivebar::render::{AdapterChoice, Gpu, Renderer, Scene, ScenePath, View, palette};

fn renderer() -> Renderer {
    let gpu = Gpu::headless(AdapterChoice::Software)
        .unwrap_or_else(|e| panic!("the render tests need a software adapter (lavapipe): {e}"));
    Renderer::new(gpu)
}

fn backend(r: &Renderer) -> String {
    format!("{:?}", r.gpu().adapter_info.backend).to_lowercase()
}

/// A small scene: Case 2, a coarse FK grid, a straight chord of IK configurations as a
/// "path" (only drawn, not planned) and a marker.
fn small_scene() -> Scene {
    let design = Design::builtin("case2").unwrap();
    let mut scene = Scene::new(&design);
    let pts = Scene::fk_grid_points(&design, 36);
    let (colors, legend) = by_working_mode(&design, &pts);
    scene.set_points(pts, colors, legend);
    let path: Vec<Config> = (0..=20)
        .filter_map(|k| {
            let t = k as f64 / 20.0;
            let sols = design.inverse_kinematics(-1.0 + 1.8 * t, -0.7).ok()?;
            Some(sols[0].config)
        })
        .collect();
    assert!(path.len() > 10, "the chord lies in the workspace");
    scene.marker = Some(path[path.len() / 2]);
    scene.paths.push(ScenePath {
        configs: path,
        color: palette::PATH,
        label: "test chord".into(),
        ellipses: true,
        point_colors: Vec::new(),
    });
    scene
}

#[test]
fn each_view_matches_its_snapshot() {
    let mut r = renderer();
    let scene = small_scene();
    let backend = backend(&r);
    let mut failures = Vec::new();
    for (name, view) in [
        ("manifold", View::Manifold),
        ("workspace", View::Workspace),
        ("input", View::Input),
        ("mechanism", View::Mechanism),
        ("all", View::All),
    ] {
        let (w, h) = if view == View::All {
            (960, 640)
        } else {
            (480, 400)
        };
        let (canvas, _) = compose(&scene, view, w, h, r.atlas());
        let img = r.render_image(&canvas).unwrap();
        if let Err(e) = check_snapshot(&format!("view_{name}"), &backend, &img) {
            failures.push(format!("{name}: {e}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn frames_are_deterministic() {
    let mut r = renderer();
    let scene = small_scene();
    let (canvas, _) = compose(&scene, View::All, 640, 400, r.atlas());
    let a = r.render_image(&canvas).unwrap();
    let b = r.render_image(&canvas).unwrap();
    assert_eq!(a.as_raw(), b.as_raw());
}

#[test]
fn the_marker_is_drawn_where_the_camera_says() {
    let mut r = renderer();
    let scene = small_scene();
    let marker = scene.marker.unwrap();
    let (canvas, layout) = compose(&scene, View::All, 960, 640, r.atlas());
    let img = r.render_image(&canvas).unwrap();
    let is_marker = |px: [f32; 2]| {
        let p = img.get_pixel(px[0].round() as u32, px[1].round() as u32).0;
        p.iter()
            .zip(palette::MARKER)
            .all(|(a, b)| a.abs_diff(b) <= 10)
    };
    let ws = layout.workspace.unwrap().to_px([marker.z[0], marker.z[1]]);
    assert!(is_marker(ws), "workspace marker at {ws:?}");
    let inp = layout
        .input
        .unwrap()
        .to_px([marker.phi_rad(), marker.psi_rad()]);
    assert!(is_marker(inp), "input marker at {inp:?}");
    let p = scene.design.joints(&marker).p;
    let mech = layout.mechanism.unwrap().to_px(p);
    assert!(is_marker(mech), "mechanism P at {mech:?}");
    // And far from it there is no marker colour in the workspace panel's corner.
    let corner = layout.workspace.unwrap().rect;
    assert!(!is_marker([corner.x + 3.0, corner.y + 3.0]));
}

#[test]
fn a_changed_scene_fails_the_tolerance() {
    // The tolerance must catch a visible change: move the marker.
    let mut r = renderer();
    let mut scene = small_scene();
    let (c0, _) = compose(&scene, View::Workspace, 480, 400, r.atlas());
    let a = r.render_image(&c0).unwrap();
    let path = scene.paths[0].configs.clone();
    scene.marker = Some(path[2]);
    let (c1, _) = compose(&scene, View::Workspace, 480, 400, r.atlas());
    let b = r.render_image(&c1).unwrap();
    let (n, _) = diff_images(&a, &b);
    let frac = n as f64 / (480.0 * 400.0);
    assert!(
        frac > common::snapshot::MAX_DIFFERING_FRACTION,
        "only {n} pixels changed"
    );
}

#[test]
fn bad_frame_sizes_are_errors() {
    let mut r = renderer();
    let scene = small_scene();
    for (w, h) in [(0, 100), (100, 0), (9000, 100)] {
        let (canvas, _) = compose(&scene, View::Mechanism, w, h, r.atlas());
        let e = r.render_image(&canvas).unwrap_err();
        assert!(e.to_string().contains("invalid"), "{e}");
    }
}

/// `fivebar tour`: one picture per stage, in the method's order, each titled with its stage
/// and numbers, and a GIF with a frame per stage.
#[test]
fn tour_writes_every_stage_and_a_gif() {
    let dir = std::env::temp_dir().join(format!("fivebar-tour-{}", std::process::id()));
    let cache = dir.join("cache");
    let v = common::cli::fivebar_json(&[
        "tour",
        "case2",
        "--eps",
        "0.45",
        "--threshold",
        "0.2",
        "--width",
        "640",
        "--height",
        "400",
        "--json",
        "--out",
        dir.to_str().unwrap(),
        "--cache",
        cache.to_str().unwrap(),
    ]);
    let stages = v["stages"].as_array().unwrap();
    assert_eq!(stages.len(), fivebar::render::stages::Stage::ALL.len());
    for (k, s) in stages.iter().enumerate() {
        let caption = s["caption"].as_str().unwrap();
        assert!(
            caption.starts_with(&format!("case2: stage {}/8: ", k + 1)),
            "{caption}"
        );
        let img = image::open(s["png"].as_str().unwrap()).unwrap();
        assert_eq!((img.width(), img.height()), (640, 400));
    }
    assert!(
        stages[3]["caption"]
            .as_str()
            .unwrap()
            .contains("T = 0.2000")
    );
    // What the pictures must show: the pruned stage adds the pruned edges (red) to the radius
    // graph's picture, and the last stage adds the path (near-black ink) to the modes'.
    let count = |k: usize, keep: &dyn Fn([u8; 3]) -> bool| {
        let img = image::open(stages[k]["png"].as_str().unwrap())
            .unwrap()
            .to_rgb8();
        img.pixels().filter(|p| keep([p[0], p[1], p[2]])).count()
    };
    let reddish = |[r, g, b]: [u8; 3]| r as i32 > g as i32 + 40 && r as i32 > b as i32 + 40;
    let ink = |[r, g, b]: [u8; 3]| r < 50 && g < 50 && b < 50;
    let (graph_red, pruned_red) = (count(1, &reddish), count(3, &reddish));
    assert!(
        pruned_red > graph_red + 500,
        "pruned edges: {pruned_red} reddish pixels against the graph's {graph_red}"
    );
    let (modes_ink, path_ink) = (count(6, &ink), count(7, &ink));
    assert!(
        path_ink > modes_ink + 200,
        "the path: {path_ink} ink pixels against the modes picture's {modes_ink}"
    );
    let gif = std::fs::File::open(v["gif"].as_str().unwrap()).unwrap();
    use image::AnimationDecoder;
    let frames = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(gif))
        .unwrap()
        .into_frames()
        .collect_frames()
        .unwrap();
    assert_eq!(frames.len(), stages.len());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A canvas kept on the device: re-uploading only the chrome and cameras (same data key)
/// after a turn of the 3D view draws exactly what a full upload of the turned scene draws,
/// and a new key or a changed batch shape writes the data again.
#[test]
fn a_kept_canvas_draws_a_turned_view_like_a_full_upload() {
    use fivebar::render::GpuCanvas;
    let mut r = renderer();
    let mut scene = small_scene();
    let mut kept = GpuCanvas::new(&r.gpu().device);
    let draw = |r: &mut Renderer, kept: &GpuCanvas| {
        let mut encoder = r.gpu().device.create_command_encoder(&Default::default());
        r.draw(kept, &mut encoder).unwrap();
        r.gpu().queue.submit([encoder.finish()]);
        r.read_back().unwrap()
    };
    let (canvas, _) = compose(&scene, View::All, 480, 360, r.atlas());
    r.upload(&canvas, &mut kept, Some(7)).unwrap();
    let first = draw(&mut r, &kept);
    assert_eq!(first, r.render_image(&canvas).unwrap(), "kept = one-shot");
    assert_eq!(kept.counts().data, 1);

    scene.orbit.yaw_rad += 0.6;
    let (turned, _) = compose(&scene, View::All, 480, 360, r.atlas());
    r.upload(&turned, &mut kept, Some(7)).unwrap();
    assert_eq!(kept.counts().data, 1, "the data stayed on the device");
    assert_eq!(kept.counts().chrome_only, 1);
    let kept_img = draw(&mut r, &kept);
    let full_img = r.render_image(&turned).unwrap();
    assert_eq!(kept_img, full_img, "chrome-only upload = full upload");
    let (moved, _) = diff_images(&kept_img, &first);
    assert!(
        moved > 1000,
        "the turn changed the picture ({moved} pixels)"
    );

    // Another key writes the data; so does the same key with fewer points (other shape).
    r.upload(&turned, &mut kept, Some(8)).unwrap();
    assert_eq!(kept.counts().data, 2);
    let mut fewer = scene.clone();
    let n = fewer.points.len() / 2;
    let (p, c) = (fewer.points[..n].to_vec(), fewer.point_colors[..n].to_vec());
    let legend = fewer.legend.clone();
    fewer.set_points(p, c, legend);
    let (fewer_canvas, _) = compose(&fewer, View::All, 480, 360, r.atlas());
    r.upload(&fewer_canvas, &mut kept, Some(8)).unwrap();
    assert_eq!(kept.counts().data, 3, "a new batch shape writes the data");
    assert_eq!(draw(&mut r, &kept), r.render_image(&fewer_canvas).unwrap());
}
