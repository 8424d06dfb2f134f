//! Frame time of the app with a 100k-point manifold, on the device the harness renders the
//! window with (the software adapter here: kittest prefers a CPU adapter). One frame is the
//! UI pass (`FivebarApp::frame`) plus the GPU work it submits, waited for:
//! - `steady`: nothing changed (the registered texture is shown again; no GPU work);
//! - `turn`: the 3D view turned a little (canvas composed again on the CPU, chrome and cameras
//!   written, one render pass of every splat and line);
//! - `recolour`: the colouring switched (colours of every point recomputed, all data written,
//!   one render pass);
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
