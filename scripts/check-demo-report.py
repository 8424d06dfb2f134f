#!/usr/bin/env python3
"""Checks what the README's first command wrote (`fivebar demo CASE --out DIR`): DIR/report.json
has both plans, ε = W/4 with W the documented bottleneck estimate (docs/manifold.md: Case 1
0.24713, Case 2 0.23840, to five digits), its mode counts equal the exact topology's (`fivebar --json topology CASE
--n 800`, run here), no kerf warning and no failed clearance path, both switches timed within the torque limits
(the smoothed avoiding path keeping T), and every image it lists exists, decodes as a PNG or
GIF and is not blank, the overviews showing both paths in their colours. Exits non-zero with the reason otherwise.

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


def png_pixels(path):
    """The RGB(A) pixels of an 8-bit PNG, by the PNG filters (no imaging library needed)."""
    data = path.read_bytes()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail(f"{path} is not a PNG")
    at, idat, width, height, color_type, depth = 8, b"", 0, 0, 0, 0
    while at < len(data):
        (n,) = struct.unpack(">I", data[at : at + 4])
        kind = data[at + 4 : at + 8]
        body = data[at + 8 : at + 8 + n]
        if kind == b"IHDR":
            width, height, depth, color_type = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
        at += 12 + n
    if depth != 8 or color_type not in (2, 6):
        fail(f"{path}: unexpected PNG format (depth {depth}, colour type {color_type})")
    bpp = 3 if color_type == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def count_color(rows, bpp, rgb, tol=6):
    """Pixels within `tol` of `rgb` in every channel."""
    n = 0
    for line in rows:
        for i in range(0, len(line), bpp):
            if all(abs(line[i + k] - rgb[k]) <= tol for k in range(3)):
                n += 1
    return n


def check_picture(path, both_paths):
    """Not blank, and showing what it must: the points in several colours and, where the
    picture draws the plans, the avoiding path in ink (15, 15, 15) and the other in grey
    (140, 140, 140) (render::palette::PATH, PATH_NO_AVOID)."""
    width, height, bpp, rows = png_pixels(path)
    if width < 100 or height < 100:
        fail(f"{path} is {width}x{height}")
    colours = set()
    for line in rows[:: max(1, height // 60)]:
        for i in range(0, len(line), bpp * max(1, width // 60)):
            colours.add(bytes(line[i : i + 3]))
    if len(colours) < 8:
        fail(f"{path} looks blank ({len(colours)} distinct sampled colours)")
    if both_paths:
        ink = count_color(rows, bpp, (15, 15, 15))
        grey = count_color(rows, bpp, (140, 140, 140))
        if ink < 300 or grey < 300:
            fail(f"{path}: the paths are not drawn ({ink} ink and {grey} grey pixels)")
        return f"{path.name}: {ink} ink, {grey} grey path pixels"
    return None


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
            # The overviews draw both plans in every view.
            shown = check_picture(path, name.startswith("overview_"))
            if shown:
                print(f"check-demo-report: {shown}")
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
