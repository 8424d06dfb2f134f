"""Bertini 2 (PyPI `bertini2`, its Python module) on the systems `fivebar bench nag` uses.

Usage: python scripts/bertini_bench.py FIVEBAR_DISTANCE_SYSTEM_FILE
Prints one JSON object per system: paths/s (double precision and adaptive precision), the number
of finite solutions it reports, wall time. Run through scripts/bench-vs-bertini.sh.
"""
import json
import os
import sys
import time

os.environ.setdefault("BERTINI_RECORDS_DIR", "none")  # time real work, no replays
import bertini  # noqa: E402


def katsura(n):
    # two-digit names: a name extending another (x1, x10) does not parse in Bertini 2
    v = [f"x{i:02d}" for i in range(n + 1)]
    x = lambda k: v[abs(k)] if abs(k) <= n else None  # noqa: E731
    eqs = [" + ".join(x(i) for i in range(-n, n + 1)) + " - 1"]
    for m in range(n):
        terms = [f"{x(i)}*{x(m - i)}" for i in range(-n, n + 1) if x(i) and x(m - i)]
        eqs.append(" + ".join(terms) + f" - {x(m)}")
    return v, eqs


def cyclic(n):
    v = [f"z{i}" for i in range(n)]
    eqs = []
    for k in range(1, n):
        eqs.append(" + ".join("*".join(v[(i + j) % n] for j in range(k)) for i in range(n)))
    eqs.append("*".join(v) + " - 1")
    return v, eqs


def source(v, eqs):
    f = [f"f{i}" for i in range(len(eqs))]
    body = "".join(f"{a} = {e};\n" for a, e in zip(f, eqs))
    return f"variable_group {','.join(v)};\nfunction {','.join(f)};\n{body}"


def from_bertini_file(path):
    text = open(path).read()
    inp = text.split("INPUT", 1)[1].rsplit("END;", 1)[0]
    return inp


def run(name, src, paths):
    out = {"name": name, "paths": paths}
    for mp in ["double", "adaptive"]:
        system = bertini.parse.system(src)
        t = time.time()
        r = bertini.solve(system, seed=1, mptype=mp, show_progress=False)
        dt = time.time() - t
        out[f"{mp}_seconds"] = dt
        out[f"{mp}_paths_per_s"] = paths / dt
        try:
            out[f"{mp}_solutions"] = len(r.solutions)
        except Exception as e:  # report, do not hide
            out[f"{mp}_solutions"] = f"unavailable: {e}"
    print(json.dumps(out), flush=True)


if __name__ == "__main__":
    for n in [6, 8, 10]:
        run(f"katsura{n}", source(*katsura(n)), 2 ** n)
    run("cyclic6", source(*cyclic(6)), 720)
    if len(sys.argv) > 1:
        run("fivebar_endpoint_total_degree", from_bertini_file(sys.argv[1]), 2048)
