//! Forward dynamics: the motion the motors' torques produce, integrated from a state, for
//! checking a timed trajectory against the physics it was computed from.
//!
//! Conventions: q = (φ, ψ) radians on one assembly branch, SI units; q̈ = M(q)⁻¹(τ − h(q, q̇)
//! − G(q)) by classical fourth-order Runge–Kutta at a fixed step.

use super::rigid_body::{Dynamics, DynamicsError};

/// A state (q, q̇).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Inputs, rad.
    pub q: [f64; 2],
    /// Rates, rad/s.
    pub qd: [f64; 2],
}

/// q̈ at a state under torques `tau`.
pub fn forward_dynamics(
    dynamics: &Dynamics,
    branch: i8,
    state: &State,
    tau: [f64; 2],
) -> Result<[f64; 2], DynamicsError> {
    let pose = dynamics.pose_at(state.q, branch)?;
    let m = dynamics.mass_matrix(&pose);
    let h = dynamics.velocity_torques(&pose, state.qd);
    let g = dynamics.gravity_torques(&pose);
    let r = [tau[0] - h[0] - g[0], tau[1] - h[1] - g[1]];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    Ok([
        (m[1][1] * r[0] - m[0][1] * r[1]) / det,
        (m[0][0] * r[1] - m[1][0] * r[0]) / det,
    ])
}

/// Integrates from `start` over [0, duration] with step `dt` under torques `tau(t)`; returns
/// the states at every step (the first is `start`).
pub fn simulate(
    dynamics: &Dynamics,
    branch: i8,
    start: State,
    duration: f64,
    dt: f64,
    tau: impl Fn(f64) -> [f64; 2],
) -> Result<Vec<(f64, State)>, DynamicsError> {
    let steps = (duration / dt).ceil().max(1.0) as usize;
    let h = duration / steps as f64;
    let mut out = Vec::with_capacity(steps + 1);
    let mut s = start;
    out.push((0.0, s));
    let deriv = |t: f64, s: &State| -> Result<([f64; 2], [f64; 2]), DynamicsError> {
        Ok((s.qd, forward_dynamics(dynamics, branch, s, tau(t))?))
    };
    let step = |s: &State, k: &([f64; 2], [f64; 2]), f: f64| State {
        q: [s.q[0] + f * k.0[0], s.q[1] + f * k.0[1]],
        qd: [s.qd[0] + f * k.1[0], s.qd[1] + f * k.1[1]],
    };
    for i in 0..steps {
        let t = i as f64 * h;
        let k1 = deriv(t, &s)?;
        let k2 = deriv(t + 0.5 * h, &step(&s, &k1, 0.5 * h))?;
        let k3 = deriv(t + 0.5 * h, &step(&s, &k2, 0.5 * h))?;
        let k4 = deriv(t + h, &step(&s, &k3, h))?;
        for j in 0..2 {
            s.q[j] += h / 6.0 * (k1.0[j] + 2.0 * k2.0[j] + 2.0 * k3.0[j] + k4.0[j]);
            s.qd[j] += h / 6.0 * (k1.1[j] + 2.0 * k2.1[j] + 2.0 * k3.1[j] + k4.1[j]);
        }
        out.push((t + h, s));
    }
    Ok(out)
}
