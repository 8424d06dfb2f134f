#!/usr/bin/env bash
# Side-by-side: fivebar's planner and OMPL 2.0.1's constrained planners (PyPI wheel) on the
# same C and pairs (scripts/compare-ompl.py says how). Makes a gitignored venv under
# target/compare-ompl; never a test dependency.
# Usage: scripts/compare-ompl.sh [SECONDS_PER_PLANNER] [DESIGNS]   (default 5, case1,case2)
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/compare-ompl
mkdir -p "$out"
if [ ! -x "$out/venv/bin/python" ]; then
  python3 -m venv "$out/venv"
fi
"$out/venv/bin/python" -c "import ompl, scipy" 2>/dev/null || "$out/venv/bin/pip" install -q ompl==2.0.1 numpy scipy
cargo build --release -q
"$out/venv/bin/python" scripts/compare-ompl.py target/release/fivebar "$out/results.json" \
  --time "${1:-5}" --designs "${2:-case1,case2}" 2> >(grep -v -E "leaked|nanobind|refleaks|skipped remainder" >&2)
