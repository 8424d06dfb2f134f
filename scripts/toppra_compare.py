"""Times fivebar's exported grid with toppra (TOPP-RA by its authors), side by side.

Input: the JSON of `fivebar bench time --report DIR/report.json --export FILE.json`: per path
the grid s and, per grid point, rows [a, b, lo, hi] of lo <= a*sdd + b*sd^2 <= hi and an upper
bound on sd^2. They become one toppra LinearConstraint (F = [I; -I], g = [hi; -lo]) with the
same scheme as ours (interpolation and collocation), and toppra's TOPPRA algorithm times them.
Prints both durations and their relative difference. Run by scripts/bench-vs-toppra.sh.
"""
import json
import sys
import time

import numpy as np
import toppra
import toppra.algorithm as algo
import toppra.constraint as constraint


class ExportedConstraint(constraint.LinearConstraint):
    def __init__(self, rows, x_max, scheme):
        super().__init__()
        self.rows = rows
        self.x_max = x_max
        self.discretization_type = scheme
        self.identical = False
        self._format_string = "    fivebar's exported limits\n"

    def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
        n = len(gridpoints)
        m = max(len(r) for r in self.rows)
        a = np.zeros((n, m))
        b = np.zeros((n, m))
        c = np.zeros((n, m))
        F = np.zeros((n, 2 * m, m))
        g = np.zeros((n, 2 * m))
        xbound = np.zeros((n, 2))
        for i in range(n):
            for j, (ra, rb, lo, hi) in enumerate(self.rows[i]):
                a[i, j], b[i, j] = ra, rb
                F[i, j, j], F[i, m + j, j] = 1.0, -1.0
                g[i, j], g[i, m + j] = hi, -lo
            xbound[i] = (0.0, self.x_max[i] if self.x_max[i] is not None else 1e12)
        if self.discretization_type == constraint.DiscretizationType.Interpolation:
            return constraint.canlinear_colloc_to_interpolate(
                a, b, c, F, g, None, xbound, gridpoints, identical=False
            )
        return a, b, c, F, g, None, xbound


def duration(s, sd):
    return float(np.sum(2.0 * np.diff(s) / (sd[:-1] + sd[1:])))


def main(path):
    for e in json.load(open(path)):
        s = np.array(e["s"])
        # toppra needs a geometric path for the grid's interval only; the limits are ours.
        line = toppra.SplineInterpolator(s, np.stack([s, s], axis=1))
        for name, scheme, ours in [
            ("interpolation", constraint.DiscretizationType.Interpolation, e["duration_interpolation_s"]),
            ("collocation", constraint.DiscretizationType.Collocation, e["duration_collocation_s"]),
        ]:
            c = ExportedConstraint(e["rows"], e["x_max"], scheme)
            solver = algo.TOPPRA([c], line, gridpoints=s, solver_wrapper="seidel")
            t0 = time.perf_counter()
            out = solver.compute_parameterization(0, 0)
            sdd, sd = out[0], out[1]
            ms = (time.perf_counter() - t0) * 1e3
            if sd is None:
                print(f"{e['design']} {e['path']} {name}: toppra found no parametrization")
                continue
            t = duration(s, np.maximum(np.asarray(sd), 0.0))  # toppra returns ṡ, not ṡ²
            print(
                f"{e['design']} {e['path']} {name}: fivebar {ours:.5f} s, toppra {t:.5f} s "
                f"({100 * (ours - t) / t:+.3f} %), toppra {ms:.1f} ms on {len(s)} grid points"
            )


if __name__ == "__main__":
    main(sys.argv[1])
