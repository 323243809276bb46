#!/usr/bin/env python3
"""Tests scripts/report.py on a small run directory written here (a square loop, a map with
walls, a WiFi trajectory 0.5 m off the truth, radio model, radio map and loops), then opens the
page in headless Chromium when it is installed: no console message, every image decodes, and
the screenshot shows the map (dark wall pixels) and the plots (coloured pixels).

  report_test.py SOURCE_DIR [--browser-only | --no-browser]
Exit 0 passed, 1 failed, 77 skipped (Chromium missing, --browser-only).
"""
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SOURCE = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else ".")
sys.path.insert(0, os.path.join(SOURCE, "scripts"))
import report  # noqa: E402

FAILURES = []


def check(cond, what):
    if not cond:
        FAILURES.append(what)
        print("FAIL:", what)


def write_json(path, doc):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(doc, f)


def square(n=200, side=10.0, dx=0.0):
    """Poses around a side x side square, 1 s apart."""
    out = []
    for k in range(n):
        s = 4 * side * k / n
        edge, u = int(s // side), s % side
        x, y = [(u, 0), (side, u), (side - u, side), (0, side - u)][edge]
        out.append([100.0 + k, x + dx, y, 0.5 * math.pi * edge])
    return out


def make_run(out):
    gt = square()
    traj = lambda poses: {"schema": "radioslam.trajectory", "poses": poses}
    write_json(f"{out}/parsed/ground_truth.json", traj(gt))
    write_json(f"{out}/parsed/odometry.json", traj(square(dx=2.0)))
    write_json(f"{out}/radio/traj_wifi.json", traj(square(dx=0.5)))
    stats = {"n": 200, "rmse": 0.5, "mean": 0.5, "median": 0.5, "std": 0, "min": 0.5, "max": 0.5}
    rpe = {"delta": 10, "delta_unit": "m", "num_pairs": 3, "translation_m": stats,
           "rotation_rad": stats}
    write_json(f"{out}/eval/metrics.json", {
        "campaign": {"name": "square"}, "align": "none", "max_time_difference_s": 0.05,
        "trajectories": {
            "odometry": {"num_poses": 200, "num_matched": 200, "reference_from_estimate": [0, 0, 0],
                         "ate_m": dict(stats, rmse=2.0), "ate_rotation_rad": stats, "rpe": rpe},
            "wifi": {"num_poses": 200, "num_matched": 200, "reference_from_estimate": [0, 0, 0],
                     "ate_m": dict(stats, rmse=0.123), "ate_rotation_rad": stats, "rpe": rpe,
                     "improvement_over_odometry_pct": 75.0}}})
    # A 16 m x 16 m map at 0.1 m, origin (-3, -3): free inside, walls on the border.
    w = h = 160
    pix = bytearray([254] * (w * h))
    for i in range(w):
        for r, c in ((0, i), (h - 1, i), (i, 0), (i, w - 1)):
            pix[r * w + c] = 0
    os.makedirs(f"{out}/map", exist_ok=True)
    with open(f"{out}/map/map.pgm", "wb") as f:
        f.write(b"P5\n# test\n%d %d\n255\n" % (w, h) + bytes(pix))
    with open(f"{out}/map/map.yaml", "w") as f:
        f.write("image: map.pgm\nresolution: 0.1\norigin: [-3.0, -3.0, 0.0]\nnegate: 0\n")
    write_json(f"{out}/radio/model_wifi.json", {
        "bin_width": 0.25,
        "bins": [{"count": 5, "mean_s": 0.1, "mean_d_m": 9.0, "var_d_m2": 4.0},
                 {"count": 20, "mean_s": 0.4, "mean_d_m": 5.0, "var_d_m2": 2.0},
                 {"count": 0, "mean_s": 0, "mean_d_m": 0, "var_d_m2": 0},
                 {"count": 40, "mean_s": 0.9, "mean_d_m": 1.0, "var_d_m2": 0.5}],
        "lookup": [{"s": 0.1, "count": 5, "mean_d_m": 9.0, "var_d_m2": 4.0},
                   {"s": 0.9, "count": 40, "mean_d_m": 1.0, "var_d_m2": 0.5}]})
    with open(f"{out}/radio/model_wifi.png", "wb") as f:  # rs-train's plot, inlined as <img>.
        f.write(report.png_bytes(4, 2, [bytes([200, 30, 30] * 4)] * 2))
    write_json(f"{out}/radio/radio_map_wifi.json", {"fingerprints": [
        {"t_s": p[0], "x_m": p[1], "y_m": p[2], "rss_dbm": {"ap1": -40 - 3 * p[1], "ap2": -70}}
        for p in gt[::5]]})
    write_json(f"{out}/radio/loops_wifi.json", {"constraints": [
        {"type": "distance", "source": "wifi", "t_i_s": 110.0, "t_j_s": 290.0, "distance_m": 3.0,
         "sigma_m": 1.0}]})
    write_json(f"{out}/lidar/loops_lidar.json", {"constraints": [
        {"type": "se2", "source": "lidar-loop", "t_i_s": 101.0, "t_j_s": 299.0,
         "i_from_j": [0.0, 0.0, 0.0], "attributes": {"consistent": False}}]})
    write_json(f"{out}/lidar/traj_lidar.json", traj(square(dx=0.1)))
    with open(f"{out}/timings.tsv", "w") as f:
        f.write(f"rs-train\t1.5\t{out}/radio/model_wifi.json\nrs-optimize\t0.25\t{out}/radio/traj_wifi.json\n")
    os.makedirs(f"{out}/config", exist_ok=True)
    with open(f"{out}/config/train.yaml", "w") as f:
        f.write("train:\n  bin_width: 0.25\n")


def test_page(out):
    run = report.Run(out)
    series = {s[0]: s for s in report.error_series(run)}
    check(abs(max(series["wifi"][3]) - 0.5) < 1e-9 and abs(min(series["wifi"][3]) - 0.5) < 1e-9,
          "wifi error is the 0.5 m offset at every pose")
    check(abs(series["odometry"][3][0] - 2.0) < 1e-9, "odometry error 2 m")
    check(abs(series["wifi"][2][-1] - 39.8) < 1e-6, "distance along the truth reaches 39.8 m")
    text = report.report(out)
    for heading in ("Summary", "Error over time and distance", "Trajectories", "Radio models",
                    "Radio maps on the map frame", "Loop closures", "Stage timings", "Config"):
        check(f"<h2>{heading}</h2>" in text, f"section {heading}")
    check("<td>0.123</td>" in text, "the wifi ATE RMSE from metrics.json is in the table")
    check("<td>75.0</td>" in text, "improvement over odometry")
    check("Not in this run" not in text, "no section is missing on a complete run")
    check(text.count('<svg xmlns') == 8,
          "8 plots: 2 error, trajectories, model, 2 radio maps, wifi and LiDAR loops")
    check(text.count('data:image/png;base64,') == 5 + 1, "map inlined in 5 plots + rs-train's plot")
    check(not re.search(r'(src|href)="(http|//|file:)', text), "no external resource")
    check("<td>1</td><td>0</td>" in text and "<td>0</td><td>1</td>" in text,
          "wifi loop accepted, LiDAR loop rejected")
    # A missing input is said, not a crash.
    empty = tempfile.mkdtemp()
    t = report.report(empty)
    check(t.count("Not in this run") == 8, "an empty run says every section is missing")
    return text


def png_pixels(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB/RGBA PNG."""
    with open(path, "rb") as f:
        data = f.read()
    pos, idat, w, h, ctype = 8, b"", 0, 0, 2
    while pos < len(data):
        n, tag = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if tag == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
        elif tag == b"IDAT":
            idat += body
        pos += 12 + n
    bpp = 4 if ctype == 6 else 3
    raw, stride, rows, prev = zlib.decompress(idat), w * bpp, [], bytearray(w * bpp)
    for r in range(h):
        ftype, line = raw[r * (stride + 1)], bytearray(raw[r * (stride + 1) + 1:(r + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b, c = prev[i], prev[i - bpp] if i >= bpp else 0
            if ftype == 1:
                line[i] = (line[i] + a) & 255
            elif ftype == 2:
                line[i] = (line[i] + b) & 255
            elif ftype == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif ftype == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[i:i + 3]) for i in range(0, stride, bpp)])
        prev = line
    return w, h, rows


def test_browser(html_path):
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        print("SKIP: Chromium is not installed (apt-get install chromium): the browser check "
              "of report.html did not run")
        return 77
    profile = tempfile.mkdtemp()
    base = [chromium, "--headless", "--no-sandbox", "--disable-gpu",
            "--disable-background-networking", "--no-first-run", f"--user-data-dir={profile}",
            "--enable-logging=stderr", "--v=0", "--virtual-time-budget=10000",
            "--run-all-compositor-stages-before-draw", "--hide-scrollbars"]
    url = "file://" + os.path.abspath(html_path)
    dom = subprocess.run(base + ["--dump-dom", url], capture_output=True, text=True, timeout=120)
    console = [l for l in dom.stderr.splitlines() if "CONSOLE" in l]
    check(dom.returncode == 0, f"chromium --dump-dom exit {dom.returncode}")
    check(not console, f"no console messages: {console[:3]}")
    m = re.search(r'data-images-ok="(\d+)/(\d+)"', dom.stdout)
    check(m is not None and m.group(1) == m.group(2) and int(m.group(2)) >= 5,
          f"every image decodes in the browser: {m.group(0) if m else 'no data-images-ok'}")
    shot = os.path.join(profile, "shot.png")
    subprocess.run(base + ["--window-size=1100,2400", f"--screenshot={shot}", url],
                   capture_output=True, text=True, timeout=120)
    check(os.path.exists(shot), "screenshot written")
    if os.path.exists(shot):
        w, h, rows = png_pixels(shot)
        flat = [p for r in rows[::3] for p in r[::3]]
        dark = sum(1 for p in flat if max(p) < 40)
        coloured = sum(1 for p in flat if max(p) - min(p) > 80)
        check(dark > 200, f"the map's walls and the text show ({dark} dark pixels)")
        check(coloured > 800, f"the plots show ({coloured} coloured pixels)")
        keep = os.environ.get("RS_REPORT_SCREENSHOT")
        if keep:
            shutil.copy(shot, keep)
    shutil.rmtree(profile, ignore_errors=True)
    return 0


def main():
    args = sys.argv[2:]
    out = tempfile.mkdtemp(prefix="rs-report-")
    make_run(out)
    status = 0
    if "--browser-only" not in args:
        test_page(out)
    if "--no-browser" not in args:
        html_path = os.path.join(out, "report.html")
        with open(html_path, "w") as f:
            f.write(report.report(out))
        status = test_browser(html_path)
    shutil.rmtree(out, ignore_errors=True)
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    if status == 77:
        return 77
    print("report tests passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
