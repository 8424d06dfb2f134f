#!/usr/bin/env python3
"""Checks what the README's first command wrote (`fivebar demo CASE --out DIR`): DIR/report.json
has both plans, ε = W/4 with W the documented bottleneck estimate (docs/manifold.md: Case 1
0.24713, Case 2 0.23840, to five digits), its mode counts equal the exact topology's (`fivebar --json topology CASE
--n 800`, run here), no kerf warning and no failed clearance path, both switches timed within the torque limits
(the smoothed avoiding path keeping T), and every image it lists
exists, decodes as a PNG or GIF and is not blank. Exits non-zero with the reason otherwise.

usage: check-demo-report.py DIR CASE FIVEBAR_BINARY
"""
import json
import struct
import subprocess
import sys
import zlib
from pathlib import Path


def fail(why):
    print(f"check-demo-report: FAILED: {why}")
    sys.exit(1)


def png_is_not_blank(path):
    data = path.read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path} is not a PNG")
    at, idat, width, height = 8, b"", 0, 0
    while at < len(data):
        (n,) = struct.unpack(">I", data[at : at + 4])
        kind = data[at + 4 : at + 8]
        body = data[at + 8 : at + 8 + n]
        if kind == b"IHDR":
            width, height = struct.unpack(">II", body[:8])
        elif kind == b"IDAT":
            idat += body
        at += 12 + n
    raw = zlib.decompress(idat)
    if width < 100 or height < 100:
        fail(f"{path} is {width}x{height}")
    # Filtered scanlines: a blank picture has (almost) one byte value after the filter bytes.
    values = set(raw[i] for i in range(0, len(raw), 97))
    if len(values) < 8:
        fail(f"{path} looks blank ({len(values)} distinct sampled bytes)")


def main():
    if len(sys.argv) != 4:
        fail(__doc__)
    out, case, binary = Path(sys.argv[1]), sys.argv[2], sys.argv[3]
    report = json.loads((out / "report.json").read_text())
    for side in ("avoiding", "not_avoiding"):
        if report.get(f"path_length_{side}") is None:
            fail(f"no {side} plan: {report.get('plan_errors')}")
    documented_w = {"case1": 0.24713, "case2": 0.23840}[case]
    w = 4.0 * report["epsilon"]
    if abs(w - documented_w) > 5e-6:
        fail(f"W = 4ε = {w:.6f}, documented {documented_w}")
    if report["plan_errors"]:
        fail(f"plan errors: {report['plan_errors']}")
    if report["kerf_warning"]:
        fail(f"kerf warning at the defaults: {report['kerf_warning']}")
    # Both switches timed under the default motors: finite times, torques within the limit,
    # the avoiding one's smoothed curve re-checked at T.
    if report.get("timing_errors"):
        fail(f"timing errors: {report['timing_errors']}")
    for side in ("avoiding", "not_avoiding"):
        t = report.get(f"switch_time_{side}_s")
        if not (isinstance(t, float) and 0.0 < t < 1e3):
            fail(f"switch time {side}: {t}")
        limit = report[f"timing_{side}"]["model"]["limits"]["max_torque"]
        peak = report[f"peak_torque_{side}"]
        if any(p > l * (1 + 1e-9) for p, l in zip(peak, limit)):
            fail(f"peak torques {peak} above the limits {limit}")
    smooth = report["timing_avoiding"]["smoothing"]
    if smooth["min_clearance"] is None or smooth["min_clearance"] < report["threshold"]:
        fail(f"smoothed avoiding path's clearance {smooth['min_clearance']} < T")
    if report["clearance_path_failures"]:
        fail(f"{report['clearance_path_failures']} clearance paths failed")
    if not report["clearance_along_path_min"] >= report["threshold"]:
        fail(f"the avoiding path comes within {report['clearance_along_path_min']} < T")
    exact = json.loads(
        subprocess.run(
            [binary, "--json", "topology", case, "--n", "800"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout
    )
    for kind in ("input", "output", "io"):
        if report[f"{kind}_modes"] != exact[kind]["count"]:
            fail(f"{kind} modes: roadmap {report[f'{kind}_modes']}, exact {exact[kind]['count']}")
    if not report["images"]:
        fail("no images written")
    for name in report["images"]:
        path = out / name
        if not path.is_file() or path.stat().st_size < 10_000:
            fail(f"{path} missing or under 10 kB")
        if name.endswith(".png"):
            png_is_not_blank(path)
        elif path.read_bytes()[:6] not in (b"GIF87a", b"GIF89a"):
            fail(f"{path} is not a GIF")
    print(
        f"check-demo-report: {case}: W = {w:.5f} as documented, both plans ({report['path_length_avoiding']:.4f}, "
        f"{report['path_length_not_avoiding']:.4f}), modes {report['input_modes']} / "
        f"{report['output_modes']} / {report['io_modes']} = exact, clearance "
        f"{report['clearance_along_path_min']:.4f} >= T = {report['threshold']:.4f}, "
        f"{len(report['images'])} images"
    )


main()
