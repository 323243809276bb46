#!/usr/bin/env python3
"""report.py OUT [--out OUT/report.html]: one self-contained HTML page for a pipeline run.

Reads what the stages wrote into OUT (docs/formats.md) and draws, with the Python standard
library only (inline SVG; PNGs inlined as base64):
  - the summary table (ATE and RPE per trajectory, eval/metrics.json);
  - position error over time and over travelled distance per trajectory: each estimate pose
    is mapped by the metrics' reference_from_estimate (the alignment rs-evaluate used) and
    compared with the ground-truth pose nearest in time (within max_time_difference_s);
  - the trajectories over the occupancy map (map/map.pgm + map.yaml), ground truth on top;
  - the radio models (bins with their counts, and the fitted lookup) and the radio maps:
    fingerprints at the optimized poses coloured by dBm of the most-seen transmitters, on the
    map's frame;
  - loop closures drawn on the map, accepted (in the loop files) and rejected (LiDAR loops
    flagged inconsistent), coloured by their error against the truth where there is truth;
  - stage timings (OUT/timings.tsv, when the run recorded them) and the config sections.
Sections whose inputs are missing say so. The page carries a small script that marks
<body data-images-ok="N/M"> once every image has decoded (used by the browser test).
"""
import argparse
import base64
import bisect
import html
import json
import math
import os
import struct
import sys
import zlib

TRAJ_FILES = [("odometry", "parsed/odometry.json"), ("wifi", "radio/traj_wifi.json"),
              ("lte", "radio/traj_lte.json"), ("lidar", "lidar/traj_lidar.json")]
COLORS = {"ground truth": "#111111", "odometry": "#d62728", "wifi": "#1f77b4",
          "lte": "#9467bd", "lidar": "#2ca02c"}


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def poses(path):
    doc = load_json(path)
    return [tuple(p) for p in doc["poses"]] if doc and "poses" in doc else []


def esc(text):
    return html.escape(str(text))


# ---- images -------------------------------------------------------------------------------
def png_bytes(width, height, rows_rgb):
    """PNG (RGB, 8 bit) from rows of bytes (3 * width each)."""
    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(r) for r in rows_rgb)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def data_uri(png):
    return "data:image/png;base64," + base64.b64encode(png).decode()


def read_pgm(path):
    """Binary P5 PGM -> (width, height, bytes) or None."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    tokens, pos = [], 0
    while len(tokens) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        tokens.append(data[pos:end])
        pos = end
    if tokens[0] != b"P5":
        return None
    w, h = int(tokens[1]), int(tokens[2])
    pix = data[pos + 1:pos + 1 + w * h]
    return (w, h, pix) if len(pix) == w * h else None


def read_map_yaml(path):
    """resolution and origin of a ROS map.yaml (flat keys only)."""
    out = {}
    try:
        with open(path) as f:
            for line in f:
                key, _, value = line.partition(":")
                out[key.strip()] = value.strip()
        origin = [float(v) for v in out["origin"].strip("[]").split(",")]
        return float(out["resolution"]), origin[0], origin[1]
    except (OSError, KeyError, ValueError):
        return None


class MapImage:
    """The occupancy map as an inline PNG with its world extent (x0, y0, x1, y1)."""

    def __init__(self, out):
        pgm = read_pgm(os.path.join(out, "map/map.pgm"))
        meta = read_map_yaml(os.path.join(out, "map/map.yaml"))
        self.uri = None
        if pgm is None or meta is None:
            return
        w, h, pix = pgm
        res, ox, oy = meta
        rows = []
        for r in range(h):
            row = bytearray()
            for v in pix[r * w:(r + 1) * w]:
                # Occupied black, free white, unknown light grey (as map.pgm).
                g = 0 if v < 50 else (255 if v > 250 else 225)
                row += bytes((g, g, g))
            rows.append(row)
        self.uri = data_uri(png_bytes(w, h, rows))
        self.extent = (ox, oy, ox + w * res, oy + h * res)


# ---- SVG plots ----------------------------------------------------------------------------
def nice_ticks(lo, hi, n=6):
    span = hi - lo if hi > lo else 1.0
    step = 10 ** math.floor(math.log10(span / n))
    for m in (1, 2, 5, 10):
        if span / (step * m) <= n:
            step *= m
            break
    t = math.ceil(lo / step) * step
    out = []
    while t <= hi + 1e-9 * span:
        out.append(round(t, 10))
        t += step
    return out


class Plot:
    """An SVG chart in data coordinates with axes, ticks, labels and a legend outside it."""

    def __init__(self, title, xlabel, ylabel, xr, yr, width=760, height=460, equal=False,
                 legend_width=150):
        self.title, self.xlabel, self.ylabel = title, xlabel, ylabel
        self.left, self.right, self.top, self.bottom = 70, 20 + legend_width, 34, 50
        self.w, self.h = width, height
        (x0, x1), (y0, y1) = xr, yr
        if x1 <= x0:
            x0, x1 = x0 - 1, x1 + 1
        if y1 <= y0:
            y0, y1 = y0 - 1, y1 + 1
        pw, ph = self.w - self.left - self.right, self.h - self.top - self.bottom
        if equal:  # Same metres per pixel on both axes: widen the tighter range.
            s = max((x1 - x0) / pw, (y1 - y0) / ph)
            cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
            x0, x1 = cx - s * pw / 2, cx + s * pw / 2
            y0, y1 = cy - s * ph / 2, cy + s * ph / 2
        self.x0, self.x1, self.y0, self.y1 = x0, x1, y0, y1
        self.pw, self.ph = pw, ph
        self.body, self.legend = [], []
        self.bar_spec = None

    def X(self, x):
        return self.left + (x - self.x0) / (self.x1 - self.x0) * self.pw

    def Y(self, y):
        return self.top + (self.y1 - y) / (self.y1 - self.y0) * self.ph

    def image(self, uri, extent):
        x0, y0, x1, y1 = extent
        self.body.append(f'<image href="{uri}" x="{self.X(x0):.1f}" y="{self.Y(y1):.1f}" '
                         f'width="{self.X(x1) - self.X(x0):.1f}" height="{self.Y(y0) - self.Y(y1):.1f}" '
                         'preserveAspectRatio="none"/>')

    def line(self, xs, ys, color, label=None, width=1.5, dash=None, opacity=1.0):
        if not xs:
            return
        step = max(1, len(xs) // 4000)  # Enough points for the eye, a page that stays small.
        pts = " ".join(f"{self.X(x):.1f},{self.Y(y):.1f}" for x, y in zip(xs[::step], ys[::step]))
        d = f' stroke-dasharray="{dash}"' if dash else ""
        self.body.append(f'<polyline points="{pts}" fill="none" stroke="{color}" '
                         f'stroke-width="{width}" stroke-opacity="{opacity}"{d}/>')
        if label:
            self.legend.append((label, color, "line"))

    def segment(self, x0, y0, x1, y1, color, width=1.2, title=None):
        t = f"<title>{esc(title)}</title>" if title else ""
        self.body.append(f'<line x1="{self.X(x0):.1f}" y1="{self.Y(y0):.1f}" x2="{self.X(x1):.1f}" '
                         f'y2="{self.Y(y1):.1f}" stroke="{color}" stroke-width="{width}">{t}</line>')

    def dot(self, x, y, color, r=2.5):
        self.body.append(f'<circle cx="{self.X(x):.1f}" cy="{self.Y(y):.1f}" r="{r}" fill="{color}"/>')

    def bar(self, x0, x1, y, color):
        self.body.append(f'<rect x="{self.X(x0):.1f}" y="{self.Y(y):.1f}" width="{max(0.5, self.X(x1) - self.X(x0) - 1):.1f}" '
                         f'height="{max(0.0, self.Y(self.y0) - self.Y(y)):.1f}" fill="{color}" fill-opacity="0.55"/>')

    def add_legend(self, label, color, kind="line"):
        self.legend.append((label, color, kind))

    def colorbar(self, lo, hi, cmap, label):
        self.bar_spec = (lo, hi, cmap, label)

    def colorbar_svg(self):
        lo, hi, cmap, label = self.bar_spec
        x = self.left + self.pw + 16
        y0 = self.top + 18 * len(self.legend) + 40
        y1 = min(self.top + self.ph, y0 + 260)
        out, n = [], 40
        for i in range(n):
            v = hi - (hi - lo) * i / (n - 1)
            out.append(f'<rect x="{x}" y="{y0 + (y1 - y0) * i / n:.1f}" width="16" '
                       f'height="{(y1 - y0) / n + 0.5:.1f}" fill="{cmap((v - lo) / (hi - lo) if hi > lo else 0.5)}"/>')
        for v in nice_ticks(lo, hi, 5):
            yy = y1 - (v - lo) / (hi - lo) * (y1 - y0) if hi > lo else y0
            out.append(f'<text x="{x + 20}" y="{yy + 4:.1f}" font-size="11">{v:g}</text>')
        out.append(f'<text x="{x}" y="{y0 - 8}" font-size="11">{esc(label)}</text>')
        return "".join(out)

    def svg(self):
        p = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{self.w}" height="{self.h}" '
             f'viewBox="0 0 {self.w} {self.h}" font-family="sans-serif">',
             f'<rect width="{self.w}" height="{self.h}" fill="white"/>',
             f'<defs><clipPath id="c{id(self)}"><rect x="{self.left}" y="{self.top}" '
             f'width="{self.pw}" height="{self.ph}"/></clipPath></defs>',
             f'<text x="{self.left}" y="20" font-size="15" font-weight="bold">{esc(self.title)}</text>']
        for v in nice_ticks(self.x0, self.x1):
            X = self.X(v)
            p.append(f'<line x1="{X:.1f}" y1="{self.top}" x2="{X:.1f}" y2="{self.top + self.ph}" stroke="#eee"/>')
            p.append(f'<text x="{X:.1f}" y="{self.top + self.ph + 16}" font-size="11" text-anchor="middle">{v:g}</text>')
        for v in nice_ticks(self.y0, self.y1):
            Y = self.Y(v)
            p.append(f'<line x1="{self.left}" y1="{Y:.1f}" x2="{self.left + self.pw}" y2="{Y:.1f}" stroke="#eee"/>')
            p.append(f'<text x="{self.left - 6}" y="{Y + 4:.1f}" font-size="11" text-anchor="end">{v:g}</text>')
        p.append(f'<g clip-path="url(#c{id(self)})">' + "".join(self.body) + "</g>")
        p.append(f'<rect x="{self.left}" y="{self.top}" width="{self.pw}" height="{self.ph}" fill="none" stroke="#333"/>')
        p.append(f'<text x="{self.left + self.pw / 2}" y="{self.h - 12}" font-size="12" text-anchor="middle">{esc(self.xlabel)}</text>')
        p.append(f'<text transform="translate(16 {self.top + self.ph / 2}) rotate(-90)" font-size="12" '
                 f'text-anchor="middle">{esc(self.ylabel)}</text>')
        lx = self.left + self.pw + 12
        for i, (label, color, kind) in enumerate(self.legend):
            ly = self.top + 12 + 18 * i
            if kind == "line":
                p.append(f'<line x1="{lx}" y1="{ly}" x2="{lx + 22}" y2="{ly}" stroke="{color}" stroke-width="3"/>')
            else:
                p.append(f'<rect x="{lx + 4}" y="{ly - 6}" width="12" height="12" fill="{color}"/>')
            p.append(f'<text x="{lx + 28}" y="{ly + 4}" font-size="12">{esc(label)}</text>')
        if self.bar_spec:
            p.append(self.colorbar_svg())
        p.append("</svg>")
        return "".join(p)


def viridis(u):
    stops = [(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)]
    u = min(1.0, max(0.0, u)) * (len(stops) - 1)
    i = min(int(u), len(stops) - 2)
    f = u - i
    c = [round(a + (b - a) * f) for a, b in zip(stops[i], stops[i + 1])]
    return f"rgb({c[0]},{c[1]},{c[2]})"


def error_color(u):  # 0 green .. 1 red.
    u = min(1.0, max(0.0, u))
    return f"rgb({round(40 + 200 * u)},{round(170 - 130 * u)},40)"


# ---- geometry -----------------------------------------------------------------------------
def compose(t, p):
    """t = (x, y, theta) applied to pose p = (x, y, theta)."""
    c, s = math.cos(t[2]), math.sin(t[2])
    return (t[0] + c * p[0] - s * p[1], t[1] + s * p[0] + c * p[1], p[2] + t[2])


class Lookup:
    """Poses by time: nearest within a tolerance, and linear interpolation."""

    def __init__(self, traj):
        self.traj = traj
        self.t = [p[0] for p in traj]

    def nearest(self, t, tol):
        i = bisect.bisect_left(self.t, t)
        best = None
        for j in (i - 1, i):
            if 0 <= j < len(self.t) and abs(self.t[j] - t) <= tol:
                if best is None or abs(self.t[j] - t) < abs(self.t[best] - t):
                    best = j
        return None if best is None else self.traj[best][1:]

    def at(self, t):
        if not self.t or t < self.t[0] or t > self.t[-1]:
            return None
        i = max(1, bisect.bisect_left(self.t, t))
        a, b = self.traj[i - 1], self.traj[min(i, len(self.traj) - 1)]
        f = 0.0 if b[0] == a[0] else (t - a[0]) / (b[0] - a[0])
        return (a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]), a[3])


# ---- sections -----------------------------------------------------------------------------
class Run:
    def __init__(self, out):
        self.out = out
        self.metrics = load_json(os.path.join(out, "eval/metrics.json"))
        self.gt = poses(os.path.join(out, "parsed/ground_truth.json"))
        self.trajs = [(n, poses(os.path.join(out, f))) for n, f in TRAJ_FILES]
        self.trajs = [(n, t) for n, t in self.trajs if t]
        self.map = MapImage(out)
        self.tol = (self.metrics or {}).get("max_time_difference_s", 0.05)

    def transform(self, name):
        m = (self.metrics or {}).get("trajectories", {}).get(name)
        return tuple(m["reference_from_estimate"]) if m else (0.0, 0.0, 0.0)

    def aligned(self, name, traj):
        t = self.transform(name)
        return [(p[0],) + compose(t, p[1:]) for p in traj]

    def extent(self):
        if self.map.uri:
            return self.map.extent
        pts = [p for _, t in self.trajs for p in t] + self.gt
        if not pts:
            return (0, 0, 1, 1)
        return (min(p[1] for p in pts), min(p[2] for p in pts), max(p[1] for p in pts),
                max(p[2] for p in pts))

    def map_plot(self, title):
        x0, y0, x1, y1 = self.extent()
        p = Plot(title, "x (m)", "y (m)", (x0, x1), (y0, y1), width=900, height=680, equal=True)
        if self.map.uri:
            p.image(self.map.uri, self.map.extent)
        return p


def section(title, body, anchor):
    return f'<section id="{anchor}"><h2>{esc(title)}</h2>{body}</section>'


def missing(what):
    return f'<p class="missing">Not in this run: {esc(what)}.</p>'


def summary_section(run):
    m = run.metrics
    if not m:
        return section("Summary", missing("eval/metrics.json (no ground truth, or not evaluated)"), "summary")
    rows = []
    order = [n for n, _ in TRAJ_FILES]
    trajs = sorted(m.get("trajectories", {}).items(),
                   key=lambda kv: order.index(kv[0]) if kv[0] in order else len(order))
    for name, t in trajs:
        ate, rot, rpe = t["ate_m"], t["ate_rotation_rad"], t["rpe"]
        imp = t.get("improvement_over_odometry_pct")
        rows.append(
            f"<tr><td>{esc(name)}</td><td>{t['num_matched']} / {t['num_poses']}</td>"
            f"<td>{ate['rmse']:.3f}</td><td>{ate['mean']:.3f}</td><td>{ate['median']:.3f}</td>"
            f"<td>{ate['max']:.3f}</td><td>{math.degrees(rot['rmse']):.2f}</td>"
            f"<td>{rpe['translation_m']['rmse']:.3f}</td><td>{math.degrees(rpe['rotation_rad']['rmse']):.2f}</td>"
            f"<td>{rpe['num_pairs']}</td><td>{'' if imp is None or name == 'odometry' else f'{imp:.1f}'}</td></tr>")
    c = m.get("campaign", {})
    rpe0 = next(iter(m.get("trajectories", {}).values()), {}).get("rpe", {})
    info = (f"<p>Campaign <b>{esc(c.get('name', '?'))}</b>; alignment <code>{esc(m.get('align'))}</code>; "
            f"poses matched to the ground truth within {run.tol} s; RPE over pairs "
            f"{esc(rpe0.get('delta'))} {esc(rpe0.get('delta_unit'))} apart.</p>")
    table = ("<table><tr><th>trajectory</th><th>matched / poses</th><th>ATE RMSE (m)</th>"
             "<th>ATE mean (m)</th><th>ATE median (m)</th><th>ATE max (m)</th><th>rot. RMSE (deg)</th>"
             "<th>RPE RMSE (m)</th><th>RPE rot. RMSE (deg)</th><th>RPE pairs</th>"
             "<th>vs odometry (%)</th></tr>" + "".join(rows) + "</table>")
    return section("Summary", info + table, "summary")


def error_series(run):
    """Per trajectory: (name, times since start, distances along the truth, errors), each
    estimate pose mapped by reference_from_estimate and matched to the nearest truth pose."""
    gt = Lookup(run.gt)
    dist, acc = [0.0], 0.0
    for a, b in zip(run.gt, run.gt[1:]):
        acc += math.hypot(b[1] - a[1], b[2] - a[2])
        dist.append(acc)
    t0 = run.gt[0][0]
    series = []
    for name, traj in run.trajs:
        ts, ds, es = [], [], []
        for p in run.aligned(name, traj):
            g = gt.nearest(p[0], run.tol)
            if g is None:
                continue
            i = min(bisect.bisect_left(gt.t, p[0]), len(dist) - 1)
            ts.append(p[0] - t0)
            ds.append(dist[i])
            es.append(math.hypot(p[1] - g[0], p[2] - g[1]))
        if es:
            series.append((name, ts, ds, es))
    return series


def errors_section(run):
    if not run.gt or not run.metrics:
        return section("Error over time and distance", missing("ground truth"), "errors")
    series = error_series(run)
    if not series:
        return section("Error over time and distance", missing("poses matched to the ground truth"), "errors")
    emax = max(max(s[3]) for s in series)
    out = []
    for xlabel, k in (("time since start (s)", 1), ("distance travelled along the ground truth (m)", 2)):
        xs = [x for s in series for x in s[k]]
        p = Plot("Position error against the ground truth", xlabel, "position error (m)",
                 (min(xs), max(xs)), (0, emax * 1.05))
        for s in series:
            p.line(s[k], s[3], COLORS.get(s[0], "#777"), s[0])
        out.append(p.svg())
    return section("Error over time and distance", "".join(out), "errors")


def trajectories_section(run):
    if not run.trajs:
        return section("Trajectories", missing("trajectories"), "trajectories")
    p = run.map_plot("Trajectories over the occupancy map" if run.map.uri else "Trajectories")
    for name, traj in run.trajs:
        a = run.aligned(name, traj)
        p.line([q[1] for q in a], [q[2] for q in a], COLORS.get(name, "#777"), name, width=1.6)
    if run.gt:  # On top, dashed, so the estimates under it stay visible.
        p.line([q[1] for q in run.gt], [q[2] for q in run.gt], COLORS["ground truth"],
               "ground truth", width=1.4, dash="5,4")
    note = "" if run.map.uri else missing("map/map.pgm (no LiDAR map)")
    return section("Trajectories", note + p.svg(), "trajectories")


def model_section(run):
    parts = []
    for tech in ("wifi", "lte"):
        m = load_json(os.path.join(run.out, f"radio/model_{tech}.json"))
        if not m or not m.get("bins"):
            continue
        w = m.get("bin_width", 0.05)
        bins = m["bins"]
        lookup = m.get("lookup", [])
        dmax = max([b.get("mean_d_m", 0) + math.sqrt(max(0, b.get("var_d_m2", 0))) for b in bins] + [1.0])
        cmax = max([b.get("count", 0) for b in bins] + [1])
        p = Plot(f"Radio model ({tech}): distance against similarity", "similarity s",
                 "distance (m)", (0, len(bins) * w), (0, dmax * 1.05), legend_width=190)
        for i, b in enumerate(bins):
            if b.get("count", 0) > 0:
                p.bar(i * w, (i + 1) * w, dmax * b["count"] / cmax, "#c6dbef")
        p.add_legend(f"bin count (max {cmax})", "#c6dbef", "box")
        xs = [(i + 0.5) * w for i, b in enumerate(bins) if b.get("count", 0) > 0]
        ys = [b["mean_d_m"] for b in bins if b.get("count", 0) > 0]
        for x, b in zip(xs, [b for b in bins if b.get("count", 0) > 0]):
            sd = math.sqrt(max(0.0, b.get("var_d_m2", 0.0)))
            p.segment(x, b["mean_d_m"] - sd, x, b["mean_d_m"] + sd, "#6baed6", 1.0)
            p.dot(x, b["mean_d_m"], "#08519c", 2.5)
        p.add_legend("bin mean ± 1 sd", "#08519c", "box")
        if lookup:
            p.line([k["s"] for k in lookup], [k["mean_d_m"] for k in lookup], "#e6550d", "fitted lookup", 2.0)
        png = os.path.join(run.out, f"radio/model_{tech}.png")
        parts.append(p.svg())
        rows = "".join(f"<tr><td>[{i * w:.2f}, {(i + 1) * w:.2f})</td><td>{b.get('count', 0)}</td>"
                       f"<td>{b.get('mean_d_m', 0):.2f}</td><td>{math.sqrt(max(0, b.get('var_d_m2', 0))):.2f}</td></tr>"
                       for i, b in enumerate(bins) if b.get("count", 0) > 0)
        parts.append(f"<details><summary>{tech} bins</summary><table><tr><th>similarity bin</th>"
                     f"<th>pairs</th><th>mean distance (m)</th><th>sd (m)</th></tr>{rows}</table></details>")
        if os.path.exists(png):
            with open(png, "rb") as f:
                parts.append(f'<p>rs-train\'s plot (model_{tech}.png):</p><img alt="model_{tech}" '
                             f'src="{data_uri(f.read())}">')
    return section("Radio models", "".join(parts) or missing("radio/model_*.json"), "models")


def radio_map_section(run, max_transmitters=2):
    parts = []
    for tech in ("wifi", "lte"):
        doc = load_json(os.path.join(run.out, f"radio/radio_map_{tech}.json"))
        if not doc or not doc.get("fingerprints"):
            continue
        fps = doc["fingerprints"]
        seen = {}
        for f in fps:
            for tx in f["rss_dbm"]:
                seen[tx] = seen.get(tx, 0) + 1
        for k, (tx, n) in enumerate(sorted(seen.items(), key=lambda kv: (-kv[1], kv[0]))[:max_transmitters]):
            vals = [(f["x_m"], f["y_m"], f["rss_dbm"][tx]) for f in fps if tx in f["rss_dbm"]]
            lo, hi = min(v[2] for v in vals), max(v[2] for v in vals)
            p = run.map_plot(f"{tech} transmitter {tx}: RSS at the optimized poses "
                             f"({'most' if k == 0 else f'#{k + 1} most'} seen, {n} scans)")
            for x, y, v in vals:
                p.dot(x, y, viridis((v - lo) / (hi - lo) if hi > lo else 0.5), 3.0)
            p.colorbar(lo, hi, viridis, "RSS (dBm)")
            parts.append(p.svg())
    return section("Radio maps on the map frame", "".join(parts) or missing("radio/radio_map_*.json"), "radio-maps")


def loops_section(run):
    gt = Lookup(run.gt) if run.gt else None
    files = [("wifi", "radio/loops_wifi.json"), ("lte", "radio/loops_lte.json"),
             ("lidar", "lidar/loops_lidar.json")]
    rows, plots = [], []
    for label, path in files:
        doc = load_json(os.path.join(run.out, path))
        if not doc:
            continue
        est = dict(run.trajs).get(label) or []
        ref = gt or (Lookup(run.aligned(label, est)) if est else None)
        if ref is None:
            continue
        items = []
        for c in doc.get("constraints", []):
            a = c.get("attributes", {})
            rejected = a.get("consistent") is False or a.get("accepted") is False
            pi, pj = ref.at(c["t_i_s"]), ref.at(c["t_j_s"])
            if pi is None or pj is None:
                continue
            err = None
            if gt is not None:
                if c["type"] == "distance":
                    err = abs(c["distance_m"] - math.hypot(pj[0] - pi[0], pj[1] - pi[1]))
                else:
                    # i_from_j against the truth: ground-truth j expressed in frame i.
                    dx, dy = pj[0] - pi[0], pj[1] - pi[1]
                    cs, sn = math.cos(pi[2]), math.sin(pi[2])
                    err = math.hypot(c["i_from_j"][0] - (cs * dx + sn * dy),
                                     c["i_from_j"][1] - (-sn * dx + cs * dy))
            items.append((rejected, err, pi, pj))
        errs = [e for (_, e, _, _) in items if e is not None]
        rej = sum(1 for it in items if it[0])
        rows.append(f"<tr><td>{label}</td><td>{len(items) - rej}</td><td>{rej}</td>"
                    f"<td>{'%.2f' % (sum(errs) / len(errs)) if errs else '-'}</td>"
                    f"<td>{'%.2f' % max(errs) if errs else '-'}</td></tr>")
        if not items:
            continue
        scale = 2.0 if label != "lidar" else 0.5  # Colour saturates at this error (m).
        p = run.map_plot(f"{label} loop closures ({len(items)}), drawn between the "
                         + ("true poses" if gt else "estimated poses"))
        # Worst last, so the bad closures are on top.
        for rejected, err, pi, pj in sorted(items, key=lambda it: -1 if it[1] is None else it[1]):
            color = "#888" if err is None else error_color(err / scale)
            p.segment(pi[0], pi[1], pj[0], pj[1], color, 1.4 if label == "lidar" else 0.8,
                      f"{'rejected' if rejected else 'accepted'}, error "
                      f"{'?' if err is None else round(err, 2)} m")
            if rejected:
                p.dot((pi[0] + pj[0]) / 2, (pi[1] + pj[1]) / 2, "#000", 2.5)
        p.add_legend("rejected: black dot", "#000", "box")
        if gt:
            p.colorbar(0, scale, error_color, "error vs truth (m)")
        plots.append(p.svg())
    if not rows:
        return section("Loop closures", missing("loop closure files"), "loops")
    table = ("<table><tr><th>loops</th><th>accepted</th><th>rejected</th><th>mean error vs truth (m)</th>"
             "<th>max error (m)</th></tr>" + "".join(rows) + "</table>")
    note = ("<p>Radio loops are distance constraints (error = |distance - true distance|); LiDAR loops "
            "are relative poses (error = translation error of i_from_j against the truth). Rejected = "
            "LiDAR loops flagged inconsistent; rejected radio candidates are not stored, only counted "
            "(radio/loops_*.json stats).</p>")
    return section("Loop closures", table + note + "".join(plots), "loops")


def timings_section(run):
    path = os.path.join(run.out, "timings.tsv")
    rows = {}
    try:
        with open(path) as f:
            for line in f:
                fields = line.rstrip("\n").split("\t")
                if len(fields) == 3:
                    rows[(fields[0], fields[2])] = float(fields[1])
    except (OSError, ValueError):
        return section("Stage timings", missing("timings.tsv (stage timings are recorded by make runs)"), "timings")
    body = "".join(f"<tr><td>{esc(t)}</td><td>{esc(os.path.relpath(o, run.out) if o else '')}</td>"
                   f"<td>{s:.2f}</td></tr>" for (t, o), s in rows.items())
    total = sum(rows.values())
    return section("Stage timings", "<table><tr><th>stage</th><th>output</th><th>wall time (s)</th></tr>"
                   f"{body}<tr><th>total</th><th></th><th>{total:.2f}</th></tr></table>", "timings")


def config_section(run):
    d = os.path.join(run.out, "config")
    try:
        names = sorted(n for n in os.listdir(d) if n.endswith(".yaml"))
    except OSError:
        return section("Config", missing("config/"), "config")
    parts = []
    for n in names:
        with open(os.path.join(d, n)) as f:
            parts.append(f"<details><summary>{esc(n)}</summary><pre>{esc(f.read())}</pre></details>")
    return section("Config", "".join(parts), "config")


SCRIPT = """<script>
// Marks <body data-images-ok="loaded/total"> at the load event, which waits for every <img>
// and for the Image objects made here from the SVG <image> sources.
(function () {
  var probes = Array.prototype.slice.call(document.images);
  document.querySelectorAll('svg image').forEach(function (i) {
    var img = new Image();
    img.src = i.getAttribute('href');
    probes.push(img);
  });
  window.addEventListener('load', function () {
    var n = probes.filter(function (i) { return i.complete && i.naturalWidth > 0; }).length;
    document.body.setAttribute('data-images-ok', n + '/' + probes.length);
  });
})();
</script>"""

STYLE = """<style>
body { font-family: sans-serif; margin: 20px auto; max-width: 1000px; color: #222; }
table { border-collapse: collapse; margin: 8px 0; font-size: 13px; }
td, th { border: 1px solid #ccc; padding: 3px 8px; text-align: right; }
td:first-child, th:first-child { text-align: left; }
.missing { color: #a00; } svg, img { display: block; margin: 8px 0; max-width: 100%; height: auto; }
pre { background: #f6f6f6; padding: 8px; font-size: 12px; overflow-x: auto; }
nav a { margin-right: 12px; }
</style>"""


def report(out):
    run = Run(out)
    sections = [summary_section(run), errors_section(run), trajectories_section(run),
                model_section(run), radio_map_section(run), loops_section(run),
                timings_section(run), config_section(run)]
    name = (run.metrics or {}).get("campaign", {}).get("name") or os.path.basename(os.path.abspath(out))
    nav = "".join(f'<a href="#{a}">{t}</a>' for a, t in (
        ("summary", "Summary"), ("errors", "Errors"), ("trajectories", "Trajectories"),
        ("models", "Radio models"), ("radio-maps", "Radio maps"), ("loops", "Loop closures"),
        ("timings", "Timings"), ("config", "Config")))
    return (f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>radioslam report: '
            f'{esc(name)}</title><link rel="icon" href="data:,">{STYLE}</head><body><h1>radioslam report: {esc(name)}</h1>'
            f"<nav>{nav}</nav>{''.join(sections)}{SCRIPT}</body></html>\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--out", help="output file (default OUT/report.html)")
    a = ap.parse_args()
    if not os.path.isdir(a.out_dir):
        print(f"report.py: {a.out_dir}: not a directory", file=sys.stderr)
        return 2
    path = a.out or os.path.join(a.out_dir, "report.html")
    text = report(a.out_dir)
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    print(f"report.py: wrote {path} ({len(text) // 1024} KiB)", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
