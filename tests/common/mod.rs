//! Shared helpers for the integration tests: a seeded RNG, random valid designs, and
//! constructions of configurations on the singular curves; running the binary (`cli`);
//! image snapshots (`snapshot`).
#![allow(dead_code)]

use fivebar::model::{Config, Design, DesignParams};

/// SplitMix64: small, seeded, reproducible (the library's one, `nag::rng::SplitMix64`).
pub use fivebar::nag::rng::SplitMix64 as Rng;

/// Parameters drawn from ranges typical of real five-bars (not necessarily valid).
pub fn random_params(rng: &mut Rng) -> DesignParams {
    DesignParams {
        a_x: rng.uniform(-1.0, 1.0),
        a_y: rng.uniform(-1.0, 1.0),
        b_x: rng.uniform(-1.0, 1.0),
        b_y: rng.uniform(-1.0, 1.0),
        l1: rng.uniform(0.2, 1.5),
        l2: rng.uniform(0.2, 1.5),
        l3: rng.uniform(0.2, 1.5),
        l4: rng.uniform(0.2, 1.5),
        p: rng.uniform(-1.0, 1.0),
        q: rng.uniform(-1.0, 1.0),
    }
}

/// The next valid random design.
pub fn random_design(rng: &mut Rng) -> Design {
    loop {
        if let Ok(d) = Design::new("random", random_params(rng)) {
            return d;
        }
    }
}

/// The width of the |CD| interval on which the design assembles: the overlap of the range |CD|
/// sweeps over all inputs with [|l2 − l4|, l2 + l4]. The largest fold distance δ is half of it;
/// a valid design may assemble on a sliver only (widths of 1e-5 occur among random designs),
/// where random draws find no configuration at all.
pub fn assembly_width(design: &Design) -> f64 {
    let p = design.params();
    let (lo, hi) = design.cd_range();
    hi.min(p.l2 + p.l4) - lo.max((p.l2 - p.l4).abs())
}

/// The paper's designs followed by `n_random` random ones.
pub fn test_designs(seed: u64, n_random: usize) -> Vec<Design> {
    let mut rng = Rng::new(seed);
    let mut v = vec![
        Design::builtin("case1").unwrap(),
        Design::builtin("case2").unwrap(),
    ];
    v.extend((0..n_random).map(|_| random_design(&mut rng)));
    v
}

pub fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Intersections of two circles (canonical or any frame), `None` if they miss.
pub fn circles(c0: [f64; 2], r0: f64, c1: [f64; 2], r1: f64) -> Option<[[f64; 2]; 2]> {
    let d = dist2(c0, c1);
    if d > r0 + r1 || d < (r0 - r1).abs() || d == 0.0 {
        return None;
    }
    let e = [(c1[0] - c0[0]) / d, (c1[1] - c0[1]) / d];
    let a = (r0 * r0 - r1 * r1 + d * d) / (2.0 * d);
    let h = (r0 * r0 - a * a).max(0.0).sqrt();
    Some([
        [c0[0] + a * e[0] - h * e[1], c0[1] + a * e[1] + h * e[0]],
        [c0[0] + a * e[0] + h * e[1], c0[1] + a * e[1] - h * e[0]],
    ])
}

/// A configuration with C, D, F collinear (on I), built geometrically in the canonical frame,
/// trying φ over a grid. Returns the configuration (base frame).
pub fn config_on_input_singularity(design: &Design, start: f64) -> Option<Config> {
    let d = *design.params();
    let b = [design.ground_length(), 0.0];
    let frame = *design.frame();
    for k in 0..64 {
        let phi_c = start + f64::from(k) * std::f64::consts::TAU / 64.0;
        let c = [d.l1 * phi_c.cos(), d.l1 * phi_c.sin()];
        // Stretched dyad: D on the circle of radius l2 + l4 about C.
        for (r, sign) in [
            (d.l2 + d.l4, 1.0),
            ((d.l2 - d.l4).abs(), (d.l2 - d.l4).signum()),
        ] {
            let Some(ds) = circles(c, r, b, d.l3) else {
                continue;
            };
            let dj = ds[0];
            let n = dist2(c, dj);
            let f = [
                c[0] + sign * d.l2 * (dj[0] - c[0]) / n,
                c[1] + sign * d.l2 * (dj[1] - c[1]) / n,
            ];
            let u = [(f[0] - c[0]) / d.l2, (f[1] - c[1]) / d.l2];
            let p = [
                c[0] + d.p * u[0] - d.q * u[1],
                c[1] + d.q * u[0] + d.p * u[1],
            ];
            let psi_c = (dj[1] - b[1]).atan2(dj[0] - b[0]);
            return Some(Config::from_angles(
                frame.point_to_base(p),
                frame.angle_to_base(phi_c),
                frame.angle_to_base(psi_c),
            ));
        }
    }
    None
}

/// A configuration with A, C, P collinear (an output singularity), canonical construction.
pub fn config_on_acp_singularity(design: &Design, start: f64) -> Option<Config> {
    let d = *design.params();
    let b = [design.ground_length(), 0.0];
    let frame = *design.frame();
    let rho = design.coupler_radius();
    for k in 0..64 {
        let phi_c = start + f64::from(k) * std::f64::consts::TAU / 64.0;
        let e = [phi_c.cos(), phi_c.sin()];
        let c = [d.l1 * e[0], d.l1 * e[1]];
        for sign in [1.0, -1.0] {
            let p = [c[0] + sign * rho * e[0], c[1] + sign * rho * e[1]];
            let s = d.p * d.p + d.q * d.q;
            let pc = [p[0] - c[0], p[1] - c[1]];
            let u = [
                (d.p * pc[0] + d.q * pc[1]) / s,
                (d.p * pc[1] - d.q * pc[0]) / s,
            ];
            let f = [c[0] + d.l2 * u[0], c[1] + d.l2 * u[1]];
            let Some(ds) = circles(b, d.l3, f, d.l4) else {
                continue;
            };
            let dj = ds[0];
            let psi_c = (dj[1] - b[1]).atan2(dj[0] - b[0]);
            return Some(Config::from_angles(
                frame.point_to_base(p),
                frame.angle_to_base(phi_c),
                frame.angle_to_base(psi_c),
            ));
        }
    }
    None
}

/// A configuration with B, D, F collinear (the other output singularity): F on the circle
/// of radius l3 ± l4 about B, then C from the left chain.
pub fn config_on_bdf_singularity(design: &Design, start: f64) -> Option<Config> {
    let d = *design.params();
    let b = [design.ground_length(), 0.0];
    let frame = *design.frame();
    for k in 0..64 {
        let psi_c = start + f64::from(k) * std::f64::consts::TAU / 64.0;
        let e = [psi_c.cos(), psi_c.sin()];
        let dj = [b[0] + d.l3 * e[0], b[1] + d.l3 * e[1]];
        for sign in [1.0, -1.0] {
            let f = [dj[0] + sign * d.l4 * e[0], dj[1] + sign * d.l4 * e[1]];
            // C on the circle l1 about A with |CF| = l2.
            let Some(cs) = circles([0.0, 0.0], d.l1, f, d.l2) else {
                continue;
            };
            let c = cs[0];
            let u = [(f[0] - c[0]) / d.l2, (f[1] - c[1]) / d.l2];
            let p = [
                c[0] + d.p * u[0] - d.q * u[1],
                c[1] + d.q * u[0] + d.p * u[1],
            ];
            let phi_c = c[1].atan2(c[0]);
            return Some(Config::from_angles(
                frame.point_to_base(p),
                frame.angle_to_base(phi_c),
                frame.angle_to_base(psi_c),
            ));
        }
    }
    None
}

/// The solution in `candidates` nearest to `to` in R^6.
pub fn nearest(candidates: &[Config], to: &Config) -> Config {
    *candidates
        .iter()
        .min_by(|a, b| a.distance(to).total_cmp(&b.distance(to)))
        .expect("no candidates")
}
pub mod cli;
pub mod snapshot;

/// A design whose joints lie on the x axis at φ = ψ = 0 in exact arithmetic: A = 0,
/// C = (1, 0), F = (2, 0), D = (4, 0), B = (3, 0); C, F, D are collinear exactly there, and
/// [`COLLINEAR_ON_I`] is that configuration (P = C + p e₁ + q e₁⊥), on I with g = 0 exactly.
#[allow(dead_code)]
pub fn collinear_design() -> Design {
    Design::new(
        "collinear",
        fivebar::model::DesignParams {
            a_x: 0.0,
            a_y: 0.0,
            b_x: 3.0,
            b_y: 0.0,
            l1: 1.0,
            l2: 1.0,
            l3: 1.0,
            l4: 2.0,
            p: 0.5,
            q: 0.25,
        },
    )
    .unwrap()
}

/// The configuration of [`collinear_design`] on I.
#[allow(dead_code)]
pub const COLLINEAR_ON_I: [f64; 6] = [1.5, 0.25, 1.0, 0.0, 1.0, 0.0];
