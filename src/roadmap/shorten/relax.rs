//! The elastic relaxation: projected Gauss–Newton steps of Σ|q_{k+1} − q_k|² over the
//! tangent planes (block-tridiagonal 2 × 2 solve per free run), with the kerf as an
//! active-set constraint (holds), the Lipschitz reuse of known distances to I, and the plain
//! (unconstrained) geodesic step the unit test checks against.

use super::*;

impl Shortener {
    /// Projected Gauss–Newton relaxation towards the discrete geodesic (module docs, stage 3).
    pub(super) fn relax(
        &self,
        mut nodes: Vec<Node>,
        control: &Control,
    ) -> Result<(Vec<Node>, usize), ShortenError> {
        let h = self.options.spacing;
        let n = nodes.len();
        let mut length = polyline_length(&nodes.iter().map(|p| p.z).collect::<Vec<_>>());
        let mut best = length;
        let mut best_nodes = nodes.clone();
        let mut stale = 0;
        let max = self.options.max_relax_iterations;
        control.begin(max);
        // Nearest-sample distances, reused while points stay within their margin.
        let mut known: Vec<Known> = nodes.par_iter().map(|p| self.known_at(&p.z)).collect();
        for it in 0..max {
            if control.cancelled() {
                return Err(ShortenError::Cancelled);
            }
            control.set_done(it);
            let bases: Vec<Option<[[f64; 6]; 2]>> = nodes
                .par_iter()
                .map(|p| {
                    if p.pinned {
                        None
                    } else {
                        self.design.tangent_basis(&p.z)
                    }
                })
                .collect();
            let moves = self.constrained_geodesic_step(&nodes, &bases, &mut known);
            // Clamp, project, push out of the kerf.
            let candidate: Vec<([f64; 6], Known)> = (0..n)
                .into_par_iter()
                .map(|k| {
                    let Some(v) = moves[k] else {
                        return (nodes[k].z, known[k]);
                    };
                    let norm = dot(&v, &v).sqrt();
                    let v = if norm > 0.5 * h {
                        v.map(|x| x * 0.5 * h / norm)
                    } else {
                        v
                    };
                    let target = add(&nodes[k].z, &v, 1.0);
                    match self.design.project_onto_c(&target) {
                        Ok(p) if p.distance <= 0.5 * h => self
                            .push_out(
                                &p.z_in_base,
                                bases[k].as_ref().expect("free point"),
                                known[k],
                            )
                            .unwrap_or((nodes[k].z, known[k])),
                        _ => (nodes[k].z, known[k]),
                    }
                })
                .collect();
            let old_known = known.clone();
            let mut next: Vec<[f64; 6]> = candidate.iter().map(|c| c.0).collect();
            for (k, c) in candidate.iter().enumerate() {
                known[k] = c.1;
            }
            // Revert the ends of segments that break T or stretch, until none does.
            loop {
                let bad: Vec<usize> = (0..n - 1)
                    .into_par_iter()
                    .filter(|&k| {
                        let moved = next[k] != nodes[k].z || next[k + 1] != nodes[k + 1].z;
                        moved
                            && (distance(&next[k], &next[k + 1]) > 3.0 * h
                                || !self.chord_keeps_threshold_known(
                                    (&next[k], &known[k]),
                                    (&next[k + 1], &known[k + 1]),
                                ))
                    })
                    .collect();
                if bad.is_empty() {
                    break;
                }
                for k in bad {
                    for j in [k, k + 1] {
                        next[j] = nodes[j].z;
                        known[j] = old_known[j];
                    }
                }
            }
            let new_length = polyline_length(&next);
            for (node, z) in nodes.iter_mut().zip(&next) {
                node.z = *z;
            }
            length = new_length;
            // Stop when four iterations in a row have not bettered the best length by the
            // tolerance (with the kerf active the length settles with a small jitter: the
            // step pulls in, the push moves out).
            if length < best {
                stale = if length < best - RELAX_TOLERANCE * best {
                    0
                } else {
                    stale + 1
                };
                best = length;
                best_nodes.clone_from(&nodes);
            } else {
                stale += 1;
            }
            if stale >= RELAX_PATIENCE {
                return Ok((best_nodes, it + 1));
            }
        }
        Ok((best_nodes, max))
    }

    /// The nearest-sample distance at `z` (+∞ when I has no real points).
    pub(super) fn known_at(&self, z: &[f64; 6]) -> Known {
        match self.accel.nearest_sample(z) {
            Some((d, _)) => Known { d, at: *z },
            None => Known::far(z),
        }
    }

    /// [`Self::chord_keeps_threshold`], first from the ends' known distances: every point of
    /// the chord is within half its length of an end, and the distance is 1-Lipschitz.
    pub(super) fn chord_keeps_threshold_known(
        &self,
        a: (&[f64; 6], &Known),
        b: (&[f64; 6], &Known),
    ) -> bool {
        if !self.constrained() {
            return true;
        }
        let lower =
            a.1.lower(a.0).min(b.1.lower(b.0)) - self.accel.delta - 0.5 * distance(a.0, b.0);
        lower >= self.options.threshold || self.chord_keeps_threshold(a.0, b.0)
    }

    /// The geodesic step with the kerf as linearised inequality constraints D(q_k) + nᵀv_k ≥
    /// goal for the points near it, by an active set: points whose step would go inside are
    /// held on the boundary (a stiff penalty in the block solve), held points that the
    /// energy pulls outward are released; at most eight rounds.
    pub(super) fn constrained_geodesic_step(
        &self,
        nodes: &[Node],
        bases: &[Option<[[f64; 6]; 2]>],
        known: &mut [Known],
    ) -> Vec<Option<[f64; 6]>> {
        let n = nodes.len();
        let none = vec![None; n];
        if !self.constrained() {
            return geodesic_step(nodes, bases, &none);
        }
        let h = self.options.spacing;
        let goal = self.kerf_goal();
        // The linearised constraint of every free point within h of the kerf boundary (the
        // known distance decides for the points clearly outside).
        let near: Vec<(Option<Hold>, Option<Known>)> = (0..n)
            .into_par_iter()
            .map(|k| {
                let Some(b) = bases[k].as_ref() else {
                    return (None, None);
                };
                let z = &nodes[k].z;
                if known[k].lower(z) - self.accel.delta > goal + h {
                    return (None, None);
                }
                let Some((d, s)) = self.accel.nearest_sample(z) else {
                    return (None, Some(Known::far(z)));
                };
                let fresh = Known { d, at: *z };
                let lower = d - self.accel.delta;
                if lower > goal + h || d <= 0.0 {
                    return (None, Some(fresh));
                }
                let (n, a) = distance_gradient(z, &s, d, b);
                let hold = Hold {
                    a,
                    tau: goal - lower,
                    n,
                };
                (Some(hold), Some(fresh))
            })
            .collect();
        for (k, (_, fresh)) in near.iter().enumerate() {
            if let Some(f) = fresh {
                known[k] = *f;
            }
        }
        let near: Vec<Option<Hold>> = near.into_iter().map(|x| x.0).collect();
        let mut holds = none.clone();
        let mut moves = geodesic_step(nodes, bases, &holds);
        for _ in 0..8 {
            let mut changed = false;
            for k in 0..n {
                let (Some(c), Some(v)) = (&near[k], &moves[k]) else {
                    continue;
                };
                let rise = dot(&c.n, v);
                if holds[k].is_none() && rise < c.tau {
                    holds[k] = Some(*c);
                    changed = true;
                } else if holds[k].is_some() && rise > c.tau {
                    holds[k] = None;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
            moves = geodesic_step(nodes, bases, &holds);
        }
        moves
    }
}

/// The distance d from a point `at` to the nearest sample of I: since the distance to the
/// sample is 1-Lipschitz, it is at least d − |q − at| at any q (and the clearance at least that
/// minus δ).
#[derive(Clone, Copy, Debug)]
pub(super) struct Known {
    pub(super) d: f64,
    pub(super) at: [f64; 6],
}

impl Known {
    pub(super) fn far(z: &[f64; 6]) -> Self {
        Self {
            d: f64::INFINITY,
            at: *z,
        }
    }

    /// A lower bound of the distance to the sample at `q`.
    pub(super) fn lower(&self, q: &[f64; 6]) -> f64 {
        self.d - distance(q, &self.at)
    }
}

/// Stiffness of the penalty that holds a point on the linearised boundary of the kerf (large
/// against the energy's Hessian, whose blocks are O(1)).
pub(super) const HOLD_STIFFNESS: f64 = 1e8;

/// A point held on the linearised kerf boundary: aᵀu = τ in its tangent coordinates u, where
/// a = Bᵀn is the tangent part of the distance gradient n and τ = goal − (lower bound).
#[derive(Clone, Copy, Debug)]
pub(super) struct Hold {
    a: [f64; 2],
    tau: f64,
    /// The gradient n in ℝ⁶ (for aᵀu = nᵀ(Bu)).
    n: [f64; 6],
}

/// The minimiser of Σ|q_{k+1} − q_k|² over displacements B_k u_k of the free points (those
/// with a basis) in their tangent planes: block-tridiagonal normal equations solved by block
/// Thomas elimination per run of free points. Returns each free point's displacement.
pub(super) fn geodesic_step(
    nodes: &[Node],
    bases: &[Option<[[f64; 6]; 2]>],
    holds: &[Option<Hold>],
) -> Vec<Option<[f64; 6]>> {
    type M2 = nalgebra::Matrix2<f64>;
    type V2 = nalgebra::Vector2<f64>;
    let n = nodes.len();
    let mut out = vec![None; n];
    let cross = |a: &[[f64; 6]; 2], b: &[[f64; 6]; 2]| {
        M2::new(
            dot(&a[0], &b[0]),
            dot(&a[0], &b[1]),
            dot(&a[1], &b[0]),
            dot(&a[1], &b[1]),
        )
    };
    let mut k = 1;
    while k + 1 < n {
        if bases[k].is_none() {
            k += 1;
            continue;
        }
        let start = k;
        while k + 1 < n && bases[k].is_some() {
            k += 1;
        }
        let run = start..k; // free points start..k-1; neighbours start-1 and k are fixed
        let m = run.len();
        let b = |i: usize| bases[start + i].as_ref().expect("free");
        // Diagonal 2I, sub-diagonal L_i = −B_iᵀB_{i−1}, super-diagonal U_i = −B_iᵀB_{i+1}.
        let mut rhs: Vec<V2> = (0..m)
            .map(|i| {
                let q = &nodes[start + i].z;
                let lap: [f64; 6] = std::array::from_fn(|c| {
                    nodes[start + i - 1].z[c] + nodes[start + i + 1].z[c] - 2.0 * q[c]
                });
                V2::new(dot(&b(i)[0], &lap), dot(&b(i)[1], &lap))
            })
            .collect();
        let upper: Vec<M2> = (0..m)
            .map(|i| {
                if i + 1 < m {
                    -cross(b(i), b(i + 1))
                } else {
                    M2::zeros()
                }
            })
            .collect();
        // Forward elimination: D'_i = 2I − L_i D'_{i−1}⁻¹ U_{i−1}.
        let mut diag: Vec<M2> = Vec::with_capacity(m);
        let mut ok = true;
        for i in 0..m {
            let mut d = M2::identity() * 2.0;
            if let Some(hold) = &holds[start + i] {
                let a = V2::new(hold.a[0], hold.a[1]);
                d += a * a.transpose() * HOLD_STIFFNESS;
                rhs[i] += a * (HOLD_STIFFNESS * hold.tau);
            }
            if i > 0 {
                let l = -cross(b(i), b(i - 1));
                let Some(inv) = diag[i - 1].try_inverse() else {
                    ok = false;
                    break;
                };
                d -= l * inv * upper[i - 1];
                rhs[i] = rhs[i] - l * inv * rhs[i - 1];
            }
            diag.push(d);
        }
        if !ok {
            continue;
        }
        let mut u = vec![V2::zeros(); m];
        for i in (0..m).rev() {
            let r = if i + 1 < m {
                rhs[i] - upper[i] * u[i + 1]
            } else {
                rhs[i]
            };
            match diag[i].try_inverse() {
                Some(inv) => u[i] = inv * r,
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok {
            continue;
        }
        for i in 0..m {
            let bi = b(i);
            out[start + i] = Some(from_tangent(bi, [u[i][0], u[i][1]]));
        }
    }
    out
}
