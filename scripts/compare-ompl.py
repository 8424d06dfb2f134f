#!/usr/bin/env python3
"""Side by side: fivebar's planner (graph + shortening on C) and OMPL's constrained planners on
the same five-bar configuration space C = {F = 0} in R^6 and the same start/goal pairs.

Run through scripts/compare-ompl.sh (it makes the venv with the PyPI `ompl` 2.0.1 wheel).

- C: the four equations of src/model/projection.rs in the base frame (unit circles for both
  inputs, |P - C| = |CP|, |F - D| = l4), with their analytic Jacobian, as an ob.Constraint.
- Avoidance: a state is valid when its certified lower bound of the distance to I (the nearest
  point of a dense sample of I from `fivebar curves`, minus the sample's bracket δ) is at least
  T: the same bound fivebar's shortener uses while it moves points (its result is then checked
  exactly segment by segment; OMPL's is checked only at its states).
- Pairs and fivebar's numbers come from `fivebar converge DESIGN --eps E --json` at the default
  ε and T (the case-study pair and random pairs).
- OMPL: ProjectedStateSpace with RRTConnect (+ OMPL's path simplifier), RRT*, BIT*, PRM* for a
  fixed time each, and AtlasStateSpace with RRTConnect (+ simplifier). Lengths are the ambient
  lengths of the interpolated solution paths (delta = fivebar's spacing h = 0.02).

Usage: scripts/compare-ompl.py FIVEBAR_BINARY OUT.json [--time S] [--designs case1,case2]
"""

import argparse
import json
import math
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree
from ompl import base as ob
from ompl import geometric as og


def load_design(root, name):
    with open(root / "assets" / "designs" / f"{name}.toml", "rb") as f:
        return tomllib.load(f)


class FiveBarConstraint(ob.Constraint):
    """F(z) = 0 in the base frame (four equations, codimension 4 in R^6)."""

    def __init__(self, d):
        super().__init__(6, 4)
        self.a = np.array([d["a_x"], d["a_y"]])
        self.b = np.array([d["b_x"], d["b_y"]])
        self.l1, self.l2, self.l3, self.l4 = d["l1"], d["l2"], d["l3"], d["l4"]
        self.p, self.q = d["p"], d["q"]
        self.s = self.p ** 2 + self.q ** 2
        self.k = self.l2 / self.s
        self.m = np.array([[self.p, self.q], [-self.q, self.p]])

    def parts(self, z):
        x, y, c1, s1, c2, s2 = z
        c = self.a + self.l1 * np.array([c1, s1])
        pc = np.array([x, y]) - c
        f = c + self.k * self.m @ pc
        dj = self.b + self.l3 * np.array([c2, s2])
        u = f - dj
        return c1, s1, c2, s2, pc, u

    def function(self, z, out):
        c1, s1, c2, s2, pc, u = self.parts(np.asarray(z))
        out[0] = c1 * c1 + s1 * s1 - 1.0
        out[1] = c2 * c2 + s2 * s2 - 1.0
        out[2] = pc @ pc - self.s
        out[3] = u @ u - self.l4 ** 2

    def jacobian(self, z, out):
        c1, s1, c2, s2, pc, u = self.parts(np.asarray(z))
        km = self.k * self.m
        dfdc = self.l1 * (np.eye(2) - km)
        j = np.zeros((4, 6))
        j[0, 2:4] = [2 * c1, 2 * s1]
        j[1, 4:6] = [2 * c2, 2 * s2]
        j[2, 0:2] = 2 * pc
        j[2, 2:4] = -2 * self.l1 * pc
        j[3, 0:2] = 2 * u @ km
        j[3, 2:4] = 2 * u @ dfdc
        j[3, 4:6] = -2 * self.l3 * u
        out[:, :] = j


def plan_ompl(d, tree, delta_i, threshold, start, goal, space_kind, planner_kind, seconds, h):
    constraint = FiveBarConstraint(d)
    rv = ob.RealVectorStateSpace(6)
    bounds = ob.RealVectorBounds(6)
    for i, (lo, hi) in enumerate([(-4, 4), (-4, 4), (-1.1, 1.1), (-1.1, 1.1), (-1.1, 1.1), (-1.1, 1.1)]):
        bounds.setLow(i, lo)
        bounds.setHigh(i, hi)
    rv.setBounds(bounds)
    if space_kind == "projected":
        css = ob.ProjectedStateSpace(rv, constraint)
    else:
        css = ob.AtlasStateSpace(rv, constraint)
    css.setDelta(h)
    csi = ob.ConstrainedSpaceInformation(css)
    ss = og.SimpleSetup(csi)
    checks = [0]

    def valid(state):
        checks[0] += 1
        if threshold <= 0.0:
            return True
        z = [css.getValueAddressAtIndex(state, i) for i in range(6)]
        dist, _ = tree.query(z)
        return dist - delta_i >= threshold

    ss.setStateValidityChecker(valid)
    s, g = css.allocState(), css.allocState()
    s.copy(np.array(start, dtype=float))
    g.copy(np.array(goal, dtype=float))
    if space_kind == "atlas":
        css.anchorChart(s)
        css.anchorChart(g)
    ss.setStartAndGoalStates(s, g)
    planner = {
        "RRTConnect": og.RRTConnect,
        "RRT*": og.RRTstar,
        "BIT*": og.BITstar,
        "PRM*": og.PRMstar,
    }[planner_kind](csi)
    ss.setPlanner(planner)
    ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(csi))
    t0 = time.perf_counter()
    solved = ss.solve(seconds)
    exact = ss.haveExactSolutionPath()
    if not (solved and exact):
        return {"solved": False, "seconds": time.perf_counter() - t0, "validity_checks": checks[0]}
    if planner_kind == "RRTConnect":
        ss.simplifySolution(seconds)
    total = time.perf_counter() - t0
    path = ss.getSolutionPath()
    path.interpolate()
    pts = np.array(
        [[css.getValueAddressAtIndex(path.getState(i), k) for k in range(6)] for i in range(path.getStateCount())]
    )
    length = float(np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1)))
    # Clearance lower bound along the states (OMPL checks states, not the chords between).
    lower = float(np.min(tree.query(pts)[0]) - delta_i)
    return {
        "solved": True,
        "seconds": total,
        "length": length,
        "states": len(pts),
        "min_clearance_lower_bound": lower,
        "validity_checks": checks[0],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("out")
    ap.add_argument("--time", type=float, default=5.0)
    ap.add_argument("--designs", default="case1,case2")
    ap.add_argument("--pairs", type=int, default=2)
    a = ap.parse_args()
    root = Path(__file__).resolve().parent.parent
    results = []
    for name in a.designs.split(","):
        d = load_design(root, name)
        info = json.loads(subprocess.check_output([a.binary, "build", name, "--json"], cwd=root))
        eps, threshold = info["epsilon"], info["threshold"]
        conv = json.loads(
            subprocess.check_output(
                [a.binary, "converge", name, "--eps", str(eps), "--threshold", str(threshold),
                 "--pairs", str(a.pairs), "--json"],
                cwd=root,
            )
        )
        spacing = 0.00125
        curves = json.loads(subprocess.check_output([a.binary, "curves", name, "--spacing", str(spacing), "--json"], cwd=root))
        pts = np.array([z for line in curves["input"] for z in line])
        tree = cKDTree(pts)
        # Bracket of the sample: half the largest gap between consecutive points, doubled for
        # the turning (as roadmap::accel does, without its turning estimate).
        gaps = [np.max(np.linalg.norm(np.diff(np.array(line), axis=0), axis=1)) for line in curves["input"] if len(line) > 1]
        delta_i = float(max(gaps))
        for k, pair in enumerate(conv["pairs"]):
            for avoid in (True, False):
                row = conv["rows"][2 * k + (0 if avoid else 1)]
                cell = row["cells"][-1]
                entry = {
                    "design": name,
                    "pair": pair["name"],
                    "avoid": avoid,
                    "threshold": threshold if avoid else 0.0,
                    "fivebar": {
                        "length": cell["path_length"],
                        "length_graph": cell["path_length_graph"],
                        "query_ms": cell["query_ms"],
                        "shorten_ms": cell["shorten_ms"],
                        "exact_check_ms": cell["exact_check_ms"],
                        "min_clearance_exact": cell["min_clearance"],
                        "error": cell["error"],
                    },
                    "ompl": {},
                }
                for space, planner in [("projected", "RRTConnect"), ("projected", "RRT*"), ("projected", "BIT*"),
                                       ("projected", "PRM*"), ("atlas", "RRTConnect")]:
                    r = plan_ompl(d, tree, delta_i, entry["threshold"], pair["start"]["z"], pair["goal"]["z"],
                                  space, planner, a.time, 0.02)
                    entry["ompl"][f"{space} {planner}"] = r
                    print(f"{name} {pair['name']} avoid={avoid} {space} {planner}: {r}", file=sys.stderr, flush=True)
                best = min((r["length"] for r in entry["ompl"].values() if r["solved"]), default=math.inf)
                entry["ompl_best_length"] = best
                results.append(entry)
    with open(a.out, "w") as f:
        json.dump(results, f, indent=1)
    print("| design | pair | avoid | fivebar: graph → shortened | fivebar ms: A* + shortening (+ exact check) | OMPL best | OMPL per planner (length, s) |")
    print("|---|---|---|---|---|---|---|")
    for e in results:
        fb = e["fivebar"]
        per = "; ".join(
            f"{k}: {v['length']:.6f}, {v['seconds']:.2f}" if v["solved"] else f"{k}: —" for k, v in e["ompl"].items()
        )
        if fb["length"] is None:
            ours, ms = "— (" + str(fb["error"]) + ")", "—"
        else:
            ours = f"{fb['length_graph']:.6f} → {fb['length']:.6f}"
            check = fb["exact_check_ms"] or 0.0
            ms = f"{fb['query_ms'] + (fb['shorten_ms'] or 0.0) - check:.0f} (+ {check:.0f})"
        print(f"| {e['design']} | {e['pair']} | {'yes' if e['avoid'] else 'no'} | {ours} | {ms} | {e['ompl_best_length']:.6f} | {per} |")


if __name__ == "__main__":
    main()
