#!/usr/bin/env bash
# Side-by-side: fivebar's homotopy engine and Bertini 2 (PyPI bertini2==4.0.0, its Python
# module; the wheel's CLI aborts in MPI_Init without extra setup, see ../shared/design/STACK.md)
# on katsura-n, cyclic-6 and the five-bar's end-point distance system solved from scratch by a
# total-degree homotopy (2048 paths) at one configuration of Case 1.
# Usage: scripts/bench-vs-bertini.sh   (writes target/bench-vs-bertini/*.json)
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/bench-vs-bertini
mkdir -p "$out"
if [ ! -x "$out/venv/bin/python" ]; then
  python3 -m venv "$out/venv"
  "$out/venv/bin/pip" install -q bertini2==4.0.0
fi
cargo build --release -q
bin=target/release/fivebar
z=$($bin fk case1 --phi 1.0 --psi 2.0 --json | python3 -c 'import json,sys; print(",".join(map(str, json.load(sys.stdin)["solutions"][0]["configuration"]["z"])))')
$bin export-distance-system case1 --point "$z" > "$out/fivebar_endpoint.input"
echo "== fivebar (one thread)"
$bin bench nag --json --compare > "$out/fivebar.json"
cat "$out/fivebar.json"
echo "== Bertini 2 (Python module, one process)"
# Bertini 2 replays results it finds under ./bertini_output (BERTINI_RECORDS_DIR=none does not
# stop that): a rerun in the same directory timed replays, 30-100x "faster". Run it in a fresh
# empty directory each time.
work=$(mktemp -d)
root=$PWD
(cd "$work" && BERTINI_RECORDS_DIR=none "$root/$out/venv/bin/python" "$root/scripts/bertini_bench.py" "$root/$out/fivebar_endpoint.input") | tee "$out/bertini.json"
rm -rf "$work"
