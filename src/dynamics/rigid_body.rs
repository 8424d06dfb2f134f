//! Inverse dynamics, mass matrix and statics of the five-bar in its inputs q = (φ, ψ).
//!
//! Conventions: base frame, SI units (the design's lengths in metres), angles in radians.
//! A [`Pose`] is a configuration with its joints and the angles θ₁ of CF and θ₂ of DF; a
//! [`Motion`] adds the velocities and accelerations of every body for given (q̇, q̈).
//!
//! The passive rates come from the loop closure C + l₂e(θ₁) = D + l₄e(θ₂) differentiated once
//! and twice: a 2×2 system whose determinant is −l₂l₄ sin(θ₂ − θ₁), zero exactly when C, F, D
//! are collinear, which is the input singularity I (on C, g = 4(p² + q²) l₂l₄ sin(θ₂ − θ₁)).
//! Torques follow by d'Alembert's principle: τⱼ = Σₖ mₖ(aₖ − g)·vₖ⁽ʲ⁾ + Iₖ αₖ ωₖ⁽ʲ⁾ + I_rⱼ q̈ⱼ,
//! with vₖ⁽ʲ⁾, ωₖ⁽ʲ⁾ the body's velocity for q̇ = eⱼ. So τ = M(q)q̈ + h(q, q̇) + G(q) with
//! M = Σ mₖ Jₖᵀ Jₖ + Iₖ Jωₖᵀ Jωₖ + diag(I_r), h quadratic in q̇ (the Coriolis and centrifugal
//! terms C(q, q̇)q̇) and G the gravity torques.
//!
//! Near I, with σ = |sin(θ₂ − θ₁)|: the passive rates and J_P grow as 1/σ, M as 1/σ² (two
//! velocities), h as 1/σ⁴ at a fixed q̇ (a passive acceleration θ̇²/σ ~ 1/σ³ times a virtual
//! velocity ~ 1/σ), G and the statics torque J_Pᵀf of a generic force as 1/σ; exactly on I
//! they are refused with [`DynamicsError::InputSingular`] (`docs/dynamics.md`).

use serde::Serialize;

use crate::model::config::{cross, sub};
use crate::model::{Config, Design, KinematicsError, VelocityEllipse};

use super::mass_model::MassModel;

/// Why a dynamic quantity is not available.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// C, F, D collinear: the passive rates, the mass matrix and the torques are unbounded.
    #[error(
        "the configuration is on the input singularity I (C, F, D collinear, sin(θ₂ − θ₁) = \
         {sine:e}): the mass matrix and the torques are unbounded there"
    )]
    InputSingular {
        /// sin(θ₂ − θ₁) at the configuration.
        sine: f64,
    },
    /// The inputs do not assemble on the asked branch.
    #[error("no configuration at these inputs: {0}")]
    Kinematics(#[from] KinematicsError),
}

/// A configuration with what the dynamics needs of it, base frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Pose {
    /// φ, ψ, radians.
    pub q: [f64; 2],
    /// A, B, C, D, F, P.
    pub joints: crate::model::Joints,
    /// Angle of C → F, radians.
    pub theta_cf: f64,
    /// Angle of D → F, radians.
    pub theta_df: f64,
    /// sin(θ_DF − θ_CF): zero on I, its sign the assembly branch.
    pub sine: f64,
}

/// Velocities and accelerations of every body at a pose, base frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Motion {
    /// Centre-of-mass velocities of AC, BD, CF, DF, m/s.
    pub com_velocity: [[f64; 2]; 4],
    /// Centre-of-mass accelerations, m/s².
    pub com_acceleration: [[f64; 2]; 4],
    /// Angular velocities, rad/s.
    pub omega: [f64; 4],
    /// Angular accelerations, rad/s².
    pub alpha: [f64; 4],
    /// Velocity of P, m/s.
    pub p_velocity: [f64; 2],
    /// Acceleration of P, m/s².
    pub p_acceleration: [f64; 2],
}

/// The force ellipse {f : |J_Pᵀ f| ≤ 1 N·m} at P, the dual of the velocity ellipse: its axes
/// are the velocity ellipse's, its semi-axes the reciprocals.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ForceEllipse {
    /// Largest force held per unit torque, N/(N·m): 1/σ₂; `None` (unbounded) at an output
    /// singularity, where a force along the bound's normal needs no torque.
    pub semi_major: Option<f64>,
    /// Smallest, 1/σ₁.
    pub semi_minor: f64,
    /// Direction of the major axis from the base +x axis, radians in (−π/2, π/2].
    pub major_axis_angle_rad: f64,
}

/// A design with its mass model: every dynamic quantity of it.
#[derive(Clone, Debug)]
pub struct Dynamics {
    design: Design,
    model: MassModel,
}

fn perp(v: [f64; 2]) -> [f64; 2] {
    [-v[1], v[0]]
}

fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

fn scale(k: f64, v: [f64; 2]) -> [f64; 2] {
    [k * v[0], k * v[1]]
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn unit(angle: f64) -> [f64; 2] {
    [angle.cos(), angle.sin()]
}

impl Dynamics {
    /// The dynamics of `design` under `model`.
    pub fn new(design: &Design, model: MassModel) -> Self {
        Self {
            design: design.clone(),
            model,
        }
    }

    /// The design.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// The mass model.
    pub fn model(&self) -> &MassModel {
        &self.model
    }

    /// The pose of a configuration on C (its inputs and joints).
    pub fn pose(&self, config: &Config) -> Result<Pose, DynamicsError> {
        let joints = self.design.joints(config);
        let p = self.design.params();
        let e1 = scale(1.0 / p.l2, sub(joints.f, joints.c));
        let e2 = scale(1.0 / p.l4, sub(joints.f, joints.d));
        let sine = cross(e1, e2);
        let pose = Pose {
            q: [config.phi_rad(), config.psi_rad()],
            joints,
            theta_cf: e1[1].atan2(e1[0]),
            theta_df: e2[1].atan2(e2[0]),
            sine,
        };
        if sine == 0.0 || !sine.is_finite() {
            return Err(DynamicsError::InputSingular { sine });
        }
        Ok(pose)
    }

    /// The pose at inputs `q` on assembly branch `branch` (±1, `model::FkSolution::branch`).
    pub fn pose_at(&self, q: [f64; 2], branch: i8) -> Result<Pose, DynamicsError> {
        let config = self.design.fk_on_branch(q[0], q[1], branch)?;
        self.pose(&config)
    }

    /// Velocities and accelerations of every body for input rates `qd` and accelerations `qdd`.
    pub fn motion(&self, pose: &Pose, qd: [f64; 2], qdd: [f64; 2]) -> Motion {
        let p = self.design.params();
        let j = &pose.joints;
        let (ephi, epsi) = (unit(pose.q[0]), unit(pose.q[1]));
        let (e1, e2) = (unit(pose.theta_cf), unit(pose.theta_df));
        let c_vel = scale(p.l1 * qd[0], perp(ephi));
        let d_vel = scale(p.l3 * qd[1], perp(epsi));
        let c_acc = add(
            scale(p.l1 * qdd[0], perp(ephi)),
            scale(-p.l1 * qd[0] * qd[0], ephi),
        );
        let d_acc = add(
            scale(p.l3 * qdd[1], perp(epsi)),
            scale(-p.l3 * qd[1] * qd[1], epsi),
        );
        // l2 θ̇1 ⊥e1 − l4 θ̇2 ⊥e2 = w: columns k1 = l2 ⊥e1, k2 = −l4 ⊥e2.
        let k1 = scale(p.l2, perp(e1));
        let k2 = scale(-p.l4, perp(e2));
        let det = cross(k1, k2);
        let solve = |w: [f64; 2]| [cross(w, k2) / det, cross(k1, w) / det];
        let [w1, w2] = solve(sub(d_vel, c_vel));
        let rhs = add(
            sub(d_acc, c_acc),
            sub(scale(p.l2 * w1 * w1, e1), scale(p.l4 * w2 * w2, e2)),
        );
        let [a1, a2] = solve(rhs);
        let origin_vel = [[0.0; 2], [0.0; 2], c_vel, d_vel];
        let origin_acc = [[0.0; 2], [0.0; 2], c_acc, d_acc];
        let frame = [ephi, epsi, e1, e2];
        let omega = [qd[0], qd[1], w1, w2];
        let alpha = [qdd[0], qdd[1], a1, a2];
        let point = |k: usize, r: [f64; 2]| {
            // r: the point relative to the link's origin, base frame
            let vel = add(origin_vel[k], scale(omega[k], perp(r)));
            let acc = add(
                origin_acc[k],
                add(scale(alpha[k], perp(r)), scale(-omega[k] * omega[k], r)),
            );
            (vel, acc)
        };
        let mut com_velocity = [[0.0; 2]; 4];
        let mut com_acceleration = [[0.0; 2]; 4];
        for k in 0..4 {
            let [along, normal] = self.model.links[k].com_in_link;
            let r = add(scale(along, frame[k]), scale(normal, perp(frame[k])));
            (com_velocity[k], com_acceleration[k]) = point(k, r);
        }
        let (p_velocity, p_acceleration) = point(2, sub(j.p, j.c));
        Motion {
            com_velocity,
            com_acceleration,
            omega,
            alpha,
            p_velocity,
            p_acceleration,
        }
    }

    /// τ = M(q)q̈ + C(q, q̇)q̇ + G(q), N·m, at a pose (gravity included when `with_gravity`).
    fn torques(&self, pose: &Pose, qd: [f64; 2], qdd: [f64; 2], with_gravity: bool) -> [f64; 2] {
        let m = &self.model;
        let g = if with_gravity {
            m.gravity_m_s2
        } else {
            [0.0; 2]
        };
        let actual = self.motion(pose, qd, qdd);
        let mut tau = [
            m.rotor_inertia_kg_m2[0] * qdd[0],
            m.rotor_inertia_kg_m2[1] * qdd[1],
        ];
        for (jj, t) in tau.iter_mut().enumerate() {
            let mut unit_rate = [0.0; 2];
            unit_rate[jj] = 1.0;
            let virt = self.motion(pose, unit_rate, [0.0; 2]);
            for k in 0..4 {
                let body = &m.links[k];
                *t += body.mass_kg * dot(sub(actual.com_acceleration[k], g), virt.com_velocity[k])
                    + body.inertia_kg_m2 * actual.alpha[k] * virt.omega[k];
            }
            *t += m.payload_kg * dot(sub(actual.p_acceleration, g), virt.p_velocity);
        }
        tau
    }

    /// Inverse dynamics: the motor torques that give input rates `qd` and accelerations `qdd`
    /// at `pose`, gravity included, N·m.
    pub fn inverse_dynamics(&self, pose: &Pose, qd: [f64; 2], qdd: [f64; 2]) -> [f64; 2] {
        self.torques(pose, qd, qdd, true)
    }

    /// The velocity-product torques h(q, q̇) = C(q, q̇)q̇ (no gravity, no acceleration).
    pub fn velocity_torques(&self, pose: &Pose, qd: [f64; 2]) -> [f64; 2] {
        self.torques(pose, qd, [0.0; 2], false)
    }

    /// The gravity torques G(q).
    pub fn gravity_torques(&self, pose: &Pose) -> [f64; 2] {
        self.torques(pose, [0.0; 2], [0.0; 2], true)
    }

    /// M(q)·v without gravity or velocity terms (what TOPP-RA's coefficients need).
    pub fn inertia_times(&self, pose: &Pose, v: [f64; 2]) -> [f64; 2] {
        self.torques(pose, [0.0; 2], v, false)
    }

    /// The mass matrix M(q), kg·m², symmetric positive definite off I.
    pub fn mass_matrix(&self, pose: &Pose) -> [[f64; 2]; 2] {
        let c0 = self.inertia_times(pose, [1.0, 0.0]);
        let c1 = self.inertia_times(pose, [0.0, 1.0]);
        [[c0[0], c1[0]], [c0[1], c1[1]]]
    }

    /// J_P = ∂P/∂q at a pose, m/rad (base frame; columns φ, ψ).
    pub fn p_jacobian(&self, pose: &Pose) -> [[f64; 2]; 2] {
        let v0 = self.motion(pose, [1.0, 0.0], [0.0; 2]).p_velocity;
        let v1 = self.motion(pose, [0.0, 1.0], [0.0; 2]).p_velocity;
        [[v0[0], v1[0]], [v0[1], v1[1]]]
    }

    /// Statics: the motor torques that hold a force `f_at_p` (N, base frame) applied at P,
    /// τ = J_Pᵀ f (the torques the motors exert against the force; sign: work done on P).
    pub fn statics(&self, pose: &Pose, f_at_p: [f64; 2]) -> [f64; 2] {
        let j = self.p_jacobian(pose);
        [
            j[0][0] * f_at_p[0] + j[1][0] * f_at_p[1],
            j[0][1] * f_at_p[0] + j[1][1] * f_at_p[1],
        ]
    }

    /// The force ellipse at a pose.
    pub fn force_ellipse(&self, pose: &Pose) -> ForceEllipse {
        let v = VelocityEllipse::from_jacobian(&self.p_jacobian(pose));
        let mut angle = v.major_axis_angle_rad + std::f64::consts::FRAC_PI_2;
        if angle > std::f64::consts::FRAC_PI_2 {
            angle -= std::f64::consts::PI;
        }
        ForceEllipse {
            semi_major: (v.semi_minor > 0.0).then(|| 1.0 / v.semi_minor),
            semi_minor: 1.0 / v.semi_major,
            major_axis_angle_rad: angle,
        }
    }

    /// Kinetic energy ½ q̇ᵀ M q̇, J.
    pub fn kinetic_energy(&self, pose: &Pose, qd: [f64; 2]) -> f64 {
        let mq = self.inertia_times(pose, qd);
        0.5 * (qd[0] * mq[0] + qd[1] * mq[1])
    }
}
