//! Walks on C: resampling the graph path at spacing h, greedy shortcuts by walks (projected
//! steps towards a target, each chord keeping T), and resampling the runs between pins.

use super::*;

impl Shortener {
    /// The input at spacing ≤ h, new points projected onto C (a point whose projection fails
    /// stays a chord point and is pinned). Start and goal pinned.
    pub(super) fn resample_graph_path(&self, path: &[[f64; 6]]) -> Vec<Node> {
        let h = self.options.spacing;
        let mut out = vec![Node {
            z: path[0],
            pinned: true,
        }];
        for w in path.windows(2) {
            let d = distance(&w[0], &w[1]);
            let k = (d / h).ceil().max(1.0) as usize;
            for j in 1..k {
                let chord = add(&w[0], &sub(&w[1], &w[0]), j as f64 / k as f64);
                out.push(match self.design.project_onto_c(&chord) {
                    Ok(p) => Node {
                        z: p.z_in_base,
                        pinned: false,
                    },
                    Err(_) => Node {
                        z: chord,
                        pinned: true,
                    },
                });
            }
            out.push(Node {
                z: w[1],
                pinned: false,
            });
        }
        out.last_mut().expect("non-empty").pinned = true;
        out
    }

    /// Greedy shortcuts by walks on C; returns the new path and the number taken.
    pub(super) fn shortcut(
        &self,
        base: &[Node],
        control: &Control,
    ) -> Result<(Vec<Node>, usize), ShortenError> {
        let n = base.len();
        let mut prefix = vec![0.0; n];
        for k in 1..n {
            prefix[k] = prefix[k - 1] + distance(&base[k - 1].z, &base[k].z);
        }
        let mut budget = 40 * n + 1000;
        let mut out = vec![base[0]];
        let mut taken = 0;
        let mut i = 0;
        control.begin(n);
        while i + 1 < n {
            if control.cancelled() {
                return Err(ShortenError::Cancelled);
            }
            control.set_done(i);
            let next_pin = (i + 1..n).find(|&k| base[k].pinned).unwrap_or(n - 1);
            let mut span = next_pin - i;
            let mut found = None;
            while span >= 2 && budget > 0 {
                let j = i + span;
                let stretch = prefix[j] - prefix[i];
                if let Some(walk) = self.walk(&base[i].z, &base[j].z, stretch, &mut budget) {
                    found = Some((j, walk));
                    break;
                }
                span /= 2;
            }
            match found {
                Some((j, walk)) => {
                    out.extend(walk[1..walk.len() - 1].iter().map(|z| Node {
                        z: *z,
                        pinned: false,
                    }));
                    out.push(base[j]);
                    taken += 1;
                    i = j;
                }
                None => {
                    out.push(base[i + 1]);
                    i += 1;
                }
            }
        }
        Ok((out, taken))
    }

    /// A walk on C from `a` towards `b` in steps of h (each projected onto C, each making
    /// progress, none longer than 2h, every chord keeping T), shorter than `max_length`;
    /// `None` if it gets stuck, leaves, or is not shorter. Uses up `budget` steps.
    pub(super) fn walk(
        &self,
        a: &[f64; 6],
        b: &[f64; 6],
        max_length: f64,
        budget: &mut usize,
    ) -> Option<Vec<[f64; 6]>> {
        let h = self.options.spacing;
        let mut x = *a;
        let mut pts = vec![x];
        let mut length = 0.0;
        loop {
            if *budget == 0 {
                return None;
            }
            *budget -= 1;
            let d = distance(&x, b);
            if d <= h {
                length += d;
                if length >= max_length * (1.0 - 1e-12) || !self.chord_keeps_threshold(&x, b) {
                    return None;
                }
                pts.push(*b);
                return Some(pts);
            }
            let towards = add(&x, &sub(b, &x), h / d);
            let y = self.design.project_onto_c(&towards).ok()?.z_in_base;
            let step = distance(&x, &y);
            if step > 2.0 * h || distance(&y, b) >= d - 0.25 * h {
                return None;
            }
            if !self.chord_keeps_threshold(&x, &y) {
                return None;
            }
            length += step;
            if length >= max_length {
                return None;
            }
            pts.push(y);
            x = y;
        }
    }

    /// Each run between consecutive pinned points resampled at uniform arc length, spacing
    /// ≤ h, points projected onto C (a run whose projection fails is kept as it is).
    pub(super) fn resample_free_runs(&self, path: &[Node]) -> Vec<Node> {
        let h = self.options.spacing;
        let pins: Vec<usize> = (0..path.len()).filter(|&k| path[k].pinned).collect();
        let mut out = vec![path[0]];
        for w in pins.windows(2) {
            let run = &path[w[0]..=w[1]];
            let zs: Vec<[f64; 6]> = run.iter().map(|n| n.z).collect();
            let length = polyline_length(&zs);
            let m = (length / h).ceil().max(1.0) as usize;
            let resampled: Option<Vec<Node>> = (1..m)
                .map(|j| {
                    let target = length * j as f64 / m as f64;
                    let chord = point_at_arclength(&zs, target);
                    self.design.project_onto_c(&chord).ok().map(|p| Node {
                        z: p.z_in_base,
                        pinned: false,
                    })
                })
                .collect();
            match resampled {
                Some(points) => out.extend(points),
                None => out.extend_from_slice(&run[1..run.len() - 1]),
            }
            out.push(run[run.len() - 1]);
        }
        out
    }
}

/// The point at arc length `s` along a polyline.
pub(super) fn point_at_arclength(zs: &[[f64; 6]], s: f64) -> [f64; 6] {
    let mut acc = 0.0;
    for w in zs.windows(2) {
        let d = distance(&w[0], &w[1]);
        if acc + d >= s && d > 0.0 {
            return add(&w[0], &sub(&w[1], &w[0]), (s - acc) / d);
        }
        acc += d;
    }
    zs[zs.len() - 1]
}
