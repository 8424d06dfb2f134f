#!/usr/bin/env bash
# The design-study integration test on a real Slurm (run by .ci/run): starts a one-node cluster
# (scripts/slurm-local.sh), runs tests/studies/slurm-small.toml (6 designs) locally and as a
# job array of 3 tasks through sbatch, waits with squeue, checks that every array task
# COMPLETED (Slurm's job-completion log), that `study status` has nothing missing, and that the
# cluster's result files equal the local runner's byte for byte and the collected tables agree.
# Any failure, Slurm not starting included, exits non-zero with the reason.
#
#   scripts/test-study-slurm.sh [path/to/fivebar]     (default target/release/fivebar)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${1:-target/release/fivebar}")
[ -x "$bin" ] || { echo "test-study-slurm: no fivebar binary at $bin (build it first)" >&2; exit 1; }
study=tests/studies/slurm-small.toml
work=$(mktemp -d /tmp/fivebar-slurm-test.XXXXXX)
chmod 0755 "$work"  # munged (as the munge user) keeps its key and log under it
trap 'scripts/slurm-local.sh stop "$work/slurm" >/dev/null 2>&1 || true' EXIT

fail() { echo "test-study-slurm: FAILED: $*" >&2; exit 1; }

scripts/slurm-local.sh start "$work/slurm" || fail "Slurm did not start (above)"
export SLURM_CONF="$work/slurm/slurm.conf"

echo "== local runner"
"$bin" study run "$study" --out "$work/local"

echo "== the same study as a Slurm job array"
"$bin" --json study slurm "$study" --out "$work/cluster" --chunk 2 --cpus 1 --time 20 --submit \
  > "$work/submit.json"
job=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["job_id"])' "$work/submit.json")
tasks=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["tasks"])' "$work/submit.json")
[ "$tasks" -ge 2 ] || fail "expected at least 2 array tasks, the script has $tasks"
echo "submitted job $job ($tasks array tasks)"
for _ in $(seq 600); do
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break
  sleep 1
done
[ -z "$(squeue -h -j "$job" 2>/dev/null)" ] || fail "job $job still queued or running after 600 s"
completed=$(grep -c "ArrayJobId=$job .*JobState=COMPLETED\|JobState=COMPLETED.*ArrayJobId=$job " "$work/slurm/jobcomp.txt" || true)
if [ "$completed" -ne "$tasks" ]; then
  grep "ArrayJobId=$job" "$work/slurm/jobcomp.txt" >&2 || true
  cat "$work"/cluster/logs/*.out >&2 || true
  fail "$completed of $tasks array tasks COMPLETED"
fi

echo "== status and collect"
"$bin" --json study status "$work/cluster" > "$work/status.json"
python3 - "$work/status.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["designs"] == 6 and s["done"] == 6 and s["missing"] == 0, s
PY
"$bin" study collect "$work/local" >/dev/null
"$bin" study collect "$work/cluster" >/dev/null
diff -r "$work/local/results" "$work/cluster/results" || fail "cluster results differ from the local runner's"
cmp "$work/local/study.csv" "$work/cluster/study.csv" || fail "the collected tables differ"
n=$(ls "$work/cluster/results" | wc -l)
[ "$n" -eq 6 ] || fail "$n result files, expected 6"
echo "test-study-slurm: passed ($tasks array tasks, 6 designs, results equal file for file)"
rm -rf "$work/local" "$work/cluster"
