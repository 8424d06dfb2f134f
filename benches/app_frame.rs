//! Frame time of the app with a 100k-point manifold, on the device the harness renders the
//! window with (the software adapter here: kittest prefers a CPU adapter). One frame is the
//! UI pass (`FivebarApp::frame`) plus the GPU work it submits, waited for:
//! - `steady`: nothing changed (the registered texture is shown again; no GPU work);
//! - `turn`: the 3D view turned a little (canvas composed again on the CPU, chrome and cameras
//!   written, one render pass of every splat and line);
//! - `recolour`: the colouring switched (colours of every point recomputed, all data written,
//!   one render pass);
//! - `drag_goal_live`: the goal's marker dragged one pixel (the live planner re-plans both
//!   paths on its worker for the new goal; the frame shows the newest live plan it has, drawn
//!   uncertified; Case 2 roadmap at ε = 0.2);
//! - `turn_while_building`: `turn` while a roadmap builds on the worker threads;
//! - `window_readback`: egui's paint of the whole window read back to the CPU (what the
//!   snapshot tests do; an upper bound on egui's own part of a frame).
//!
//! `cargo bench --bench app_frame -- --warm-up-time 1 --measurement-time 5`
//! (figures in docs/benchmarks.md).

use criterion::{Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;

use fivebar::app::{FivebarApp, install_fonts};

/// Input grid giving a little over 100k configurations for `case2`.
const GRID_PER_AXIS: usize = 280;

fn wait_for_gpu(rs: &egui_wgpu::RenderState) {
    rs.device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: None,
        })
        .expect("the device finishes its work");
}

fn bench_app_frame(c: &mut Criterion) {
    let rs = egui_kittest::wgpu::create_render_state(
        egui_kittest::wgpu::default_wgpu_setup(),
        egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let mut app = FivebarApp::new("case2").unwrap();
    app.set_grid_per_axis(GRID_PER_AXIS).unwrap();
    let cache = std::env::temp_dir().join("fivebar-bench-app-cache");
    let _ = std::fs::remove_dir_all(&cache);
    app.shared.cache_dir = cache;
    // A build that runs for minutes: the workers are busy while `turn_while_building` runs.
    app.panels.roadmap.eps_text = "0.04".into();
    let rs_ui = rs.clone();
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(1400.0, 900.0))
        .with_context_setup(install_fonts)
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(
            rs.clone(),
        ))
        .build_ui_state(
            move |ui, app: &mut FivebarApp| app.frame(ui, Some(&rs_ui)),
            app,
        );
    h.run_steps(2);
    wait_for_gpu(&rs);
    assert!(h.state().picture_is_current());
    let points = h.state().points_shown();
    let info = rs.adapter.get_info();
    eprintln!(
        "app_frame: {points} points, picture {:?}, adapter {} ({:?}, {:?})",
        h.state().picture_rect().map(|r| r.size()),
        info.name,
        info.backend,
        info.device_type
    );
    assert!(points >= 100_000, "{points} points");

    let mut g = c.benchmark_group("app_frame");
    g.sample_size(20);
    g.bench_function("steady", |b| {
        b.iter(|| {
            h.step();
            wait_for_gpu(&rs);
        })
    });
    g.bench_function("turn", |b| {
        b.iter(|| {
            h.state_mut().turn_view(0.002, 0.0);
            h.step();
            wait_for_gpu(&rs);
        })
    });
    let mut by_branch = false;
    g.bench_function("recolour", |b| {
        b.iter(|| {
            by_branch = !by_branch;
            let label = if by_branch { "branch" } else { "working mode" };
            h.get_by_label(label).click();
            h.step();
            h.step();
            wait_for_gpu(&rs);
        })
    });
    g.bench_function("window_readback", |b| {
        b.iter(|| h.render().expect("render the window"))
    });
    // A small roadmap, start and goal on it, a certified plan: then drag the goal.
    h.state_mut().panels.roadmap.eps_text = "0.2".into();
    h.get_by_label("Build roadmap").click();
    h.run_steps(2);
    h.state_mut()
        .wait_for_jobs(std::time::Duration::from_secs(600));
    let (start, goal) = {
        let app = h.state();
        let opts = fivebar::roadmap::build::BuildOptions {
            epsilon: Some(0.2),
            ..Default::default()
        };
        let (r, _) = fivebar::roadmap::cache::load_or_build(
            app.design(),
            &opts,
            &app.shared.cache_dir,
            &mut |_| {},
            &Default::default(),
        )
        .unwrap();
        let labels = &r.modes().input.labels;
        let nodes = &r.graph().nodes;
        let mode: Vec<usize> = (0..nodes.len()).filter(|&i| labels[i] == Some(0)).collect();
        let far = *mode
            .iter()
            .max_by(|&&a, &&b| {
                let d = |k: usize| fivebar::model::config::distance(&nodes[mode[0]], &nodes[k]);
                d(a).total_cmp(&d(b))
            })
            .unwrap();
        (
            fivebar::model::Config { z: nodes[mode[0]] },
            fivebar::model::Config { z: nodes[far] },
        )
    };
    h.state_mut().shared.start = Some(start);
    h.state_mut().shared.goal = Some(goal);
    h.get_by_label("Plan").click();
    h.run_steps(2);
    h.state_mut()
        .wait_for_jobs(std::time::Duration::from_secs(600));
    h.run_steps(2);
    let rect = h.state().picture_rect().unwrap();
    let ws = h.state().layout().workspace.unwrap();
    let px = ws.to_px([goal.z[0], goal.z[1]]);
    let mut pos = egui::pos2(rect.min.x + px[0], rect.min.y + px[1]);
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: Default::default(),
    };
    h.hover_at(pos);
    h.run_steps(1);
    h.event(button(pos, true));
    h.run_steps(1);
    let mut step = 0;
    g.bench_function("drag_goal_live", |b| {
        b.iter(|| {
            // Back and forth along a short line, one pixel a frame.
            step += 1;
            let dx = if (step / 20) % 2 == 0 { 1.0 } else { -1.0 };
            pos.x += dx;
            h.event(egui::Event::PointerMoved(pos));
            h.step();
            wait_for_gpu(&rs);
        })
    });
    h.event(button(pos, false));
    h.run_steps(2);
    eprintln!(
        "app_frame: after the drag: {:?}",
        h.state().shared.status.last()
    );
    h.state_mut()
        .wait_for_jobs(std::time::Duration::from_secs(600));
    h.state_mut().panels.roadmap.eps_text = "0.04".into();
    h.get_by_label("Build roadmap").click();
    h.run_steps(2);
    assert!(h.state().is_busy(), "the build runs");
    g.bench_function("turn_while_building", |b| {
        b.iter(|| {
            h.state_mut().turn_view(0.002, 0.0);
            h.step();
            wait_for_gpu(&rs);
        })
    });
    assert!(h.state().is_busy(), "the build ran through the measurement");
    g.finish();
    h.get_by_label("Cancel build").click();
    h.run_steps(1);
    h.state_mut()
        .wait_for_jobs(std::time::Duration::from_secs(120));
    let (frames, counts) = h.state().gpu_stats().unwrap();
    eprintln!(
        "app_frame: {frames} frames drawn; uploads: {} with data, {} chrome only, {:.1} MB written",
        counts.data,
        counts.chrome_only,
        counts.bytes as f64 / 1e6
    );
}

criterion_group!(benches, bench_app_frame);
criterion_main!(benches);
