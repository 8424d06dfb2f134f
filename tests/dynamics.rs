//! The dynamics layer against physics, not against itself: the mass matrix against the
//! Hessian of a kinetic energy computed from finite differences of the bodies' positions, the
//! power balance τ·q̇ = dE/dt along timed trajectories, statics against virtual work, the
//! paper's ceiling/floor remark, the blow-up rates near I, time optimality (limits kept at
//! every grid point, a limit active almost everywhere, convergence under refinement) and a
//! forward simulation of the timed switches of both case studies.

mod common;

use fivebar::dynamics::simulate::{State, simulate};
use fivebar::dynamics::topp::{Discretization, TimingOptions};
use fivebar::dynamics::{Dynamics, MassModel, MotorLimits, Pose};
use fivebar::model::{Config, Design};
use fivebar::roadmap::timing::{TimePlanError, TimedPlan, time_path};

/// Positions of everything that has mass, from closed-form FK only (not the dynamics code):
/// the four centres of mass, the four link angles, P.
struct Positions {
    com: [[f64; 2]; 4],
    angle: [f64; 4],
    p: [f64; 2],
}

fn positions(design: &Design, model: &MassModel, q: [f64; 2], branch: i8) -> Positions {
    let config = design.fk_on_branch(q[0], q[1], branch).expect("assembles");
    let j = design.joints(&config);
    let dir = |from: [f64; 2], to: [f64; 2]| (to[1] - from[1]).atan2(to[0] - from[0]);
    let angle = [dir(j.a, j.c), dir(j.b, j.d), dir(j.c, j.f), dir(j.d, j.f)];
    let origin = [j.a, j.b, j.c, j.d];
    let mut com = [[0.0; 2]; 4];
    for k in 0..4 {
        let [along, normal] = model.links[k].com_in_link;
        let (c, s) = (angle[k].cos(), angle[k].sin());
        com[k] = [
            origin[k][0] + along * c - normal * s,
            origin[k][1] + along * s + normal * c,
        ];
    }
    Positions { com, angle, p: j.p }
}

/// Unwrapped difference of two angles.
fn angle_diff(a: f64, b: f64) -> f64 {
    let d = a - b;
    d - std::f64::consts::TAU * (d / std::f64::consts::TAU).round()
}

/// Kinetic energy at q moving with q̇, velocities by central differences of positions.
fn kinetic_energy_fd(
    design: &Design,
    model: &MassModel,
    q: [f64; 2],
    qd: [f64; 2],
    branch: i8,
) -> f64 {
    let h = 1e-6;
    let plus = positions(design, model, [q[0] + h * qd[0], q[1] + h * qd[1]], branch);
    let minus = positions(design, model, [q[0] - h * qd[0], q[1] - h * qd[1]], branch);
    let mut t = 0.5
        * (model.rotor_inertia_kg_m2[0] * qd[0] * qd[0]
            + model.rotor_inertia_kg_m2[1] * qd[1] * qd[1]);
    for k in 0..4 {
        let v = [
            (plus.com[k][0] - minus.com[k][0]) / (2.0 * h),
            (plus.com[k][1] - minus.com[k][1]) / (2.0 * h),
        ];
        let w = angle_diff(plus.angle[k], minus.angle[k]) / (2.0 * h);
        let b = &model.links[k];
        t += 0.5 * b.mass_kg * (v[0] * v[0] + v[1] * v[1]) + 0.5 * b.inertia_kg_m2 * w * w;
    }
    let vp = [
        (plus.p[0] - minus.p[0]) / (2.0 * h),
        (plus.p[1] - minus.p[1]) / (2.0 * h),
    ];
    t + 0.5 * model.payload_kg * (vp[0] * vp[0] + vp[1] * vp[1])
}

/// A mass model with nothing uniform about it: off-axis centres, distinct inertias, gravity.
fn lumpy_model(design: &Design) -> MassModel {
    let text = "gravity = [1.5, -9.81]\npayload_mass = 0.3\nrotor_inertia = [1e-4, 3e-4]\n\
                [link_ac]\nmass = 0.2\ncom = [0.1, 0.03]\ninertia = 0.002\n\
                [link_bd]\nmass = 0.15\ncom = [0.2, -0.02]\ninertia = 0.0015\n\
                [link_cf]\nmass = 0.25\ncom = [0.15, 0.05]\ninertia = 0.003\n\
                [link_df]\nmass = 0.1\ncom = [0.25, 0.0]\ninertia = 0.001\n\
                [motors]\nmax_torque = 10.0\n";
    MassModel::from_table(design, &text.parse().unwrap()).unwrap()
}

/// Regular poses of a design on a grid of inputs, both branches, away from I (|sine| > 0.2).
fn regular_poses(dynamics: &Dynamics) -> Vec<(Pose, i8)> {
    let mut out = Vec::new();
    for i in 0..12 {
        for k in 0..12 {
            let step = std::f64::consts::FRAC_PI_6;
            let q = [i as f64 * step + 0.1, k as f64 * step + 0.2];
            for branch in [1, -1] {
                if let Ok(p) = dynamics.pose_at(q, branch)
                    && p.sine.abs() > 0.2
                {
                    out.push((p, branch));
                }
            }
        }
    }
    out
}

fn case_designs() -> Vec<Design> {
    vec![
        Design::builtin("case1").unwrap(),
        Design::builtin("case2").unwrap(),
    ]
}

#[test]
fn the_mass_matrix_is_symmetric_positive_definite_and_the_hessian_of_the_kinetic_energy() {
    for design in case_designs() {
        let model = lumpy_model(&design);
        let dynamics = Dynamics::new(&design, model);
        let poses = regular_poses(&dynamics);
        assert!(
            poses.len() >= 40,
            "{}: {} regular poses",
            design.name(),
            poses.len()
        );
        for (pose, branch) in &poses {
            let m = dynamics.mass_matrix(pose);
            assert!(
                (m[0][1] - m[1][0]).abs() <= 1e-14 * (m[0][0] + m[1][1]),
                "M symmetric: {m:?}"
            );
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            assert!(m[0][0] > 0.0 && det > 0.0, "M positive definite: {m:?}");
            // Hessian of T in q̇ by polarization: T(eᵢ + eⱼ) − T(eᵢ) − T(eⱼ) = M_ij.
            let t = |qd| kinetic_energy_fd(&design, &model, pose.q, qd, *branch);
            let (t0, t1, t01) = (t([1.0, 0.0]), t([0.0, 1.0]), t([1.0, 1.0]));
            let fd = [[2.0 * t0, t01 - t0 - t1], [t01 - t0 - t1, 2.0 * t1]];
            let scale = m[0][0].abs().max(m[1][1].abs());
            for r in 0..2 {
                for c in 0..2 {
                    // central differences at h = 1e-6 of positions of size ~1: ~1e-10 relative,
                    // plus the rounding of the differences (~1e-10 / h² of T ~ scale)
                    assert!(
                        (m[r][c] - fd[r][c]).abs() <= 1e-6 * scale,
                        "{}: M {m:?} vs FD Hessian {fd:?}",
                        design.name()
                    );
                }
            }
        }
    }
}

#[test]
fn statics_torques_equal_the_virtual_work_of_the_force() {
    for design in case_designs() {
        let model = MassModel::defaults(&design);
        let dynamics = Dynamics::new(&design, model);
        for (pose, branch) in regular_poses(&dynamics) {
            let f = [0.7, -1.3];
            let tau = dynamics.statics(&pose, f);
            let h = 1e-6;
            for j in 0..2 {
                let mut qp = pose.q;
                let mut qm = pose.q;
                qp[j] += h;
                qm[j] -= h;
                let pp = positions(&design, &model, qp, branch).p;
                let pm = positions(&design, &model, qm, branch).p;
                let work = f[0] * (pp[0] - pm[0]) / (2.0 * h) + f[1] * (pp[1] - pm[1]) / (2.0 * h);
                assert!(
                    (tau[j] - work).abs() <= 1e-7 * (1.0 + work.abs()),
                    "τ{j} = {} vs virtual work {work}",
                    tau[j]
                );
            }
            // And J_P is the model's own d(x, y)/d(φ, ψ) (a second closed form).
            let config = Config::from_angles(pose.joints.p, pose.q[0], pose.q[1]);
            let jm = design.jacobian(&design.system(), &config).unwrap();
            let jd = dynamics.p_jacobian(&pose);
            for r in 0..2 {
                for c in 0..2 {
                    assert!((jm[r][c] - jd[r][c]).abs() <= 1e-9 * (1.0 + jm[r][c].abs()));
                }
            }
        }
    }
}

#[test]
fn at_a_ceiling_a_force_along_the_bound_s_normal_needs_no_torque_and_a_tangential_one_does() {
    // The paper's remark on Case 2: on an output bound (A, C, P or B, D, F collinear) the leg
    // carries a load along the bound's normal by itself.
    let design = Design::builtin("case2").unwrap();
    let dynamics = Dynamics::new(&design, MassModel::defaults(&design));
    let case = fivebar::cases::ceiling_floor::ceiling_over_floor(&design).unwrap();
    let ceiling = &case.arcs[case.pairs[0].ceiling];
    assert_eq!(ceiling.side, 1, "the pair's first arc is a ceiling");
    let n = ceiling.configs.len();
    assert!(n >= 20, "{n} points on the ceiling");
    let mut checked = 0;
    for k in (n / 5..4 * n / 5).step_by((n / 10).max(1)) {
        let (a, b) = (ceiling.configs[k - 1].z, ceiling.configs[k + 1].z);
        // The bound's tangent from its neighbouring points (geometry, not the Jacobian).
        let t = [b[0] - a[0], b[1] - a[1]];
        let len = t[0].hypot(t[1]);
        let (t, normal) = ([t[0] / len, t[1] / len], [-t[1] / len, t[0] / len]);
        let pose = dynamics.pose(&ceiling.configs[k]).unwrap();
        let tau_n = dynamics.statics(&pose, normal);
        let tau_t = dynamics.statics(&pose, t);
        let size_t = tau_t[0].hypot(tau_t[1]);
        let size_n = tau_n[0].hypot(tau_n[1]);
        // The chord's direction differs from the tangent by ~ (spacing × curvature) / 2.
        let spacing = len / 2.0;
        assert!(size_t > 1e-3, "a tangential force needs torque: {size_t}");
        assert!(
            size_n <= 0.05 * size_t.max(spacing),
            "normal force needs torque {size_n:e} (tangential {size_t:e}, spacing {spacing:e})"
        );
        // The force ellipse is unbounded (or nearly) along the normal.
        let fe = dynamics.force_ellipse(&pose);
        assert!(
            fe.semi_major.is_none_or(|m| m > 20.0 * fe.semi_minor),
            "{fe:?}"
        );
        checked += 1;
    }
    assert!(checked >= 5);
}

#[test]
fn near_i_the_mass_matrix_grows_as_the_inverse_square_and_the_velocity_terms_as_the_fourth_power() {
    for design in case_designs() {
        let dynamics = Dynamics::new(&design, MassModel::defaults(&design));
        let on_i = common::config_on_input_singularity(&design, 0.3).expect("I has points");
        let q_star = [on_i.phi_rad(), on_i.psi_rad()];
        // Approach I along ψ from the side that assembles; σ shrinks as √δ.
        let mut series = Vec::new();
        for delta in [1e-4, 1e-6, 1e-8] {
            let found = [1.0, -1.0].into_iter().find_map(|side: f64| {
                dynamics
                    .pose_at([q_star[0], q_star[1] + side * delta], 1)
                    .ok()
            });
            let pose = found.expect("one side of I assembles");
            let m = dynamics.mass_matrix(&pose);
            let m_norm = (m[0][0] * m[0][0] + 2.0 * m[0][1] * m[0][1] + m[1][1] * m[1][1]).sqrt();
            let h = dynamics.velocity_torques(&pose, [1.0, 1.0]);
            series.push((pose.sine.abs(), m_norm, h[0].hypot(h[1])));
        }
        for w in series.windows(2) {
            let ds = (w[1].0 / w[0].0).ln();
            let slope_m = (w[1].1 / w[0].1).ln() / ds;
            let slope_h = (w[1].2 / w[0].2).ln() / ds;
            assert!(
                (slope_m + 2.0).abs() < 0.1,
                "{}: M ~ σ^{slope_m}",
                design.name()
            );
            assert!(
                (slope_h + 4.0).abs() < 0.1,
                "{}: h ~ σ^{slope_h}",
                design.name()
            );
        }
        // and exactly on I: refused by name, never a number.
        match dynamics.pose(&on_i) {
            Err(fivebar::dynamics::DynamicsError::InputSingular { .. }) => {}
            Ok(p) => assert!(p.sine.abs() < 1e-12, "on I, σ = {}", p.sine),
            Err(e) => panic!("{e}"),
        }
    }
}

/// A case study's avoiding and free shortened paths, as `fivebar demo` reported them.
fn demo_paths(case: &str) -> (Design, Vec<[f64; 6]>, Vec<[f64; 6]>) {
    let path = format!(
        "{}/screenshots/{case}/report.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let get = |k: &str| serde_json::from_value::<Vec<[f64; 6]>>(r[k].clone()).unwrap();
    (
        Design::builtin(case).unwrap(),
        get("path_avoiding"),
        get("path_not_avoiding"),
    )
}

/// The plan's input rates and torques at time `t`: q̇ = q′ṡ, q̈ = q′s̈ + q″ṡ², τ by inverse
/// dynamics (what the plan asks of the motors at any t, not only at its samples).
fn planned_rates_and_torques(
    dynamics: &Dynamics,
    plan: &TimedPlan,
    t: f64,
) -> ([f64; 2], [f64; 2]) {
    let (s, sd, sdd) = plan.timed.s_at(t);
    let p = plan.smoothed.input_path.at(s);
    let qd = [p.dq[0] * sd, p.dq[1] * sd];
    let qdd = [
        p.dq[0] * sdd + p.ddq[0] * sd * sd,
        p.dq[1] * sdd + p.ddq[1] * sd * sd,
    ];
    let pose = dynamics
        .pose_at(p.q, plan.smoothed.input_path.branch)
        .unwrap();
    (qd, dynamics.inverse_dynamics(&pose, qd, qdd))
}

fn timed(
    dynamics: &Dynamics,
    path: &[[f64; 6]],
    grid_points: usize,
    scheme: Discretization,
) -> TimedPlan {
    let options = TimingOptions {
        grid_points,
        discretization: scheme,
        ..Default::default()
    };
    time_path(dynamics, path, &dynamics.model().limits, &options, None).unwrap()
}

#[test]
fn power_balance_along_a_timed_switch_under_gravity() {
    // τ·q̇ = d(T + V)/dt with T and V from the bodies' positions only.
    for case in ["case1", "case2"] {
        let (design, path, _) = demo_paths(case);
        let model = lumpy_model(&design);
        let dynamics = Dynamics::new(&design, model);
        let plan = timed(&dynamics, &path, 400, Discretization::Interpolation);
        let branch = plan.smoothed.input_path.branch;
        let q_at = |t: f64| plan.smoothed.input_path.at(plan.timed.s_at(t).0).q;
        let energy = |t: f64, dt: f64| {
            let (qm, q0, qp) = (q_at(t - dt), q_at(t), q_at(t + dt));
            let qd = [(qp[0] - qm[0]) / (2.0 * dt), (qp[1] - qm[1]) / (2.0 * dt)];
            let kinetic = kinetic_energy_fd(&design, &model, q0, qd, branch);
            let pos = positions(&design, &model, q0, branch);
            let g = model.gravity_m_s2;
            let mut potential = -model.payload_kg * (g[0] * pos.p[0] + g[1] * pos.p[1]);
            for k in 0..4 {
                potential -= model.links[k].mass_kg * (g[0] * pos.com[k][0] + g[1] * pos.com[k][1]);
            }
            kinetic + potential
        };
        let mut checked = 0;
        let mut worst = 0.0f64;
        let grid = &plan.timed.grid;
        for w in grid.windows(2).step_by(7) {
            // the middle of a stage, where s̈ is constant on both sides
            let stage = w[1].t - w[0].t;
            let t = 0.5 * (w[0].t + w[1].t);
            let dt = stage * 1e-2;
            let de_dt = (energy(t + dt, dt) - energy(t - dt, dt)) / (2.0 * dt);
            let (qd, tau) = planned_rates_and_torques(&dynamics, &plan, t);
            let power = tau[0] * qd[0] + tau[1] * qd[1];
            let scale = tau[0].abs() * qd[0].abs() + tau[1].abs() * qd[1].abs();
            if scale < 1e-3 {
                continue;
            }
            let rel = (de_dt - power).abs() / scale;
            worst = worst.max(rel);
            checked += 1;
        }
        assert!(checked >= 40, "{case}: {checked} instants checked");
        // nested central differences at 1 % of a stage: ~1e-4 of the power's scale
        assert!(
            worst < 2e-3,
            "{case}: worst relative power imbalance {worst:e}"
        );
    }
}

#[test]
fn timed_switches_keep_every_limit_at_the_grid_are_bang_bang_and_converge() {
    for case in ["case1", "case2"] {
        let (design, path, _) = demo_paths(case);
        let dynamics = Dynamics::new(&design, MassModel::defaults(&design));
        let mut durations = Vec::new();
        for n in [250, 500, 1000, 2000] {
            let plan = timed(&dynamics, &path, n, Discretization::Interpolation);
            let r = plan.peak_ratio_on_grid;
            for (name, v) in [
                ("speed", r.speed),
                ("acceleration", r.acceleration),
                ("torque", r.torque),
            ] {
                assert!(v <= 1.0 + 1e-9, "{case} N={n}: {name} at {v} of its limit");
            }
            assert!(
                plan.active_fraction >= 0.95,
                "{case} N={n}: active {}",
                plan.active_fraction
            );
            // the length and the ends are the path's
            assert!(plan.smoothing.length_change.abs() < 0.01);
            durations.push(plan.duration_s);
        }
        let steps: Vec<f64> = durations.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
        assert!(
            steps.windows(2).all(|s| s[1] < s[0]),
            "{case}: durations {durations:?} do not converge"
        );
        let last = durations[durations.len() - 1];
        assert!(
            steps[steps.len() - 1] < 0.01 * last,
            "{case}: {durations:?}"
        );
        // Collocation imposes less, so it cannot take longer at the same grid.
        let col = timed(&dynamics, &path, 1000, Discretization::Collocation);
        assert!(
            col.duration_s <= durations[2] + 1e-12,
            "{} vs {}",
            col.duration_s,
            durations[2]
        );
    }
}

#[test]
fn simulating_the_computed_torques_reproduces_the_planned_switch() {
    for case in ["case1", "case2"] {
        let (design, path, _) = demo_paths(case);
        let dynamics = Dynamics::new(&design, MassModel::defaults(&design));
        let plan = timed(&dynamics, &path, 1000, Discretization::Interpolation);
        let samples = &plan.samples;
        let rate = plan.options.rate_hz;
        // the controller's torque: the 1 kHz samples, linearly interpolated
        let tau_at = |t: f64| {
            let k = ((t * rate).floor() as usize).min(samples.len() - 2);
            let (a, b) = (&samples[k], &samples[k + 1]);
            let w = if b.t > a.t {
                ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            [
                a.tau[0] + w * (b.tau[0] - a.tau[0]),
                a.tau[1] + w * (b.tau[1] - a.tau[1]),
            ]
        };
        let start = State {
            q: samples[0].q,
            qd: [0.0, 0.0],
        };
        let duration = plan.duration_s;
        let run = |dt: f64| {
            simulate(
                &dynamics,
                plan.smoothed.input_path.branch,
                start,
                duration,
                dt,
                tau_at,
            )
            .unwrap()
        };
        let deviation = |states: &[(f64, State)]| {
            states
                .iter()
                .map(|(t, s)| {
                    let planned = plan.smoothed.input_path.at(plan.timed.s_at(*t).0).q;
                    (s.q[0] - planned[0]).abs().max((s.q[1] - planned[1]).abs())
                })
                .fold(0.0, f64::max)
        };
        let fine = deviation(&run(2.5e-5));
        let coarse = deviation(&run(1e-4));
        let exact_tau = |t: f64| planned_rates_and_torques(&dynamics, &plan, t).1;
        // Under the plan's own torque τ(t) (evaluated at any t) the simulation converges to
        // the plan as the step shrinks: the timed trajectory is a solution of the dynamics.
        let exact_dev = |dt: f64| {
            deviation(
                &simulate(
                    &dynamics,
                    plan.smoothed.input_path.branch,
                    start,
                    duration,
                    dt,
                    exact_tau,
                )
                .unwrap(),
            )
        };
        let (dev_coarse, dev_fine) = (exact_dev(1e-4), exact_dev(2.5e-5));
        assert!(
            dev_fine < 1e-4,
            "{case}: {dev_fine:e} rad off the plan under its own torques"
        );
        // RK4 across the stage switches of s̈ (jumps of q̈) is first order there: at least 3×
        // better for a 4× smaller step.
        assert!(
            dev_fine * 3.0 < dev_coarse,
            "{case}: {dev_coarse:e} → {dev_fine:e}"
        );
        // First-order prediction of the deviation the sampling causes: e″ = M⁻¹ δτ, δτ the
        // torque the 1 kHz interpolation misses, integrated twice (the state's own feedback
        // through M and h is second order in δτ).
        let h = 1e-5;
        let steps = (duration / h) as usize;
        let (mut v_e, mut e, mut predicted) = ([0.0f64; 2], [0.0f64; 2], 0.0f64);
        for k in 0..steps {
            let t = (k as f64 + 0.5) * h;
            let (s, _, _) = plan.timed.s_at(t);
            let p = plan.smoothed.input_path.at(s);
            let pose = dynamics
                .pose_at(p.q, plan.smoothed.input_path.branch)
                .unwrap();
            let m = dynamics.mass_matrix(&pose);
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            let (a, b) = (exact_tau(t), tau_at(t));
            let d = [b[0] - a[0], b[1] - a[1]];
            let acc = [
                (m[1][1] * d[0] - m[0][1] * d[1]) / det,
                (m[0][0] * d[1] - m[1][0] * d[0]) / det,
            ];
            for j in 0..2 {
                v_e[j] += acc[j] * h;
                e[j] += v_e[j] * h;
            }
            predicted = predicted.max(e[0].abs()).max(e[1].abs());
        }
        // Under the 1 kHz samples a controller is fed, the deviation is what the sampling
        // misses: the first-order prediction above, grown by the open-loop feedback of the
        // state error (seen: ×0.75 for Case 1's 0.58 s, ×3.3 for Case 2's 2.5 s switch).
        assert!(
            fine <= 4.0 * predicted + 1e-4,
            "{case}: {fine:e} rad vs predicted {predicted:e}"
        );
        assert!(
            fine >= 0.25 * predicted,
            "{case}: {fine:e} rad, prediction {predicted:e} too big"
        );
        assert!(fine < 1e-2, "{case}: {fine:e} rad");
        assert!(
            (coarse - fine).abs() < 0.01 * fine,
            "{case}: RK4 not converged: {coarse:e} vs {fine:e}"
        );
    }
}

#[test]
fn a_path_across_i_or_on_it_gets_the_named_error() {
    let design = Design::builtin("case1").unwrap();
    let dynamics = Dynamics::new(&design, MassModel::defaults(&design));
    // Both assembly branches at the same inputs: a path between them crosses I.
    let fk = design.forward_kinematics(1.2, 0.4).unwrap();
    let path = [fk[0].config.z, fk[1].config.z];
    let e = time_path(
        &dynamics,
        &path,
        &MotorLimits::default(),
        &TimingOptions::default(),
        None,
    )
    .unwrap_err();
    assert!(
        matches!(e, TimePlanError::CrossesInputSingularity { .. }),
        "{e}"
    );
    // A path that starts exactly on I.
    let collinear = common::collinear_design();
    let on_i = common::COLLINEAR_ON_I;
    let next = collinear.fk_on_branch(0.0, 0.01, 1).unwrap();
    let d = Dynamics::new(&collinear, MassModel::defaults(&collinear));
    let e = time_path(
        &d,
        &[on_i, next.z],
        &MotorLimits::default(),
        &TimingOptions::default(),
        None,
    )
    .unwrap_err();
    assert!(
        matches!(e, TimePlanError::Timing(fivebar::dynamics::TimingError::InputSingular { s, .. }) if s == 0.0),
        "{e}"
    );
    // Limits that are not limits.
    let bad = MotorLimits {
        max_torque: [-1.0, 1.0],
        ..MotorLimits::default()
    };
    let (_, path, _) = demo_paths("case1");
    let e = time_path(&dynamics, &path, &bad, &TimingOptions::default(), None).unwrap_err();
    assert!(e.to_string().contains("max_torque"), "{e}");
    // A torque limit below what the path needs at rest under gravity: named with its s.
    let mut model = MassModel::defaults(&design);
    model.gravity_m_s2 = [0.0, -9.81];
    let heavy = Dynamics::new(&design, model);
    let weak = MotorLimits {
        max_torque: [0.01, 0.01],
        ..MotorLimits::default()
    };
    let e = time_path(&heavy, &path, &weak, &TimingOptions::default(), None).unwrap_err();
    assert!(
        matches!(
            e,
            TimePlanError::Timing(fivebar::dynamics::TimingError::Infeasible { .. })
        ),
        "{e}"
    );
    assert!(e.to_string().contains("s = "), "{e}");
}

#[test]
fn an_end_effector_speed_limit_slows_the_switch_and_holds() {
    let (design, path, _) = demo_paths("case1");
    let dynamics = Dynamics::new(&design, MassModel::defaults(&design));
    let free = timed(&dynamics, &path, 1000, Discretization::Interpolation);
    // The unlimited switch's top speed of P, from the sampled positions (central differences).
    let top_speed = |plan: &TimedPlan| {
        plan.samples
            .windows(3)
            .map(|w| {
                let dt = w[2].t - w[0].t;
                (w[2].p[0] - w[0].p[0]).hypot(w[2].p[1] - w[0].p[1]) / dt
            })
            .fold(0.0, f64::max)
    };
    let v_free = top_speed(&free);
    let limit = 0.5 * v_free;
    let limits = MotorLimits {
        max_end_effector_speed: Some(limit),
        ..dynamics.model().limits
    };
    let options = TimingOptions::default();
    let slow = time_path(&dynamics, &path, &limits, &options, None).unwrap();
    assert!(
        slow.duration_s > free.duration_s,
        "{} vs {}",
        slow.duration_s,
        free.duration_s
    );
    // P never exceeds the limit (1 % for the differences and between grid points).
    let v = top_speed(&slow);
    assert!(v <= 1.01 * limit, "P at {v} m/s, limit {limit}");
    assert!(
        v >= 0.95 * limit,
        "the limit binds: top speed {v} of {limit}"
    );
}

#[test]
fn a_configuration_exactly_on_i_is_refused_by_name_and_its_neighbours_carry_their_branch() {
    let design = common::collinear_design();
    let dynamics = Dynamics::new(&design, MassModel::defaults(&design));
    let on_i = Config {
        z: common::COLLINEAR_ON_I,
    };
    assert_eq!(
        dynamics.pose(&on_i),
        Err(fivebar::dynamics::DynamicsError::InputSingular { sine: 0.0 })
    );
    // Just off I along ψ: both branches assemble, each with a small sine of its own sign.
    for sol in design.forward_kinematics(0.0, 1e-3).unwrap() {
        let pose = dynamics.pose(&sol.config).unwrap();
        assert!(
            pose.sine.abs() > 0.0 && pose.sine.abs() < 0.1,
            "{}",
            pose.sine
        );
        assert_eq!(pose.sine.signum() as i8, sol.branch);
    }
}
