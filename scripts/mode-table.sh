#!/usr/bin/env bash
# The mode table of docs/roadmap.md: roadmap modes against the exact topology for both paper
# designs at ε ∈ {W/2, W/4, paper scale} and T ∈ {r(0.025) = 0.131, r(ε)}.
# Usage: scripts/mode-table.sh [path/to/fivebar]   (release build: cargo build --release)
set -euo pipefail
bin=${1:-target/release/fivebar}
row_py=$(mktemp)
trap 'rm -f "$row_py"' EXIT
cat >"$row_py" <<'PY'
import json, sys
d = json.load(sys.stdin)
t = d["topology"]
k = t.get("outside_kerf") or {}
matched = all(t[x]["matches"] for x in ("input", "output", "io"))
cells = [
    d["design"], "%.5f" % d["epsilon"], "%.4f" % d["threshold"], str(d["nodes"]), str(d["edges"]),
    "%d / %d / %d" % (d["input_modes"], d["output_modes"], d["io_modes"]),
    "%d / %d / %d" % (t["input"]["exact"], t["output"]["exact"], t["io"]["exact"]),
    "yes" if matched else "no",
    "%s / %s" % (k.get("input", "-"), k.get("io", "-")),
    "%.1f s" % (sum(d["times"].values()) / 1e3),
]
print("| " + " | ".join(cells) + " |")
PY
# W from `fivebar sample DESIGN --json` (docs/manifold.md): Case 1 0.24713, Case 2 0.23840
# (saturated search, session 8; 0.41956 before, from a search that stopped too early).
echo '| design | ε | T | nodes | edges | in / out / io (roadmap) | exact in / out / io | matched mode for mode | exact outside the kerf in / io | build time |'
echo '|---|---|---|---|---|---|---|---|---|---|'
for row in "case1 0.12356" "case1 0.06178" "case1 0.025" "case2 0.11920" "case2 0.05960" "case2 0.024"; do
  set -- $row
  for t in 0.131 r; do
    targ=()
    [ "$t" != r ] && targ=(--threshold "$t")
    "$bin" build "$1" --eps "$2" "${targ[@]}" --json 2>/dev/null | python3 "$row_py"
  done
done
