#!/usr/bin/env bash
# Faults survived (run by .ci/run, as root: it mounts a small tmpfs). Each check exits non-zero
# with the reason when the program does not survive the fault:
# 1. A roadmap cache written while the disk is full: the build still answers, says it could not
#    save, and leaves no half file behind; the next build on a disk with room saves and loads.
# 2. A truncated cache file is detected and rebuilt (the reason named), and the rebuilt file
#    loads.
# 3. Two processes building the same design into one cache at once both succeed, and the file
#    they leave loads and equals a roadmap built alone (same nodes, edges, clearances).
# 4. A design study killed with SIGKILL in the middle of a design resumes and ends with result
#    files and a collected table byte-equal to an uninterrupted run's.
#
#   scripts/test-faults.sh [path/to/fivebar]     (default target/release/fivebar)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${1:-target/release/fivebar}")
[ -x "$bin" ] || { echo "test-faults: no fivebar binary at $bin" >&2; exit 1; }
work=$(mktemp -d /tmp/fivebar-faults.XXXXXX)
full="$work/full"
cleanup() { umount "$full" 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "test-faults: FAILED: $*" >&2; exit 1; }
build=(build case2 --eps 0.45 --threshold 0)
# `build` always builds and saves; `plan` loads the cache (or rebuilds what it cannot trust),
# and says which, before it plans.
load=(plan case2 --eps 0.45 --threshold 0 --no-shorten --start-ik 0.9,-0.2,-+ --goal-fk -0.9,-1.9,+)
loads() {
  "$bin" "${load[@]}" --cache "$1" > "$work/load.out" 2>&1 || true
  grep -q "loaded the roadmap" "$work/load.out"
}

echo "== 1. the cache written on a full disk"
mkdir -p "$full"
mount -t tmpfs -o size=96k tmpfs "$full" || fail "cannot mount a tmpfs (run as root)"
"$bin" --json "${build[@]}" --cache "$full" > "$work/full.json" 2> "$work/full.err" \
  || fail "the build failed on a full disk instead of answering: $(tail -3 "$work/full.err")"
grep -q "could not save the roadmap" "$work/full.err" \
  || fail "no word that the roadmap could not be saved: $(tail -3 "$work/full.err")"
leftovers=$(find "$full" -name '*.roadmap' -o -name '*.tmp' | wc -l)
[ "$leftovers" -eq 0 ] || fail "a full disk left $(find "$full" -type f) behind"
umount "$full"
"$bin" "${build[@]}" --cache "$work/roomy" > /dev/null 2>&1 || fail "build with room failed"
loads "$work/roomy" || fail "the roadmap saved with room does not load: $(tail -2 "$work/load.out")"
echo "full disk: answered, said so, left nothing; with room it saves and loads"

echo "== 2. a truncated cache file"
file=$(find "$work/roomy" -name '*.roadmap' | head -1)
size=$(stat -c %s "$file")
truncate -s $((size / 2)) "$file"
"$bin" "${load[@]}" --cache "$work/roomy" > /dev/null 2> "$work/trunc.err" || fail "plan after truncation failed: $(tail -2 "$work/trunc.err")"
grep -q "building the roadmap" "$work/trunc.err" || fail "the truncated file was not rebuilt: $(cat "$work/trunc.err")"
grep -qiE "truncated|corrupt|stale|checksum|too short|do not match" "$work/trunc.err" \
  || fail "the rebuild names no reason: $(head -3 "$work/trunc.err")"
[ "$(stat -c %s "$file")" -eq "$size" ] || fail "the rebuilt file is $(stat -c %s "$file") bytes, was $size"
loads "$work/roomy" || fail "the rebuilt file does not load"
echo "truncated to $((size / 2)) of $size bytes: rebuilt ($(grep -m1 -oiE 'truncated|corrupt|stale|checksum|too short|do not match' "$work/trunc.err" | head -1)), loads"

echo "== 3. two builds into one cache at once"
"$bin" "${build[@]}" --cache "$work/shared" > "$work/a.out" 2>&1 & a=$!
"$bin" "${build[@]}" --cache "$work/shared" > "$work/b.out" 2>&1 & b=$!
wait $a || fail "the first concurrent build failed: $(tail -3 "$work/a.out")"
wait $b || fail "the second concurrent build failed: $(tail -3 "$work/b.out")"
loads "$work/shared" || fail "the shared cache does not load"
cmp -s "$(find "$work/shared" -name '*.roadmap')" "$file" \
  || fail "the file two concurrent builds left differs from one built alone"
[ "$(find "$work/shared" -name '*.tmp' | wc -l)" -eq 0 ] || fail "temporary files left"
echo "two concurrent builds: both succeeded, the file loads and equals one built alone byte for byte"

echo "== 4. a study killed with SIGKILL mid-design resumes"
study=tests/studies/slurm-small.toml
"$bin" study run "$study" --out "$work/whole" > /dev/null 2>&1 || fail "the uninterrupted study failed"
"$bin" study run "$study" --out "$work/killed" > /dev/null 2>&1 & run=$!
for _ in $(seq 600); do
  # (the folder may not exist yet: find fails, and under pipefail so would the assignment)
  n=$(find "$work/killed/results" -name '*.json' 2>/dev/null | wc -l || true)
  [ "$n" -ge 2 ] && break
  sleep 0.1
done
kill -9 $run 2>/dev/null || fail "the study ended before it could be killed"
wait $run 2>/dev/null || true
done_before=$(find "$work/killed/results" -name '*.json' | wc -l)
[ "$done_before" -lt 6 ] || fail "the study had finished before the kill"
"$bin" study run "$study" --out "$work/killed" > /dev/null 2>&1 || fail "the resumed study failed"
diff -r "$work/whole/results" "$work/killed/results" > /dev/null \
  || fail "resumed results differ from an uninterrupted run's"
"$bin" study collect "$work/whole" > /dev/null && "$bin" study collect "$work/killed" > /dev/null
cmp -s "$work/whole/study.csv" "$work/killed/study.csv" || fail "the collected tables differ"
[ "$(find "$work/killed" -name '*.tmp' | wc -l)" -eq 0 ] || fail "the kill left temporary files"
echo "killed after $done_before of 6 designs: resumed, results and study.csv byte-equal"
echo "test-faults: passed (full disk, truncated cache, concurrent builds, SIGKILL'd study)"
