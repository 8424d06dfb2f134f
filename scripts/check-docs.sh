#!/usr/bin/env bash
# Re-derives the figures of the README and docs/ that are cheap to derive and fails on a
# mismatch (run by .ci/run after the release build):
# - the demo figures quoted in the README's "Pictures" and docs/roadmap.md's "Planning at the
#   defaults" against screenshots/case{1,2}/report.json (the files those pictures came with);
# - every `fivebar COMMAND` the README and docs/ name is a command of the binary, and every
#   --flag in a command line of a ```sh block of the README and docs/studies.md is one of that
#   command's flags (`fivebar COMMAND --help`);
# - the defaults the docs state: ε = factor · W / 2 with factor 0.5 (so ε = W/4) and T = 2ε
#   (`fivebar build --help`), the study size limit (2000) and the example studies' design
#   counts in docs/studies.md (`fivebar study slurm`, which counts them without running).
#
#   With FRESH_DIR (a `fivebar demo case2` output CI just computed), the committed
#   screenshots/case2/report.json must agree with it on every figure checked here, so the
#   README cannot drift from the code.
#
#   scripts/check-docs.sh [path/to/fivebar [FRESH_DIR]]     (default target/release/fivebar)
set -euo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "${1:-target/release/fivebar}")
[ -x "$bin" ] || { echo "check-docs: no fivebar binary at $bin" >&2; exit 1; }
python3 - "$bin" "${2:-}" <<'PY'
import json, math, re, subprocess, sys, tempfile
from pathlib import Path

binary = sys.argv[1]
fresh_dir = sys.argv[2] if len(sys.argv) > 2 and sys.argv[2] else None
failures = []

def fail(why):
    failures.append(why)

def run(*args):
    r = subprocess.run([binary, *args], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr

readme = Path("README.md").read_text()
roadmap = Path("docs/roadmap.md").read_text()
studies = Path("docs/studies.md").read_text()

def group(n):  # 32388 -> "32 388", as the docs write counts
    return f"{n:,}".replace(",", " ")

# 1. Demo figures against the reports in screenshots/.
for case, avoid_decimals in (("case1", 4), ("case2", 4)):
    r = json.loads(Path(f"screenshots/{case}/report.json").read_text())
    if fresh_dir and case == "case2":
        # The report CI just computed, figure for figure against the committed one.
        fresh = json.loads(Path(fresh_dir, "report.json").read_text())
        for key, digits in (("path_length_graph_avoiding", 3), ("path_length_avoiding", 3),
                            ("threshold", 4), ("epsilon", 4), ("nodes", 0), ("ambient_distance", 3),
                            ("switch_time_avoiding_s", 4), ("switch_time_not_avoiding_s", 4)):
            a, b = round(r[key], digits), round(fresh[key], digits)
            if a != b:
                failures.append(f"screenshots/case2/report.json {key} = {a}, the fresh demo gives {b}: re-render")
        a = math.floor(r["clearance_along_path_min"] * 1e4)
        b = math.floor(fresh["clearance_along_path_min"] * 1e4)
        if a != b:
            failures.append(f"screenshots/case2/report.json clearance {a}e-4, the fresh demo gives {b}e-4: re-render")
    graph, short = r["path_length_graph_avoiding"], r["path_length_avoiding"]
    figures = {
        "avoiding graph → shortened": f"{graph:.3f} → {short:.3f}",
        # A lower bound is quoted rounded down.
        "least clearance": f"≥ {math.floor(r['clearance_along_path_min'] * 10**avoid_decimals) / 10**avoid_decimals:.{avoid_decimals}f}",
        "T": f"{r['threshold']:.4f}",
    }
    if case == "case1":
        figures["switch times"] = (
            f"{r['switch_time_avoiding_s']:.3f} s avoiding I, {r['switch_time_not_avoiding_s']:.3f} s not"
        )
    dynamics_doc = Path("docs/dynamics.md").read_text()
    for side in ("avoiding", "not_avoiding"):
        t = f"{r[f'switch_time_{side}_s']:.4f} s"
        if t not in dynamics_doc:
            fail(f"docs/dynamics.md: {case} switch time {side} `{t}` (screenshots/{case}/report.json) is not quoted")
    for what, text in figures.items():
        if text not in readme:
            fail(f"README: {case} {what} `{text}` (from screenshots/{case}/report.json) is not quoted")
    row = next((l for l in roadmap.splitlines() if l.startswith(f"| Case {case[-1]} |")), None)
    if row is None:
        fail(f"docs/roadmap.md: no row for Case {case[-1]} in 'Planning at the defaults'")
        continue
    cells = [c.strip() for c in row.strip("|").split("|")]
    want = [f"{r['epsilon']:.4f}", f"{r['threshold']:.4f}", group(r["nodes"]), f"{r['ambient_distance']:.3f}",
            figures["avoiding graph → shortened"]]
    for k, w in enumerate(want, start=1):
        if cells[k] != w:
            fail(f"docs/roadmap.md Case {case[-1]} column {k}: `{cells[k]}`, the report says `{w}`")
    if r["kerf_warning"]:
        fail(f"screenshots/{case}/report.json has a kerf warning: {r['kerf_warning']}")

# 2. Commands and flags.
code, top = run("--help")
commands = set(re.findall(r"^  ([a-z][a-z-]+)\s", top, re.M))
docs_text = readme + "".join(p.read_text() for p in Path("docs").glob("*.md"))
for cmd in sorted(set(re.findall(r"`fivebar (?:--\S+ )*([a-z][a-z-]+)", docs_text))):
    if cmd not in commands:
        fail(f"docs name `fivebar {cmd}`, which is no command ({sorted(commands)})")
help_cache = {}
def flags_of(words):
    key = tuple(words)
    if key not in help_cache:
        _, text = run(*words, "--help")
        help_cache[key] = set(re.findall(r"(--[a-z][a-z-]*)", text))
    return help_cache[key]
for path, text in (("README.md", readme), ("docs/studies.md", studies)):
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        for line in block.splitlines():
            line = line.split("#")[0].strip()
            m = re.match(r"(?:cargo run --release -- |fivebar )(.*)", line)
            if not m:
                continue
            words, rest = m.group(1).split(), []
            while words:  # the global flags (and --threads' value) before or after the command
                w = words.pop(0)
                if w == "--threads":
                    words = words[1:]
                elif w != "--json":
                    rest.append(w)
            words = rest
            cmd = [words[0]] if words else []
            if len(words) > 1 and words[0] in ("study", "bench") and not words[1].startswith("-"):
                cmd = words[:2]
            if not cmd or cmd[0] not in commands:
                fail(f"{path}: `{line}`: no such command")
                continue
            known = flags_of(cmd)
            for flag in re.findall(r"(--[a-z][a-z-]*)", " ".join(words[len(cmd):])):
                if flag not in known:
                    fail(f"{path}: `{line}`: `{' '.join(cmd)}` has no flag {flag}")

# 3. Defaults.
_, build_help = run("build", "--help")
if "default: 2ε" not in build_help:
    fail("`fivebar build --help` no longer says T defaults to 2ε, which the docs state")
if "default: 0.5" not in build_help and "[default: 0.5]" not in build_help:
    fail("`fivebar build --help`: the ε factor default is not 0.5 (docs: ε = W/4)")
if "MAX_DESIGNS_WITHOUT_FORCE: usize = 2000;" not in Path("src/study/spec.rs").read_text():
    fail("src/study/spec.rs: the study size limit is no longer the 2000 the docs state")
if "more than 2000 designs needs `--force`" not in " ".join(studies.split()):
    fail("docs/studies.md does not state the 2000-design limit")
with tempfile.TemporaryDirectory() as tmp:
    for example, designs_in_docs in (("case1-links", None), ("case2-sobol", None)):
        code, out = run("--json", "study", "slurm", f"assets/studies/{example}.toml", "--out", f"{tmp}/{example}")
        if code != 0:
            fail(f"study slurm {example}: {out}")
            continue
        n = json.loads(out[out.index("{"):])["designs"]
        row = next((l for l in studies.splitlines() if f"`assets/studies/{example}.toml`" in l and l.startswith("|")), None)
        if row is None or f"| {n} |" not in row:
            fail(f"docs/studies.md: the {example} row does not say {n} designs: {row}")

if failures:
    print("check-docs: FAILED")
    for f in failures:
        print("  -", f)
    sys.exit(1)
print(f"check-docs: passed ({len(commands)} commands, {len(help_cache)} command helps read, 2 demo reports, 2 example studies)")
PY
