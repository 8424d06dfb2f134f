//! A chart's share of the fine cover, streamed into the greedy subsampler: the chart's points
//! on a grid, and each grid cell (of one branch) whose reach — how far a point of the cell can
//! be from its nearest corner, to first order half the corners' spread (`cell_reach`) —
//! exceeds the target δ_f split into four, recursively, unless the subsampler already covers
//! it (every corner has a kept point within ρ − the reach). The result is defined by the
//! sequential order — rows of the grid, cells along a row, then the quad recursion, branches
//! in order — and is computed on every thread of the current rayon pool, bit for bit the same.
//!
//! How: a chunk of cells is first **speculated** in parallel against a snapshot of the kept
//! set (chart evaluations, the refinement tree, which points the snapshot already rejects and
//! which cell corners it already covers), then **replayed** in order on the live set. The kept
//! set only grows, so a point the snapshot rejects is rejected in order too, and a cell the
//! snapshot covers is covered in order: the trees the replay walks are subtrees of the
//! speculated ones, and all the replay asks is whether a point kept *since* the snapshot
//! decides ([`GreedySubsampler::has_within_since`], one look-up per cell). The grid row's own
//! points go first, the same way, so each chunk's snapshot holds the row before it.
//!
//! On a pool of one thread the cover runs in order directly (`chart_cover_in_order`, the
//! same refinement rule, `branch_verdict`): speculating there would only add the trees'
//! cost. A test checks the speculated cover against it, point for point.

use rayon::prelude::*;

use super::greedy::{GreedySubsampler, Recent};
use crate::model::config::distance as dist;

/// A chart: the configurations at (u, v), one per branch, or `None` per branch.
pub(super) type Chart<'a, const B: usize> = &'a (dyn Fn(f64, f64) -> [Option<[f64; 6]>; B] + Sync);

/// A chart's parameter grid: `steps` cells per axis over `u_range` × `v_range`.
#[derive(Clone, Copy, Debug)]
pub(super) struct ChartGrid {
    pub u_range: (f64, f64),
    pub v_range: (f64, f64),
    pub steps: (usize, usize),
}

impl ChartGrid {
    fn spacing(&self) -> (f64, f64) {
        (
            (self.u_range.1 - self.u_range.0) / self.steps.0 as f64,
            (self.v_range.1 - self.v_range.0) / self.steps.1 as f64,
        )
    }

    /// Grid line i of u.
    fn u(&self, i: usize) -> f64 {
        self.u_range.0 + self.spacing().0 * i as f64
    }

    /// Grid line j of v.
    fn v(&self, j: usize) -> f64 {
        self.v_range.0 + self.spacing().1 * j as f64
    }

    /// The cell between grid lines i − 1, i of u and j − 1, j of v (i, j ≥ 1).
    fn cell(&self, i: usize, j: usize) -> Cell {
        let (hu, hv) = self.spacing();
        Cell {
            u0: self.u(i - 1),
            v0: self.v(j - 1),
            hu,
            hv,
        }
    }
}

/// How far cells are refined.
#[derive(Clone, Copy, Debug)]
pub(super) struct Refinement {
    /// The target δ_f: cells each point of which is within this of a corner (to first
    /// order, `cell_reach`) are not split.
    pub fine: f64,
    /// Extra levels, beyond the base depth, allowed to reach `fine` from the grid spacing.
    pub extra_depth: u32,
}

/// How far, to first order, a point of a cell can be from the cell's nearest corner, given
/// the largest distance `spread` between two corners: half of it. To first order the cell's
/// image is a parallelogram c + s e₁ + t e₂ (s, t ∈ [0, 1]); rounding s and t to the nearest
/// corner leaves |s′ e₁ + t′ e₂| with |s′|, |t′| ≤ ½, whose maximum (a convex function on a
/// box) is at a vertex: half a diagonal, at most half the spread. (The first sampler used the
/// whole spread, twice as cautious: it offered ~3× as many cover points for the same
/// guarantee and the same measured coverage.)
fn cell_reach(spread: f64) -> f64 {
    0.5 * spread
}

/// Refinement depth of cells with a corner outside the chart.
const PARTIAL_CELL_DEPTH: u32 = 3;
/// Refinement depth of cells inside the chart.
const FULL_CELL_DEPTH: u32 = 3;

/// Cells speculated together before a replay: small enough that the snapshot stays fresh and
/// the trees small, large enough to spread over the threads.
const CHUNK_CELLS: usize = 64;

thread_local! {
    /// Each thread's ring of recent answers, kept from chunk to chunk (the next chunk's points
    /// lie next to the last one's).
    static RING: std::cell::RefCell<Recent> = std::cell::RefCell::new(Recent::default());
}

/// One chart value per branch.
type Point<const B: usize> = [Option<[f64; 6]>; B];

/// What the speculation decided for one branch of one cell.
#[derive(Clone, Copy, Debug)]
enum Verdict {
    /// Not refined, whatever the kept set (inactive, too deep, no corner, or fine enough).
    Stop,
    /// Refined whatever the kept set (a cell at the chart's edge).
    Refine,
    /// Refined unless each corner has a kept point within `r`. The snapshot was asked about
    /// the corners in order until one had none: bit k of `covered` is set for each corner
    /// before that one, and the corners after it were not asked.
    Ask { r: f64, covered: u8, asked: u8 },
}

/// A speculated cell of the quad recursion (depth-first order).
struct Node<const B: usize> {
    verdict: [Verdict; B],
    /// Nodes in this subtree, this one included.
    subtree_len: u32,
    /// Where this cell's split points start in the tree's point list.
    points_at: u32,
    /// Bit 5b + k: split point k (bottom, left, centre, right, top) of branch b is present
    /// (the branch refined, the chart defined there); its values follow in the point list in
    /// the order k, then b.
    present: u32,
    /// The same bits: the snapshot has a kept point within ρ of that split point.
    near: u32,
}

/// The speculation of one top-level cell: nodes in depth-first order and the split points.
#[derive(Default)]
struct Tree<const B: usize> {
    nodes: Vec<Node<B>>,
    points: Vec<[f64; 6]>,
}

impl<const B: usize> Tree<B> {
    /// The split points of `node`, per point and branch.
    fn mids(&self, node: &Node<B>) -> [Point<B>; 5] {
        let mut at = node.points_at as usize;
        std::array::from_fn(|k| {
            std::array::from_fn(|b| {
                (node.present & (1 << (5 * b + k)) != 0).then(|| {
                    at += 1;
                    self.points[at - 1]
                })
            })
        })
    }
}

/// Streams the chart's cover into `greedy` (see the module docs); returns the number of
/// points offered.
pub(super) fn chart_cover<const B: usize>(
    grid: ChartGrid,
    refine: Refinement,
    chart: Chart<'_, B>,
    greedy: &mut GreedySubsampler,
) -> usize {
    if rayon::current_num_threads() == 1 {
        return chart_cover_in_order(grid, refine, chart, greedy);
    }
    let (nu, nv) = grid.steps;
    let mut offered = 0;
    let cells: Vec<usize> = (1..=nv).collect();
    let mut prev_row = grid_row(grid, 0, chart, greedy, &mut offered);
    for i in 1..=nu {
        let row = grid_row(grid, i, chart, greedy, &mut offered);
        let corners = |j: usize| cell_corners(&prev_row, &row, j);
        for chunk in cells.chunks(CHUNK_CELLS) {
            let since = greedy.len();
            let snapshot = &*greedy;
            let trees: Vec<Tree<B>> = chunk
                .par_iter()
                .map(|&j| {
                    RING.with_borrow_mut(|recent| {
                        let mut tree = Tree::default();
                        let (c, a) = (corners(j), [true; B]);
                        let cell = grid.cell(i, j);
                        speculate(cell, c, a, 0, refine, chart, snapshot, recent, &mut tree);
                        tree
                    })
                })
                .collect();
            for (&j, tree) in chunk.iter().zip(&trees) {
                let mut cursor = 0;
                replay(
                    tree,
                    &mut cursor,
                    corners(j),
                    [true; B],
                    greedy,
                    since,
                    &mut offered,
                );
                debug_assert_eq!(cursor, tree.nodes.len());
            }
        }
        prev_row = row;
    }
    offered
}

/// The cover in order, one point at a time: the definition of the result, and what one
/// thread runs (speculating there would only add the cost of the trees, ~1.3×).
fn chart_cover_in_order<const B: usize>(
    grid: ChartGrid,
    refine: Refinement,
    chart: Chart<'_, B>,
    greedy: &mut GreedySubsampler,
) -> usize {
    let (nu, nv) = grid.steps;
    let mut offered = 0;
    let mut recent = Recent::default();
    let row_at = |i: usize, greedy: &mut GreedySubsampler, offered: &mut usize| {
        let row: Vec<Point<B>> = (0..=nv).map(|j| chart(grid.u(i), grid.v(j))).collect();
        for z in row.iter().flatten().flatten() {
            *offered += 1;
            greedy.offer(*z);
        }
        row
    };
    let mut prev_row = row_at(0, greedy, &mut offered);
    for i in 1..=nu {
        let row = row_at(i, greedy, &mut offered);
        let mut at = InOrder {
            refine,
            chart,
            recent: &mut recent,
            offered: &mut offered,
        };
        for j in 1..=nv {
            let corners = cell_corners(&prev_row, &row, j);
            at.cell(grid.cell(i, j), corners, [true; B], 0, greedy);
        }
        prev_row = row;
    }
    offered
}

/// What the in-order quad recursion carries along.
struct InOrder<'a, 'c, const B: usize> {
    refine: Refinement,
    chart: Chart<'c, B>,
    recent: &'a mut Recent,
    offered: &'a mut usize,
}

impl<const B: usize> InOrder<'_, '_, B> {
    /// One cell and its subtree, offered in order into the live kept set.
    fn cell(
        &mut self,
        cell: Cell,
        corners: [Point<B>; 4],
        active: [bool; B],
        depth: u32,
        greedy: &mut GreedySubsampler,
    ) {
        let rho = greedy.radius();
        let refined: [bool; B] = std::array::from_fn(|b| {
            let live = &*greedy;
            let recent = &mut *self.recent;
            let v = branch_verdict(
                &corners,
                b,
                active[b],
                depth,
                self.refine,
                rho,
                &mut |c, r| live.has_within(c, r, recent),
            );
            !matches!(v, Verdict::Stop)
        });
        if !refined.iter().any(|&a| a) {
            return;
        }
        let mids: [Point<B>; 5] = cell.split_points().map(|(u, v)| (self.chart)(u, v));
        for mid in &mids {
            for b in 0..B {
                if let (true, Some(z)) = (refined[b], mid[b]) {
                    *self.offered += 1;
                    greedy.offer(z);
                }
            }
        }
        for (quarter, sub) in cell
            .quarters()
            .into_iter()
            .zip(quarter_corners(corners, &mids))
        {
            self.cell(quarter, sub, refined, depth + 1, greedy);
        }
    }
}

/// The chart's values on grid line i of u, offered in order; returns them.
fn grid_row<const B: usize>(
    grid: ChartGrid,
    i: usize,
    chart: Chart<'_, B>,
    greedy: &mut GreedySubsampler,
    offered: &mut usize,
) -> Vec<Point<B>> {
    let since = greedy.len();
    let snapshot = &*greedy;
    let rho = snapshot.radius();
    let speculated: Vec<(Point<B>, [bool; B])> = (0..=grid.steps.1)
        .into_par_iter()
        .map(|j| {
            let p = chart(grid.u(i), grid.v(j));
            let near = RING.with_borrow_mut(|recent| {
                std::array::from_fn(|b| p[b].is_some_and(|z| snapshot.has_within(&z, rho, recent)))
            });
            (p, near)
        })
        .collect();
    for (p, near) in &speculated {
        offer_point(p, near, &[true; B], greedy, since, offered);
    }
    speculated.into_iter().map(|(p, _)| p).collect()
}

/// Offers the present values of the active branches, in branch order.
fn offer_point<const B: usize>(
    p: &Point<B>,
    near: &[bool; B],
    active: &[bool; B],
    greedy: &mut GreedySubsampler,
    since: usize,
    offered: &mut usize,
) {
    for b in 0..B {
        if let (true, Some(z)) = (active[b], p[b]) {
            *offered += 1;
            if !near[b] {
                greedy.offer_since(z, since);
            }
        }
    }
}

/// A cell of the chart's parameter plane: lower corner and sides.
#[derive(Clone, Copy, Debug)]
struct Cell {
    u0: f64,
    v0: f64,
    hu: f64,
    hv: f64,
}

impl Cell {
    /// The five split points (u, v): bottom, left, centre, right, top.
    fn split_points(self) -> [(f64, f64); 5] {
        let (hu2, hv2) = (0.5 * self.hu, 0.5 * self.hv);
        [
            (hu2, 0.0),
            (0.0, hv2),
            (hu2, hv2),
            (self.hu, hv2),
            (hu2, self.hv),
        ]
        .map(|(du, dv)| (self.u0 + du, self.v0 + dv))
    }

    /// The quarters, in the order bottom-left, bottom-right, top-left, top-right.
    fn quarters(self) -> [Cell; 4] {
        let (hu, hv) = (0.5 * self.hu, 0.5 * self.hv);
        [(0.0, 0.0), (hu, 0.0), (0.0, hv), (hu, hv)].map(|(du, dv)| Cell {
            u0: self.u0 + du,
            v0: self.v0 + dv,
            hu,
            hv,
        })
    }
}

/// The corners of grid cell j (j ≥ 1) between two rows, in the order (u0,v0), (u1,v0),
/// (u0,v1), (u1,v1).
fn cell_corners<const B: usize>(
    prev_row: &[Point<B>],
    row: &[Point<B>],
    j: usize,
) -> [Point<B>; 4] {
    [prev_row[j - 1], row[j - 1], prev_row[j], row[j]]
}

/// The corners of the four quarters, from the cell's corners (order (u0,v0), (u1,v0),
/// (u0,v1), (u1,v1)) and its split points.
fn quarter_corners<const B: usize>(
    corners: [Point<B>; 4],
    mids: &[Point<B>; 5],
) -> [[Point<B>; 4]; 4] {
    let [c00, c10, c01, c11] = corners;
    let [bottom, left, center, right, top] = *mids;
    [
        [c00, bottom, left, center],
        [bottom, c10, center, right],
        [left, center, c01, top],
        [center, right, top, c11],
    ]
}

/// The verdict for branch b of a cell with these corners at this depth (`active`: the branch
/// still wants refining); `covered_within(c, r)` says whether the kept set has a point within
/// r of c. The one refinement rule of both the speculation and the in-order cover.
fn branch_verdict<const B: usize>(
    corners: &[Point<B>; 4],
    b: usize,
    active: bool,
    depth: u32,
    refine: Refinement,
    rho: f64,
    covered_within: &mut dyn FnMut(&[f64; 6], f64) -> bool,
) -> Verdict {
    if !active {
        return Verdict::Stop;
    }
    let n_present = corners.iter().filter(|c| c[b].is_some()).count();
    // Cells at the chart's edge (a corner missing) are refined less deep: the other chart
    // covers beyond the edge.
    let max_depth = if n_present == 4 {
        FULL_CELL_DEPTH + refine.extra_depth
    } else {
        PARTIAL_CELL_DEPTH
    };
    if depth >= max_depth || n_present == 0 {
        return Verdict::Stop;
    }
    if n_present < 4 {
        return Verdict::Refine;
    }
    let c: [&[f64; 6]; 4] = std::array::from_fn(|k| corners[k][b].as_ref().expect("present"));
    let spread = (0..4)
        .flat_map(|k| (k + 1..4).map(move |m| (k, m)))
        .map(|(k, m)| dist(c[k], c[m]))
        .fold(0.0, f64::max);
    let reach = cell_reach(spread);
    if reach <= refine.fine {
        return Verdict::Stop;
    }
    // Already covered (every point of the cell is within `reach` of a corner): whatever a
    // split would emit, the greedy step would reject.
    let r = rho - reach;
    if r <= 0.0 {
        return Verdict::Refine;
    }
    let mut covered = 0u8;
    for (k, corner) in c.iter().enumerate() {
        if !covered_within(corner, r) {
            return Verdict::Ask {
                r,
                covered,
                asked: k as u8 + 1,
            };
        }
        covered |= 1 << k;
    }
    Verdict::Stop
}

/// The speculation of one cell (and its subtree) against `snapshot`, appended to `tree` in
/// depth-first order. Missing corners (the chart's edge) count as far away; `active[b]`:
/// branch b still wants refining.
#[allow(clippy::too_many_arguments)]
fn speculate<const B: usize>(
    cell: Cell,
    corners: [Point<B>; 4],
    active: [bool; B],
    depth: u32,
    refine: Refinement,
    chart: Chart<'_, B>,
    snapshot: &GreedySubsampler,
    recent: &mut Recent,
    tree: &mut Tree<B>,
) {
    let rho = snapshot.radius();
    let verdict: [Verdict; B] = std::array::from_fn(|b| {
        branch_verdict(&corners, b, active[b], depth, refine, rho, &mut |c, r| {
            snapshot.has_within(c, r, recent)
        })
    });
    let refined: [bool; B] = verdict.map(|v| !matches!(v, Verdict::Stop));
    let at = tree.nodes.len();
    tree.nodes.push(Node {
        verdict,
        subtree_len: 1,
        points_at: tree.points.len() as u32,
        present: 0,
        near: 0,
    });
    if !refined.iter().any(|&a| a) {
        return;
    }
    let mut mids = [[None; B]; 5];
    let (mut present, mut near) = (0u32, 0u32);
    for (k, (u, v)) in cell.split_points().into_iter().enumerate() {
        let p = chart(u, v);
        for b in 0..B {
            if let (true, Some(z)) = (refined[b], p[b]) {
                mids[k][b] = Some(z);
                present |= 1 << (5 * b + k);
                if snapshot.has_within(&z, rho, recent) {
                    near |= 1 << (5 * b + k);
                }
            }
        }
    }
    // The point list in the order k, then b (the order of the offers).
    for mid in &mids {
        tree.points.extend(mid.iter().flatten());
    }
    tree.nodes[at].present = present;
    tree.nodes[at].near = near;
    for (quarter, sub) in cell
        .quarters()
        .into_iter()
        .zip(quarter_corners(corners, &mids))
    {
        speculate(
            quarter,
            sub,
            refined,
            depth + 1,
            refine,
            chart,
            snapshot,
            recent,
            tree,
        );
    }
    tree.nodes[at].subtree_len = (tree.nodes.len() - at) as u32;
}

/// The in-order walk of a speculated subtree starting at `tree.nodes[*cursor]` on the live
/// kept set; `since`: the size of the snapshot the tree was speculated against. Leaves
/// `cursor` after the subtree.
fn replay<const B: usize>(
    tree: &Tree<B>,
    cursor: &mut usize,
    corners: [Point<B>; 4],
    active: [bool; B],
    greedy: &mut GreedySubsampler,
    since: usize,
    offered: &mut usize,
) {
    let node = &tree.nodes[*cursor];
    let end = *cursor + node.subtree_len as usize;
    *cursor += 1;
    let mut recent = Recent::default();
    let refined: [bool; B] = std::array::from_fn(|b| {
        active[b]
            && match node.verdict[b] {
                Verdict::Stop => false,
                Verdict::Refine => true,
                Verdict::Ask { r, covered, asked } => !(0..4).all(|k| {
                    let c = corners[k][b].as_ref().expect("asked corners are present");
                    if k < asked as usize {
                        covered & (1 << k) != 0 || greedy.has_within_since(c, r, since)
                    } else {
                        greedy.has_within(c, r, &mut recent)
                    }
                }),
            }
    });
    if !refined.iter().any(|&a| a) {
        *cursor = end;
        return;
    }
    let mids = tree.mids(node);
    for (k, mid) in mids.iter().enumerate() {
        for b in 0..B {
            if let (true, Some(z)) = (refined[b], mid[b]) {
                *offered += 1;
                if node.near & (1 << (5 * b + k)) == 0 {
                    greedy.offer_since(z, since);
                }
            }
        }
    }
    for sub in quarter_corners(corners, &mids) {
        replay(tree, cursor, sub, refined, greedy, since, offered);
    }
    debug_assert_eq!(*cursor, end);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::manifold::sample::{fk_chart, ik_chart, workspace_box};
    use crate::model::Design;

    /// The speculated, replayed cover keeps exactly the points and offers exactly as many as
    /// the in-order definition, on both charts of both designs, on three threads (rows of
    /// more than [`CHUNK_CELLS`] cells: each row is speculated in two chunks).
    #[test]
    fn the_parallel_cover_is_the_sequential_cover() {
        let pi = std::f64::consts::PI;
        for name in ["case1", "case2"] {
            let d = Design::builtin(name).expect("built-in design");
            let (eps, fine) = (0.12, 0.012);
            let refine = Refinement {
                fine,
                extra_depth: 2,
            };
            let ((x0, x1), (y0, y1)) = workspace_box(&d);
            let fresh = || GreedySubsampler::new(0.9 * eps, [x0, y0, -1.0], [x1, y1, 1.0]);
            let fk_grid = ChartGrid {
                u_range: (-pi, pi),
                v_range: (-pi, pi),
                steps: (80, 80),
            };
            let ik_grid = ChartGrid {
                u_range: (x0, x1),
                v_range: (y0, y1),
                steps: (66, 66),
            };
            let fk = |u: f64, v: f64| fk_chart(&d, u, v);
            let ik = |u: f64, v: f64| ik_chart(&d, u, v);
            let mut want_fk = fresh();
            let n_fk = chart_cover_in_order(fk_grid, refine, &fk, &mut want_fk);
            // IK into the same subsampler after FK, as the sampler does.
            let n_ik = chart_cover_in_order(ik_grid, refine, &ik, &mut want_fk);
            let want = want_fk.into_points();
            assert!(
                want.len() > 500 && n_fk + n_ik > 50 * want.len(),
                "{name}: {}",
                want.len()
            );
            let threads = 3;
            let got = crate::nag::Parallelism::Threads(threads).install(|| {
                let mut g = fresh();
                let a = chart_cover(fk_grid, refine, &fk, &mut g);
                let b = chart_cover(ik_grid, refine, &ik, &mut g);
                (a, b, g.into_points())
            });
            assert_eq!(
                (got.0, got.1),
                (n_fk, n_ik),
                "{name}, {threads} threads: offers"
            );
            assert!(
                got.2 == want,
                "{name}, {threads} threads: kept points differ"
            );
        }
    }
}
