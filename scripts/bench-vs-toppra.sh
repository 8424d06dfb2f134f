#!/usr/bin/env bash
# Side by side with toppra (PyPI, TOPP-RA by its authors): the same grid and the same limits'
# rows (exported by `fivebar bench time --export`), both discretization schemes, durations and
# times printed. toppra lives in a gitignored venv (target/toppra-venv); it is never a test
# dependency. Usage: scripts/bench-vs-toppra.sh [BIN] (BIN defaults to target/release/fivebar).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${1:-target/release/fivebar}"
VENV=target/toppra-venv
if [ ! -x "$VENV/bin/python" ]; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q toppra
fi
for c in case1 case2; do
  "$BIN" bench time --report "screenshots/$c/report.json" --export "target/toppra-$c.json"
  "$VENV/bin/python" scripts/toppra_compare.py "target/toppra-$c.json"
done
