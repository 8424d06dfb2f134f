//! The real app driven through egui_kittest (wgpu harness, software adapter): load Case 2,
//! build a small roadmap, pick start and goal by clicking the workspace, plan, snapshot.
#![cfg(feature = "gui")]

mod common;

use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use fivebar::app::{FivebarApp, install_fonts};

fn click_at(h: &Harness<'_, FivebarApp>, pos: egui::Pos2) {
    h.hover_at(pos);
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: Default::default(),
        });
    }
}

/// A wgpu render state like eframe's (kittest's software-first adapter choice); the app
/// draws its views on its device and the harness renders the window with it.
fn render_state() -> egui_wgpu::RenderState {
    egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    )
}

/// The app in a 1400 × 900 window on the wgpu harness, with the shipped fonts.
fn harness<'a>(app: FivebarApp) -> Harness<'a, FivebarApp> {
    let rs = render_state();
    Harness::builder()
        .with_size(egui::Vec2::new(1400.0, 900.0))
        .with_context_setup(install_fonts)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            rs.clone(),
        ))
        .build_ui_state(
            move |ui, app: &mut FivebarApp| app.frame(ui, Some(&rs)),
            app,
        )
}

/// Press the primary button at `from`, move to `to` in `steps` equal steps (one frame each),
/// release there.
fn drag(h: &mut Harness<'_, FivebarApp>, from: egui::Pos2, to: egui::Pos2, steps: usize) {
    h.hover_at(from);
    h.run_steps(1);
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: Default::default(),
    };
    h.event(button(from, true));
    h.run_steps(1);
    for k in 1..=steps {
        let t = k as f32 / steps as f32;
        h.event(egui::Event::PointerMoved(from + (to - from) * t));
        h.run_steps(1);
    }
    h.event(button(to, false));
    h.run_steps(2);
}

fn show_picture(h: &mut Harness<'_, FivebarApp>) {
    // The picture is drawn on the harness's own device in the frame that finds it stale.
    h.run_steps(2);
    assert!(h.state().picture_is_current(), "no picture");
}

#[test]
fn pick_start_and_goal_by_clicks_plan_and_snapshot() {
    let mut app = FivebarApp::new("case2").unwrap();
    // A coarse roadmap keeps the test short: ε = 0.45, and T = 0 keeps every edge without
    // edge solves (node clearances are still computed, 24 paths each).
    app.panels.roadmap.eps_text = "0.45".into();
    app.panels.roadmap.threshold_text = "0".into();
    let cache = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/test-cache/app");
    let _ = std::fs::remove_dir_all(&cache);
    app.shared.cache_dir = cache;
    let rs = render_state();
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(1400.0, 900.0))
        .with_context_setup(|ctx| {
            install_fonts(ctx);
            ctx.set_theme(egui::Theme::Light);
        })
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            rs.clone(),
        ))
        .build_ui_state(
            move |ui, app: &mut FivebarApp| app.frame(ui, Some(&rs)),
            app,
        );
    show_picture(&mut h);

    // Clicking outside the workspace says why.
    let rect = h.state().picture_rect().expect("picture shown");
    let ws = h.state().layout().workspace.expect("workspace view");
    let to_screen = |p: [f64; 2]| {
        let px = ws.to_px(p);
        egui::pos2(rect.min.x + px[0], rect.min.y + px[1])
    };
    // The top-right corner of the workspace plot is outside the workspace (an annulus).
    let corner = ws.from_px([ws.rect.x + ws.rect.w - 4.0, ws.rect.y + 4.0]);
    click_at(&h, to_screen(corner));
    h.run_steps(2);
    assert!(
        h.state()
            .shared
            .status
            .last()
            .unwrap()
            .contains("outside the workspace"),
        "{:?}",
        h.state().shared.status.last()
    );

    h.get_by_label("Build roadmap").click();
    h.run_steps(2);
    h.state_mut().wait_for_jobs(Duration::from_secs(600));
    assert!(h.state().has_roadmap(), "{:?}", h.state().shared.status);
    show_picture(&mut h);

    // Start: the first IK solution at one workspace point; goal: the second at another.
    let rect = h.state().picture_rect().unwrap();
    let ws = h.state().layout().workspace.unwrap();
    let to_screen = |p: [f64; 2]| {
        let px = ws.to_px(p);
        egui::pos2(rect.min.x + px[0], rect.min.y + px[1])
    };
    click_at(&h, to_screen([-0.2, -0.9]));
    h.run_steps(2);
    h.get_by_label("start 1").click();
    h.run_steps(1);
    click_at(&h, to_screen([0.9, -0.2]));
    h.run_steps(2);
    h.get_by_label("goal 2").click();
    h.run_steps(1);
    let (s, g) = (
        h.state().shared.start.unwrap(),
        h.state().shared.goal.unwrap(),
    );
    // The picks are the IK solutions at the clicked points (to the picture's pixel size).
    let px = (ws.x_range[1] - ws.x_range[0]) / ws.rect.w as f64;
    assert!((s.z[0] + 0.2).abs() < 2.0 * px && (s.z[1] + 0.9).abs() < 2.0 * px);
    assert!((g.z[0] - 0.9).abs() < 2.0 * px && (g.z[1] + 0.2).abs() < 2.0 * px);

    h.get_by_label("Plan").click();
    h.run_steps(2);
    h.state_mut().wait_for_jobs(Duration::from_secs(120));
    let (avoid, free) = h.state().shared.plans.clone().expect("planned");
    let free = free.expect("the unpruned radius graph connects them");
    assert!(free.path_length >= free.ambient_distance - 1e-9);
    // At T = 0 avoidance removes no edge (clearances are ≥ 0) and keeps no clearance, so the
    // two plans are the same problem: the same path.
    match &avoid {
        Ok(p) => {
            assert_eq!(p.path.len(), free.path.len());
            assert!((p.path_length - free.path_length).abs() <= 1e-12 * free.path_length);
            assert_eq!(p.nodes, free.nodes);
        }
        Err(e) => panic!("at T = 0 avoidance cannot fail where free planning succeeds: {e}"),
    }
    // The shortened path is no longer than the graph path it came from.
    assert!(free.path_length <= free.path_length_graph + 1e-12);
    show_picture(&mut h);
    let img = h.render().expect("render the window");
    if let Err(e) = common::snapshot::check_snapshot("app_planned", "kittest-wgpu", &img) {
        panic!("{e}");
    }

    // The joint-trajectory window: its data follow the plan's path (every path point is a
    // sample, in order; the crossings are the plan's count) and the CSV export is that data.
    click_in_panel(&mut h, "joint trajectories");
    h.run_steps(2);
    let tr = h.state().trajectory().expect("a trajectory").clone();
    let plan = avoid.as_ref().expect("planned with avoidance");
    let mut k = 0;
    for z in &plan.path {
        while k < tr.samples.len() && (tr.samples[k].x - z[0]).hypot(tr.samples[k].y - z[1]) > 1e-12
        {
            k += 1;
        }
        assert!(
            k < tr.samples.len(),
            "path point missing from the trajectory"
        );
    }
    assert_eq!(tr.crossings.len(), plan.output_crossings.total);
    assert!(!tr.crossings.is_empty(), "this plan switches output mode");
    // A fixed, relative stem (cargo runs tests from the crate root): the status line that
    // names it is in the snapshot.
    let stem = std::path::PathBuf::from("target/test-cache/app-trajectory");
    h.state_mut().shared.export_stem = stem.to_str().unwrap().to_string();
    click_in_panel(&mut h, "path CSV/JSON");
    h.run_steps(1);
    let csv = std::fs::read_to_string(format!("{}.csv", stem.display())).unwrap();
    assert_eq!(csv, tr.to_csv());
    let _ = std::fs::remove_file(format!("{}.csv", stem.display()));
    let _ = std::fs::remove_file(format!("{}.json", stem.display()));
    h.state_mut().shared.export_stem = "fivebar-export".into();
    h.run_steps(2);
    let img = h.render().expect("render the window");
    if let Err(e) = common::snapshot::check_snapshot("app_trajectory", "kittest-wgpu", &img) {
        panic!("{e}");
    }

    // The T slider re-prunes from the stored brackets (no rebuild): the status says how many
    // edges needed a solve and the modes are recounted.
    h.state_mut().apply_threshold(0.2);
    h.state_mut().wait_for_jobs(Duration::from_secs(600));
    h.run_steps(2);
    let last = h.state().shared.status.last().unwrap().clone();
    assert!(
        last.starts_with("T = 0.2000") && last.contains("solved anew"),
        "{last}"
    );
    assert!(
        h.state().shared.plans.is_none(),
        "plans at the old T are dropped"
    );

    // The method step by step: each stage is drawn with its numbers in the title, and the
    // pruned graph at T = 0.2 shows its pruned edges (snapshot).
    for (k, stage) in fivebar::render::stages::Stage::ALL.into_iter().enumerate() {
        h.state_mut().set_stage(Some(stage));
        show_picture(&mut h);
        let title = h.state().scene_title().to_string();
        assert!(
            title.starts_with(&format!("case2: stage {}/8: ", k + 1)),
            "{title}"
        );
        if stage == fivebar::render::stages::Stage::Pruned {
            assert!(title.contains("T = 0.2000"), "{title}");
            let img = h.render().expect("render the window");
            if let Err(e) =
                common::snapshot::check_snapshot("app_stage_pruned", "kittest-wgpu", &img)
            {
                panic!("{e}");
            }
        }
    }
    h.state_mut().set_stage(None);
}

#[test]
fn a_bad_field_reaches_the_ui_as_a_typed_error() {
    let mut app = FivebarApp::new("case2").unwrap();
    app.panels.roadmap.eps_text = "-0.2".into();
    let mut h = harness(app);
    h.run_steps(1);
    h.get_by_label("Build roadmap").click();
    h.run_steps(2);
    match h.state().last_error() {
        Some(fivebar::app::JobError::Field { field, why }) => {
            assert_eq!(*field, "ε");
            assert!(why.contains("≥ 0"), "{why}");
        }
        other => panic!("expected a field error, got {other:?}"),
    }
    assert!(!h.state().has_roadmap());
    assert!(h.state().shared.status.last().unwrap().starts_with("ε:"));
}

/// Dragging the start's marker in the workspace out past the reach of its working mode: the
/// end effector follows (IK continued), stops at the output singularity with a message, and
/// the configuration keeps its working mode.
#[test]
fn dragging_the_start_stops_at_the_output_singularity() {
    let mut app = FivebarApp::new("case2").unwrap();
    let design = app.design().clone();
    let start = design
        .ik_in_mode(
            0.9,
            -0.2,
            fivebar::model::WorkingMode { left: -1, right: 1 },
        )
        .unwrap();
    app.shared.start = Some(start);
    let mut h = harness(app);
    show_picture(&mut h);
    let rect = h.state().picture_rect().expect("picture shown");
    let ws = h.state().layout().workspace.expect("workspace view");
    let to_screen = |p: [f64; 2]| {
        let px = ws.to_px(p);
        egui::pos2(rect.min.x + px[0], rect.min.y + px[1])
    };
    let from = to_screen([0.9, -0.2]);
    // The plot's top-right corner: outside the workspace, so out of every mode's reach.
    let corner = ws.from_px([ws.rect.x + ws.rect.w - 4.0, ws.rect.y + 4.0]);
    let to = to_screen(corner);
    drag(&mut h, from, to, 30);
    let img = h.render().expect("render the window");
    if let Err(e) = common::snapshot::check_snapshot("app_drag_stopped", "kittest-wgpu", &img) {
        panic!("{e}");
    }
    let app = h.state();
    let moved = app.shared.start.expect("start kept");
    assert!(
        app.shared
            .status
            .iter()
            .any(|l| l.starts_with("drag: stopped at an output singularity")),
        "{:?}",
        app.shared.status
    );
    assert!(
        (moved.z[0] - 0.9).hypot(moved.z[1] + 0.2) > 0.05,
        "P followed the pointer"
    );
    let (s0, s1) = (design.singularities(&start), design.singularities(&moved));
    assert!(s0.output_acp * s1.output_acp > 0.0 && s0.output_bdf * s1.output_bdf > 0.0);
    let scale = design.length_scale().powi(2);
    assert!(
        s1.output_acp.abs().min(s1.output_bdf.abs()) < 1e-5 * scale,
        "at the boundary: {s1:?}"
    );
}

/// The picture is drawn on the harness's device: a steady frame draws nothing, dragging the
/// 3D view turns it by writing the cameras and chrome only (the data stay on the device), and
/// the PNG export (rendered on the export thread by a second renderer on the same device)
/// equals what the window shows.
#[test]
fn turning_the_view_writes_cameras_only_and_the_png_export_matches_the_screen() {
    let mut app = FivebarApp::new("case2").unwrap();
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/test-out");
    std::fs::create_dir_all(&out).unwrap();
    let stem = out.join("app_export");
    let _ = std::fs::remove_file(stem.with_extension("png"));
    app.shared.export_stem = stem.display().to_string();
    let mut h = harness(app);
    show_picture(&mut h);
    let (frames0, counts0) = h.state().gpu_stats().expect("views on the device");
    assert!(frames0 >= 1 && counts0.data >= 1);
    h.run_steps(3);
    assert_eq!(
        h.state().gpu_stats().unwrap().0,
        frames0,
        "steady frames draw nothing"
    );

    let rect = h.state().picture_rect().unwrap();
    let m = h.state().layout().manifold.expect("manifold view");
    let from = egui::pos2(rect.min.x + m.x + 0.5 * m.w, rect.min.y + m.y + 0.5 * m.h);
    let yaw0 = h.state().scene_orbit().yaw_rad;
    drag(&mut h, from, from + egui::vec2(80.0, 0.0), 8);
    let (frames1, counts1) = h.state().gpu_stats().unwrap();
    let yaw1 = h.state().scene_orbit().yaw_rad;
    // 80 points at 0.01 rad per point, to the left (the drag's x is negated); the drag
    // threshold of egui may swallow the first few points.
    assert!(
        (yaw1 - yaw0) < -0.5 && (yaw1 - yaw0) >= -0.8 - 1e-6,
        "yaw {yaw0} → {yaw1}"
    );
    assert!(frames1 > frames0, "the turn redrew the picture");
    assert_eq!(
        counts1.data, counts0.data,
        "turning wrote no splats or segments"
    );
    assert!(counts1.chrome_only > counts0.chrome_only);
    assert!(h.state().picture_is_current());
    let img = h.render().expect("render the window");
    if let Err(e) = common::snapshot::check_snapshot("app_turned_view", "kittest-wgpu", &img) {
        panic!("{e}");
    }

    // The PNG button renders the same picture offscreen and reads it back.
    h.get_by_label("PNG").click();
    h.run_steps(1);
    let msg = h
        .state_mut()
        .wait_for_export(Duration::from_secs(120))
        .expect("the export finished");
    assert!(
        msg.as_ref().is_ok_and(|m| m.starts_with("PNG: wrote")),
        "{msg:?}"
    );
    let png = image::open(stem.with_extension("png")).unwrap().to_rgba8();
    let (w, hgt) = png.dimensions();
    assert_eq!([w, hgt], [rect.width() as u32, rect.height() as u32]);
    let screen =
        image::imageops::crop_imm(&img, rect.min.x as u32, rect.min.y as u32, w, hgt).to_image();
    let (differing, _) = common::snapshot::diff_images(&screen, &png);
    let allowed = (common::snapshot::MAX_DIFFERING_FRACTION * (w * hgt) as f64) as usize;
    assert!(
        differing <= allowed,
        "{differing} of {} pixels differ between the screen and the PNG (allowed {allowed})",
        w * hgt
    );

    // A new scene (another colouring) writes the data and keeps the turned camera.
    h.get_by_label("branch").click();
    h.run_steps(2);
    let (_, counts2) = h.state().gpu_stats().unwrap();
    assert!(counts2.data > counts1.data, "the new colours were written");
    assert_eq!(
        h.state().scene_orbit().yaw_rad,
        yaw1,
        "the camera survives new scenes"
    );
    assert!(h.state().picture_is_current());
}

/// Case 2 at ε = 0.45 and T = `threshold` (cached under target/test-cache/`cache`): the
/// roadmap built through the panel, start and goal set to two far nodes clear of the kerf
/// ([`clear_far_nodes`]), planned and checked; the harness and the goal.
fn planned_between_far_nodes(
    cache: &str,
    threshold: f64,
) -> (Harness<'static, FivebarApp>, fivebar::model::Config) {
    let mut app = FivebarApp::new("case2").unwrap();
    app.panels.roadmap.eps_text = "0.45".into();
    app.panels.roadmap.threshold_text = threshold.to_string();
    let cache = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target/test-cache")
        .join(cache);
    let _ = std::fs::remove_dir_all(&cache);
    app.shared.cache_dir = cache.clone();
    let design = app.design().clone();
    let mut h = harness(app);
    show_picture(&mut h);
    h.get_by_label("Build roadmap").click();
    h.run_steps(2);
    h.state_mut().wait_for_jobs(Duration::from_secs(600));
    assert!(h.state().has_roadmap(), "{:?}", h.state().shared.status);
    assert!(
        h.state().has_planner(),
        "the planner is made with the roadmap"
    );
    // Two nodes of the largest input mode, well clear of the kerf and far apart (from the
    // same cached roadmap the app loaded).
    let options = fivebar::roadmap::build::BuildOptions {
        epsilon: Some(0.45),
        threshold: Some(threshold),
        ..Default::default()
    };
    let (roadmap, _) = fivebar::roadmap::cache::load_or_build(
        &design,
        &options,
        &cache,
        &mut |_| {},
        &Default::default(),
    )
    .unwrap();
    let (start, goal) = clear_far_nodes(&roadmap, threshold);
    h.state_mut().shared.start = Some(start);
    h.state_mut().shared.goal = Some(goal);
    h.run_steps(1);
    h.get_by_label("Plan").click();
    h.run_steps(2);
    h.state_mut().wait_for_jobs(Duration::from_secs(300));
    h.run_steps(1);
    (h, goal)
}

/// Scroll the side panel to the widget labelled `label`, then click it.
fn click_in_panel(h: &mut Harness<'_, FivebarApp>, label: &str) {
    h.get_by_label(label).scroll_to_me();
    h.run_steps(6);
    h.get_by_label(label).click();
}

/// Two nodes of the largest input mode, well clear of the kerf (3T) and farthest apart.
fn clear_far_nodes(
    roadmap: &fivebar::roadmap::Roadmap,
    threshold: f64,
) -> (fivebar::model::Config, fivebar::model::Config) {
    let labels = &roadmap.modes().input.labels;
    let nodes = &roadmap.graph().nodes;
    let clear: Vec<usize> = (0..nodes.len())
        .filter(|&i| labels[i] == Some(0) && roadmap.node_clearance().lo[i] > 3.0 * threshold)
        .collect();
    let (i, j) = clear
        .iter()
        .flat_map(|&a| clear.iter().map(move |&b| (a, b)))
        .max_by(|x, y| {
            let d = |p: (usize, usize)| fivebar::model::config::distance(&nodes[p.0], &nodes[p.1]);
            d(*x).total_cmp(&d(*y))
        })
        .expect("clear nodes");
    (
        fivebar::model::Config { z: nodes[i] },
        fivebar::model::Config { z: nodes[j] },
    )
}

/// Live re-planning: with a roadmap at T > 0 and a certified plan, dragging the goal's
/// marker re-plans at every step from the held planner (the path ends where the marker is),
/// drawn uncertified; letting go runs the exact check, after which the plans are certified
/// for the end points they end at; a check cancelled by moving the goal again never
/// certifies the path of the old goal.
#[test]
fn dragging_the_goal_replans_live_and_certifies_after_the_check() {
    let threshold = 0.1;
    let (mut h, goal) = planned_between_far_nodes("app-live", threshold);
    assert!(h.state().plans_certified(), "{:?}", h.state().shared.status);

    let ends_at = |app: &FivebarApp, c: &fivebar::model::Config| {
        let (avoid, free) = app.shared.plans.clone().expect("plans");
        let free = free.expect("the radius graph connects them");
        let last = |p: &fivebar::roadmap::plan::PlanResult| *p.path.last().unwrap();
        let mut ok = fivebar::model::config::distance(&last(&free), &c.z) < 1e-9;
        if let Ok(a) = &avoid {
            ok &= fivebar::model::config::distance(&last(a), &c.z) < 1e-9;
        }
        ok
    };
    let marker = |h: &Harness<'_, FivebarApp>| {
        let rect = h.state().picture_rect().unwrap();
        let ws = h.state().layout().workspace.unwrap();
        let g = h.state().shared.goal.unwrap();
        let px = ws.to_px([g.z[0], g.z[1]]);
        egui::pos2(rect.min.x + px[0], rect.min.y + px[1])
    };
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: Default::default(),
    };
    // Drag the goal's marker a few pixels at a time: every step re-plans live.
    let from = marker(&h);
    h.hover_at(from);
    h.run_steps(1);
    h.event(button(from, true));
    h.run_steps(1);
    let mut pos = from;
    for _ in 0..4 {
        // Steps beyond egui's click distance, so the first one starts the drag.
        pos += egui::vec2(6.0, 4.0);
        h.event(egui::Event::PointerMoved(pos));
        h.run_steps(1);
        assert!(
            h.state_mut().wait_for_live_plan(Duration::from_secs(60)),
            "a live plan for the moved goal"
        );
        let g = h.state().shared.goal.unwrap();
        assert!(
            fivebar::model::config::distance(&g.z, &goal.z) > 1e-6,
            "the goal moved"
        );
        assert!(ends_at(h.state(), &g), "the path ends at the dragged goal");
        // Re-timed with every live plan: the timed switch ends at the dragged goal, at rest.
        let timed = h
            .state()
            .timed()
            .shown()
            .expect("the live plan is timed")
            .clone();
        let last = timed.samples.last().unwrap();
        assert!(
            (last.p[0] - g.z[0]).hypot(last.p[1] - g.z[1]) < 1e-9,
            "{:?}",
            last.p
        );
        assert!(last.qd[0].abs() + last.qd[1].abs() < 1e-9);
        assert!(
            !h.state().plans_certified(),
            "a live plan is not certified before its check"
        );
        assert!(h.state().check_pending());
    }
    h.event(button(pos, false));
    h.run_steps(2);
    // Let go: the check runs. Grab the marker again and move it back (the first drag may have
    // stopped at the workspace's boundary) before the check is waited for: the running check
    // is cancelled and its plan (for the old goal) never shown.
    let checked_goal = h.state().shared.goal.unwrap();
    let from = marker(&h);
    h.hover_at(from);
    h.run_steps(1);
    h.event(button(from, true));
    h.run_steps(1);
    h.event(egui::Event::PointerMoved(from + egui::vec2(-7.0, -5.0)));
    h.run_steps(1);
    let moved_goal = h.state().shared.goal.unwrap();
    assert!(
        fivebar::model::config::distance(&moved_goal.z, &checked_goal.z) > 1e-6,
        "{:?}",
        &h.state().shared.status[h.state().shared.status.len().saturating_sub(4)..]
    );
    assert!(h.state_mut().wait_for_live_plan(Duration::from_secs(60)));
    assert!(!h.state().plans_certified());
    assert!(ends_at(h.state(), &moved_goal));
    h.event(button(from + egui::vec2(-7.0, -5.0), false));
    h.run_steps(2);
    h.state_mut().wait_for_jobs(Duration::from_secs(300));
    h.run_steps(1);
    assert!(h.state().plans_certified(), "{:?}", h.state().shared.status);
    assert!(
        ends_at(h.state(), &moved_goal),
        "the certified plans are those of the goal where it rests"
    );
    // The certified avoiding path was checked exactly, segment by segment (at this coarse ε
    // a path that falls back to the graph path can dip below T between edges, and says so).
    let (avoid, _) = h.state().shared.plans.clone().unwrap();
    if let Ok(a) = avoid {
        let sh = a.shortening.as_ref().expect("shortened");
        let c = sh.min_clearance.expect("the exact check ran");
        assert!(
            c >= threshold || sh.fell_back_to_graph || sh.graph_segments_below_threshold > 0,
            "{sh:?}"
        );
    }
}

#[test]
fn a_study_folder_opens_in_its_window_and_a_click_loads_the_design() {
    use fivebar::study::Study;
    use fivebar::study::runner::{prepare_folder, run_designs};
    // A relative folder (cargo runs tests from the crate root), so that the picture, which
    // shows the folder's field, is the same on every machine.
    let dir = std::path::PathBuf::from("target/test-cache/app-study");
    std::fs::remove_dir_all(&dir).ok();
    let study = Study::from_toml_str(
        r#"
[study]
name = "app-study"
base = "case1"
[vary]
l1 = [0.44, 0.49]
l2 = [0.33, 0.37]
[sampling]
plan = "grid"
points = 2
[settings]
topology_grid = 60
[measures]
compute = ["workspace_area"]
"#,
        std::path::Path::new("."),
    )
    .unwrap();
    prepare_folder(&study, &dir).unwrap();
    run_designs(&study, &dir, 0..4, &Default::default(), &|_| {}).unwrap();

    let mut h = harness(FivebarApp::new("case1").unwrap());
    h.run_steps(2);
    {
        let app = h.state_mut();
        app.panels
            .study
            .open_folder(dir.to_str().unwrap(), &mut app.shared);
        let o = app.panels.study.opened.as_mut().unwrap();
        o.color = "workspace_area".to_owned();
    }
    // The plot is drawn in the frame that opens the window; the next knows where it is.
    h.run_steps(3);
    let window = h.state();
    let o = window.panels.study.opened.as_ref().unwrap();
    assert_eq!(o.collected.results.len(), 4);
    let want = o.collected.results[2].1.params;
    let pos = window
        .panels
        .study
        .screen_pos_of(2)
        .expect("the plot was drawn");
    assert_ne!(window.shared.design().params(), &want);
    click_at(&h, pos);
    h.run_steps(2);
    assert_eq!(h.state().shared.design().params(), &want);
    assert_eq!(
        h.state().panels.study.opened.as_ref().unwrap().selected,
        Some(2)
    );
    assert!(h.state().shared.design().name().contains("app-study #"));
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/test-out");
    std::fs::create_dir_all(&out).unwrap();
    let img = h.render().unwrap();
    img.save(out.join("app-study-window.png")).unwrap();
    // The picture itself, under the shared tolerance: the plot, the selected cell, the
    // loaded design behind.
    if let Err(e) = common::snapshot::check_snapshot("app_study_window", "kittest-wgpu", &img) {
        panic!("{e}");
    }
}

/// A start inside the kerf is named as such, and the plan panel's offer moves it out by
/// steepest ascent and plans again: Case 2 at ε = 0.2, T = 0.3; the start just off I on the
/// sheet where the CDF sign is +, the goal far from I on the other sheet. The first plan says
/// the start has no input mode; after the move the start is outside the kerf (exact clearance)
/// on its own sheet, and the plan says what is then true: the two lie in different input modes.
#[test]
fn a_start_inside_the_kerf_is_named_and_moved_out_on_request() {
    use fivebar::model::Design;
    use fivebar::nag::{Parallelism, SolveOptions};
    use fivebar::roadmap::clearance::ClearanceSolver;
    let design = Design::builtin("case2").unwrap();
    let check = ClearanceSolver::new(&design, 7, &SolveOptions::default()).unwrap();
    let clearance = |c: &fivebar::model::Config| {
        check
            .point(c, Parallelism::Rayon)
            .min_distance
            .expect("I has real points")
    };
    let side = |c: &fivebar::model::Config| design.singularities(c).input_cdf.signum();
    let on_i = common::config_on_input_singularity(&design, 0.0).unwrap();
    let start = design
        .forward_kinematics(on_i.phi_rad() + 0.002, on_i.psi_rad())
        .unwrap()
        .into_iter()
        .map(|s| s.config)
        .find(|c| side(c) > 0.0)
        .unwrap();
    let t = 0.3;
    assert!(clearance(&start) < 0.5 * t, "{}", clearance(&start));
    // The goal: the configuration on the other sheet farthest from I on a coarse input grid.
    let goal = (0..24)
        .flat_map(|i| (0..24).map(move |j| (i, j)))
        .filter_map(|(i, j)| {
            let (phi, psi) = (-3.0 + 0.25 * f64::from(i), -3.0 + 0.25 * f64::from(j));
            design.forward_kinematics(phi, psi).ok()
        })
        .flatten()
        .map(|s| s.config)
        .filter(|c| side(c) < 0.0)
        .max_by(|a, b| {
            let s = |c: &fivebar::model::Config| design.singularities(c).input_cdf.abs();
            s(a).total_cmp(&s(b))
        })
        .unwrap();
    assert!(clearance(&goal) > t);

    let mut app = FivebarApp::new("case2").unwrap();
    app.panels.roadmap.eps_text = "0.2".into();
    app.panels.roadmap.threshold_text = format!("{t}");
    let cache = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/test-cache/app-kerf");
    let _ = std::fs::remove_dir_all(&cache);
    app.shared.cache_dir = cache;
    let mut h = harness(app);
    h.run_steps(2);
    h.get_by_label("Build roadmap").click();
    h.run_steps(2);
    h.state_mut().wait_for_jobs(Duration::from_secs(600));
    for _ in 0..600 {
        h.run_steps(1);
        if h.state().has_planner() {
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    assert!(h.state().has_planner(), "{:?}", h.state().shared.status);
    h.state_mut().shared.start = Some(start);
    h.state_mut().shared.goal = Some(goal);
    h.run_steps(1);
    h.get_by_label("Plan").click();
    h.run_steps(2);
    h.state_mut().wait_for_jobs(Duration::from_secs(600));
    h.run_steps(2);
    let status = h.state().shared.status.join("\n");
    assert_eq!(h.state().shared.kerf_offer, Some("start"), "{status}");
    assert!(
        status.contains("the start lies inside the kerf"),
        "{status}"
    );

    h.get_by_label("Move the start out of the kerf").click();
    h.run_steps(2);
    h.state_mut().wait_for_jobs(Duration::from_secs(600));
    h.run_steps(2);
    let moved = h.state().shared.start.unwrap();
    let status = h.state().shared.status.join("\n");
    assert!(status.contains("moved the start out"), "{status}");
    assert!(clearance(&moved) >= t, "{} from I", clearance(&moved));
    assert_eq!(side(&moved), side(&start), "the ascent crossed I");
    assert_eq!(h.state().shared.kerf_offer, None);
    let last_avoiding = h
        .state()
        .shared
        .status
        .iter()
        .rev()
        .find(|l| l.starts_with("with avoidance"))
        .cloned()
        .unwrap_or_default();
    assert!(
        last_avoiding.contains("different input modes"),
        "{last_avoiding}\n{status}"
    );
}

/// The plans are timed under the motors panel's motors: the switch times are shown, no
/// faster than the acceleration limit allows; a weaker torque limit applied in the panel
/// re-times them slower and within it; a bad value is named and changes nothing; the
/// animation plays the timed switch in real time; the timed-switch window (q, q̇, τ with their
/// limits) and the force ellipse beside the velocity ellipse (snapshot, looked at).
#[test]
fn plans_are_timed_under_the_motors_panel_and_play_in_real_time() {
    let threshold = 0.1;
    let (mut h, _) = planned_between_far_nodes("app-timing", threshold);
    let first = h
        .state()
        .timed()
        .avoiding
        .clone()
        .expect("an avoiding plan");
    let sh = h
        .state()
        .shared
        .plans
        .clone()
        .unwrap()
        .0
        .unwrap()
        .shortening
        .unwrap();
    let first = first.unwrap_or_else(|e| panic!("timing: {e}; {sh:?}"));
    // No faster than accelerating and braking at the limit over the inputs' net turn.
    let turn = |k: usize| {
        let (a, b) = (first.samples[0].q[k], first.samples.last().unwrap().q[k]);
        (b - a).abs()
    };
    let a_max = first.model.limits.max_acceleration[0];
    let lower = 2.0 * (turn(0).max(turn(1)) / a_max).sqrt();
    assert!(first.duration_s >= lower, "{} < {lower}", first.duration_s);
    assert!(
        first.peak_torque[0].max(first.peak_torque[1])
            <= first.model.limits.max_torque[0] * (1.0 + 1e-9)
    );
    // The certified plan's smoothed curve was checked exactly against T: it keeps T where
    // the shortened path did; where that was below T already (at this coarse ε the graph
    // path dips between edges), the curve is no closer to I than the path less its largest
    // deviation from it (distance to I is 1-Lipschitz).
    let smoothed = first.smoothing.min_clearance.expect("re-checked");
    let shortened = sh.min_clearance.expect("checked");
    if shortened >= threshold {
        assert!(smoothed >= threshold, "{:?}", first.smoothing);
        assert_eq!(first.smoothing.keeps_threshold, Some(true));
    } else {
        assert_eq!(first.smoothing.keeps_threshold, Some(smoothed >= threshold));
        assert!(
            smoothed >= shortened - first.smoothing.max_deviation,
            "{:?}",
            first.smoothing
        );
    }
    let line = format!("switch avoiding: {:.3} s", first.duration_s);
    h.get_by_label_contains(&line);

    // A bad torque limit is named, nothing changes.
    h.state_mut().panels.motors.fields[2] = "-1".into();
    click_in_panel(&mut h, "Apply motors");
    h.run_steps(2);
    assert!(
        h.state()
            .panels
            .motors
            .error
            .as_deref()
            .is_some_and(|e| e.contains("max_torque")),
        "{:?}",
        h.state().panels.motors.error
    );
    h.get_by_label_contains("max_torque");
    assert!(std::sync::Arc::ptr_eq(
        h.state().timed().shown().unwrap(),
        &first
    ));
    // A weaker motor: re-timed on a worker, slower, and within the new limit.
    h.state_mut().panels.motors.fields[2] = "0.4".into();
    click_in_panel(&mut h, "Apply motors");
    h.run_steps(2);
    h.state_mut().wait_for_jobs(Duration::from_secs(120));
    h.run_steps(1);
    let weak = h.state().timed().shown().expect("re-timed").clone();
    assert_eq!(weak.model.limits.max_torque, [0.4, 0.4]);
    assert!(
        weak.duration_s > first.duration_s,
        "{} vs {}",
        weak.duration_s,
        first.duration_s
    );
    assert!(weak.peak_torque[0].max(weak.peak_torque[1]) <= 0.4 * (1.0 + 1e-9));

    // Real time: the clock runs in seconds × the speed factor, the frame follows s(t).
    click_in_panel(&mut h, "real time (the timed switch)");
    h.run_steps(1);
    click_in_panel(&mut h, "Play");
    h.run_steps(3);
    let (t, clock) = h.state().animation_state().unwrap();
    let clock = clock.expect("timed");
    assert!(clock > 0.0 && clock < weak.duration_s, "{clock}");
    let (s, _, _) = weak.timed.s_at(clock);
    let (s0, s1) = weak.smoothed.input_path.range();
    assert!((t - (s - s0) / (s1 - s0)).abs() < 1e-9, "{t} vs s(t)");
    click_in_panel(&mut h, "Pause");
    h.run_steps(1);

    // The timed-switch window and the force ellipse (the animation's linkage).
    click_in_panel(&mut h, "timed switch");
    h.run_steps(2);
    show_picture(&mut h);
    let img = h.render().expect("render the window");
    if let Err(e) = common::snapshot::check_snapshot("app_timed_switch", "kittest-wgpu", &img) {
        panic!("{e}");
    }
    let out = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/test-out");
    let _ = std::fs::create_dir_all(&out);
    img.save(out.join("app-timed-switch.png")).unwrap();
}
