//! The kerf around I: leaving it by steepest ascent of the clearance on C (a start or goal
//! closer to I than T), bridging those exits to the graph path, the lower-bound test of a
//! chord, pushing a relaxed point back out, and the margin a relaxed point keeps.

use super::*;

impl Shortener {
    /// The way out of the kerf from `z` (a point of C whose certified clearance is below the
    /// kerf goal): steps of h along the tangent part of the distance gradient, each projected
    /// onto C, until the certified clearance reaches the goal (steepest ascent of the
    /// clearance on C: a curve fixed by the geometry, not by the graph). `None` if it stalls
    /// (the gradient nearly normal to C) or takes more than 8T/h steps.
    pub(super) fn kerf_exit(&self, z: &[f64; 6]) -> Option<Vec<[f64; 6]>> {
        self.ascend_to(z, self.kerf_goal())
    }

    /// A configuration moved out of the kerf for a designer (the app's offer when a start or
    /// goal lies inside it): the end of the steepest ascent of the clearance on C from `z`
    /// until the certified clearance reaches the kerf goal plus `margin` (a roadmap's ε, so
    /// that the nearest roadmap node is outside the kerf too). `z` itself when it is already
    /// that far; `None` if the ascent stalls or T = 0 (there is no kerf).
    pub fn leave_kerf(&self, z: &[f64; 6], margin: f64) -> Option<[f64; 6]> {
        if !(self.constrained() && margin.is_finite() && margin >= 0.0) {
            return None;
        }
        self.ascend_to(z, self.kerf_goal() + margin)
            .and_then(|path| path.last().copied())
    }

    /// Steepest ascent from `z` until the certified clearance reaches `goal` (the points).
    fn ascend_to(&self, z: &[f64; 6], goal: f64) -> Option<Vec<[f64; 6]>> {
        let h = self.options.spacing;
        let mut out = vec![*z];
        let mut q = *z;
        let max_steps = (8.0 * goal.max(self.options.threshold) / h).ceil() as usize + 8;
        for _ in 0..max_steps {
            let (d, s) = self.accel.nearest_sample(&q)?;
            if d - self.accel.delta >= goal {
                return Some(out);
            }
            if d <= 0.0 {
                return None;
            }
            let b = self.design.tangent_basis(&q)?;
            let (_, a) = distance_gradient(&q, &s, d, &b);
            let len = a[0].hypot(a[1]);
            if len < 0.3 {
                return None;
            }
            let step = from_tangent(&b, [h * a[0] / len, h * a[1] / len]);
            q = self
                .design
                .project_onto_c(&add(&q, &step, 1.0))
                .ok()?
                .z_in_base;
            out.push(q);
        }
        None
    }

    /// `base` with a start or goal inside the kerf joined to the rest by its steepest-ascent
    /// exit and a walk on C from the exit to the first graph point outside the kerf (module
    /// docs); the exits are pinned. `None` (keep the graph path there) when neither end is
    /// inside, an exit or a bridge fails, or no graph point is outside the kerf.
    pub(super) fn with_kerf_exits(&self, base: &[Node]) -> Option<(Vec<Node>, usize)> {
        let goal = self.kerf_goal();
        let outside = |z: &[f64; 6]| {
            self.accel
                .nearest_sample(z)
                .is_none_or(|(d, _)| d - self.accel.delta >= goal)
        };
        let n = base.len();
        let (start_in, goal_in) = (!outside(&base[0].z), !outside(&base[n - 1].z));
        if !start_in && !goal_in {
            return None;
        }
        let first_out = (0..n).find(|&k| outside(&base[k].z))?;
        let last_out = (0..n).rev().find(|&k| outside(&base[k].z))?;
        if first_out >= last_out {
            return None;
        }
        let pin = |z: &[f64; 6]| Node {
            z: *z,
            pinned: true,
        };
        let free = |z: &[f64; 6]| Node {
            z: *z,
            pinned: false,
        };
        let mut budget = 40 * n + 1000;
        let mut bridge = |exit: &[f64; 6], to: &[f64; 6]| -> Option<Vec<[f64; 6]>> {
            let reach = 4.0 * distance(exit, to) + 10.0 * self.options.spacing;
            self.walk(exit, to, reach, &mut budget)
        };
        let mut out: Vec<Node> = Vec::new();
        let mut exits = 0;
        let (from, to) = (
            if start_in { first_out } else { 0 },
            if goal_in { last_out } else { n - 1 },
        );
        if start_in {
            let exit = self.kerf_exit(&base[0].z)?;
            let walk = bridge(exit.last()?, &base[first_out].z)?;
            exits += exit.len();
            out.extend(exit.iter().map(pin));
            out.extend(walk[1..walk.len() - 1].iter().map(free));
        }
        out.extend_from_slice(&base[from..=to]);
        if goal_in {
            let exit = self.kerf_exit(&base[n - 1].z)?;
            let walk = bridge(&base[last_out].z, exit.last()?)?;
            exits += exit.len();
            out.extend(walk[1..walk.len() - 1].iter().map(free));
            out.extend(exit.iter().rev().map(pin));
        }
        Some((out, exits))
    }

    /// Whether the graph segment a → b comes closer to I than T: by the bracket where it
    /// decides, by the exact solver otherwise (a lost path counts as below).
    pub(super) fn below_threshold(&self, a: &[f64; 6], b: &[f64; 6]) -> bool {
        let t = self.options.threshold;
        if self.accel.segment_keeps(a, b, t) {
            return false;
        }
        if self.accel.segment_certainly_below(a, b, t) {
            return true;
        }
        match &self.exact {
            Some(solver) => {
                let s = solver.segment(
                    &Config { z: *a },
                    &Config { z: *b },
                    Parallelism::Sequential,
                );
                let failed = s.start.counts.failed + s.end.counts.failed + s.interior.failed;
                failed > 0 || s.min_distance.is_some_and(|d| d < t)
            }
            None => true,
        }
    }

    /// For T > 0: a point of C whose certified clearance is below T + m moved out along the
    /// tangent part of the distance gradient; `None` if four pushes do not get it out. The
    /// margin m = δ + h²/(4T) is twice the sagitta by which a chord of length h between two
    /// points at distance T from I dips towards it (the level set {D = T} is a tube of radius
    /// T around the curve I), plus the bracket width, so that chords between pushed points
    /// keep T; the segment test after the push decides.
    pub(super) fn push_out(
        &self,
        z: &[f64; 6],
        basis: &[[f64; 6]; 2],
        known: Known,
    ) -> Option<([f64; 6], Known)> {
        if !self.constrained() {
            return Some((*z, known));
        }
        let goal = self.kerf_goal();
        if known.lower(z) - self.accel.delta >= goal {
            return Some((*z, known));
        }
        let mut z = *z;
        for _ in 0..4 {
            let Some((d, nearest)) = self.accel.nearest_sample(&z) else {
                return Some((z, Known::far(&z)));
            };
            let lower = d - self.accel.delta;
            if lower >= goal {
                return Some((z, Known { d, at: z }));
            }
            if d <= 0.0 {
                return None;
            }
            // Tangent part of the gradient (basis from the unpushed point: close enough for a
            // push of a fraction of h; the projection puts the point back on C).
            let (_, a) = distance_gradient(&z, &nearest, d, basis);
            let t2 = a[0] * a[0] + a[1] * a[1];
            if t2 < 0.09 {
                return None;
            }
            let push = (goal - lower) / t2;
            let moved = add(&z, &from_tangent(basis, a), push);
            z = self.design.project_onto_c(&moved).ok()?.z_in_base;
        }
        None
    }

    /// The certified clearance a point must keep: T + δ + h²/(4T) (see [`Self::push_out`]).
    pub(super) fn kerf_goal(&self) -> f64 {
        let (t, h) = (self.options.threshold, self.options.spacing);
        t + self.accel.delta + h * h / (4.0 * t)
    }
}
