#!/usr/bin/env python3
"""placement_component.py TRAJ OPT_LOG GROUND_TRUTH G2O_OPTIMIZED [G2O]: error of the placed sessions.

The largest placement component of a multi-session rs-optimize run (session_link none) holds
the sessions not named in rs-optimize's "sessions ... have no tie" warning (OPT_LOG, its
stderr). Its node poses after the joint solve (G2O_OPTIMIZED, rs-optimize --out-g2o-optimized;
the node times are found in TRAJ, the trajectory densified between nodes, which passes through
every node), or with G2O the initial estimates of rs-optimize --out-g2o (the placement before
the joint solve) at the same node times, are matched to the ground truth
nearest in time (within 0.05 s, as rs-evaluate), SE2-aligned on those poses alone (closed
form, Umeyama 1991), and printed as: placed sessions, rmse (m), sessions whose mean error is
under 10 m. Standard library only.
"""
import bisect
import json
import math
import re
import sys


def vertices(path):
    return [[float(x) for x in l.split()[2:5]] for l in open(path) if l.startswith("VERTEX_SE2")]


def node_times(dense, nodes, path):
    """The times of the dense poses that are the nodes (in order, to the g2o's 10 digits)."""
    times, k = [], 0
    for v in nodes:
        while k < len(dense) and not all(
                abs(a - b) <= 1e-6 * max(1.0, abs(b)) for a, b in zip(dense[k][1:3], v[0:2])):
            k += 1
        if k == len(dense):
            sys.exit(f"{path}: a vertex at ({v[0]}, {v[1]}) is not on the trajectory")
        times.append(dense[k][0])
        k += 1
    return times


def main(traj_path, log_path, gt_path, optimized_path, g2o_path=None):
    gt = json.load(open(gt_path))["poses"]
    gt_t = [p[0] for p in gt]
    traj = json.load(open(traj_path))
    nodes = vertices(optimized_path)
    times = node_times(traj["poses"], nodes, optimized_path)
    if g2o_path:
        nodes = vertices(g2o_path)
        if len(nodes) != len(times):
            sys.exit(f"{g2o_path}: {len(nodes)} vertices, {optimized_path} has {len(times)}")
    poses = [[t, v[0], v[1]] for t, v in zip(times, nodes)]
    starts = traj.get("segment_starts_s", [])
    m = re.search(r"sessions ([\d, ]+) \(of", open(log_path).read())
    unplaced = {int(s) for s in m.group(1).split(",")} if m else set()
    est, ref, ses = [], [], []
    for p in poses:
        k = bisect.bisect_left(gt_t, p[0])
        k = min((i for i in (k - 1, k) if 0 <= i < len(gt_t)), key=lambda i: abs(gt_t[i] - p[0]))
        s = bisect.bisect_right(starts, p[0])
        if abs(gt_t[k] - p[0]) > 0.05 or s in unplaced:
            continue
        est.append(p[1:3])
        ref.append(gt[k][1:3])
        ses.append(s)
    n = len(est)
    if n < 2:
        sys.exit(f"{traj_path}: fewer than 2 placed poses matched the ground truth")
    me = [sum(p[i] for p in est) / n for i in (0, 1)]
    mr = [sum(p[i] for p in ref) / n for i in (0, 1)]
    c = sum((e[0] - me[0]) * (r[0] - mr[0]) + (e[1] - me[1]) * (r[1] - mr[1]) for e, r in zip(est, ref))
    d = sum((e[0] - me[0]) * (r[1] - mr[1]) - (e[1] - me[1]) * (r[0] - mr[0]) for e, r in zip(est, ref))
    ca, sa = math.cos(math.atan2(d, c)), math.sin(math.atan2(d, c))
    err, per = [], {}
    for e, r, s in zip(est, ref, ses):
        x, y = e[0] - me[0], e[1] - me[1]
        err.append(math.hypot(ca * x - sa * y + mr[0] - r[0], sa * x + ca * y + mr[1] - r[1]))
        per.setdefault(s, []).append(err[-1])
    within = sum(sum(v) / len(v) < 10.0 for v in per.values())
    rmse = math.sqrt(sum(e * e for e in err) / n)
    print(f"{len(starts) + 1 - len(unplaced)} {rmse:.2f} {within}")


if __name__ == "__main__":
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    main(*sys.argv[1:])
