#!/usr/bin/env python3
"""What the radio closures of the ILC oracle run are worth (issue 10), a diagnosis only.

Usage: scripts/ilc-oracle-closures.py BUILD_DIR RUN_DIR   (RUN_DIR: an OUT of `make pipeline`
with ground truth, e.g. the ILC floor with parse.ilc20.anchor first_waypoint and
radio_loops.likelihood within). Prints markdown.

1. The run's closures (radio/loops_wifi.json) against the truth: per similarity bin, the true
   distance between the two poses (ground_truth.json, linear interpolation at the closure's
   times) beside the model's mean and bound z, and the share of closures truly beyond z
   (a calibrated 0.9 quantile leaves 10 % beyond it).
2. The same closure pairs given to rs-optimize with the run's optimize config, with no robust
   loss on WiFi, and with the run's closures decided once at the start (GNC-TLS at 1 sigma from
   the initial estimate): the run's closures; only those whose pair is truly within z; every
   pair at its true distance (gaussian, sigma 1 m: what a perfect distance likelihood could
   give); and the pairs truly under 3 m apart, at their true distance. Ground truth builds these
   closure files only; rs-optimize never sees it.
"""
import bisect
import json
import math
import os
import subprocess
import sys

BINS = [(0.85, 0.88), (0.88, 0.9), (0.9, 0.92), (0.92, 0.95), (0.95, 1.0001)]
EXACT_SIGMA_M = 1.0  # sigma of the closures set at their true distance (m)
CLOSE_M = 3.0  # "truly close" pairs: true distance below this (m)
ROBUST = {  # robust_losses lines appended to the run's optimize section ("": unchanged)
    "run's optimize config": "",
    "no robust loss": '  robust_losses: [odometry:none, "wifi:none"]\n',
    "decided once at the start": '  robust_losses: [odometry:none, "wifi:gnc:1"]\n'
                                 "  gnc:\n    start: initial\n",
}


def interpolator(poses):
    """Position at time t by linear interpolation (clamped at the ends); max gap reported."""
    ts = [p[0] for p in poses]

    def at(t):
        k = min(max(bisect.bisect_left(ts, t), 1), len(ts) - 1)
        a, b = poses[k - 1], poses[k]
        w = (t - a[0]) / (b[0] - a[0]) if b[0] > a[0] else 0.0
        return (a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2]))

    return at


def quantile(sorted_values, q):
    return sorted_values[min(len(sorted_values) - 1, int(q * len(sorted_values)))]


def bin_table(closures, true_d):
    print("| similarity | closures | true d median (m) | true d p90 (m) | model mean (m) "
          "| bound z (m) | truly beyond z |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for lo, hi in BINS:
        idx = [k for k, c in enumerate(closures) if lo <= c["attributes"]["similarity"] < hi]
        if not idx:
            continue
        d = sorted(true_d[k] for k in idx)
        mean = sum(closures[k]["attributes"]["model_mean_m"] for k in idx) / len(idx)
        z = sum(closures[k]["distance_m"] for k in idx) / len(idx)
        beyond = sum(true_d[k] > closures[k]["distance_m"] for k in idx) / len(idx)
        print(f"| [{lo:.2f}, {min(hi, 1.0):.2f}) | {len(idx)} | {quantile(d, 0.5):.1f} "
              f"| {quantile(d, 0.9):.1f} | {mean:.1f} | {z:.1f} | {100 * beyond:.0f} % |")
    n = len(closures)
    beyond = sum(t > c["distance_m"] for c, t in zip(closures, true_d))
    print(f"\nAll {n} closures: {beyond} ({100 * beyond / n:.0f} %) truly beyond their bound z.")


def closure_sets(loops, closures, true_d):
    """The closure files of part 2: name -> constraint list."""
    exact = []
    for c, d in zip(closures, true_d):
        e = dict(c, distance_m=d, sigma_m=EXACT_SIGMA_M, form="gaussian")
        exact.append(e)
    return {
        "the run's closures": closures,
        "only those truly within z": [c for c, d in zip(closures, true_d) if d <= c["distance_m"]],
        f"all, at the true distance (sigma {EXACT_SIGMA_M:g} m)": exact,
        f"truly under {CLOSE_M:g} m apart, at the true distance": [
            e for e, d in zip(exact, true_d) if d < CLOSE_M],
    }


def solve(bin_dir, run, work, loops, name, constraints, optimize_yaml):
    """rs-optimize + rs-evaluate on one closure set; returns the WiFi SLAM ATE rmse."""
    path = os.path.join(work, f"{name}.json")
    with open(path, "w") as f:
        json.dump(dict(loops, constraints=constraints), f)
    traj = os.path.join(work, f"{name}.traj.json")
    log = open(os.path.join(work, f"{name}.log"), "w")
    subprocess.run([f"{bin_dir}/rs-optimize", "--odometry", f"{run}/parsed/odometry.bin",
                    "--constraints", path, "--config", optimize_yaml, "--out", traj],
                   check=True, stdout=log, stderr=log)
    metrics = os.path.join(work, f"{name}.metrics.json")
    subprocess.run([f"{bin_dir}/rs-evaluate", "--ground-truth", f"{run}/parsed/ground_truth.json",
                    "--campaign-summary", f"{run}/parsed/campaign.json",
                    "--trajectory", f"odometry={run}/parsed/odometry.json",
                    "--trajectory", f"wifi={traj}", "--config", f"{run}/config/evaluate.yaml",
                    "--out-metrics", metrics, "--out-table", os.path.join(work, f"{name}.md"),
                    "--out-plot", os.path.join(work, f"{name}.png")], check=True, stdout=log, stderr=log)
    t = json.load(open(metrics))["trajectories"]
    return t["wifi"]["ate_m"]["rmse"], t["odometry"]["ate_m"]["rmse"]


def optimize_configs(run, work):
    base = open(f"{run}/config/optimize.yaml").read()
    out = {}
    for k, (label, extra) in enumerate(ROBUST.items()):
        path = os.path.join(work, f"optimize-{k}.yaml")
        with open(path, "w") as f:
            f.write(base.replace("optimize:\n", "optimize:\n" + extra, 1))
        out[label] = path
    return out


def main():
    bin_dir, run = os.path.join(sys.argv[1], "bin"), sys.argv[2]
    loops = json.load(open(f"{run}/radio/loops_wifi.json"))
    closures = [c for c in loops["constraints"] if c["type"] == "distance"]
    truth = interpolator(json.load(open(f"{run}/parsed/ground_truth.json"))["poses"])
    true_d = [math.dist(truth(c["t_i_s"]), truth(c["t_j_s"])) for c in closures]
    bin_table(closures, true_d)
    work = os.path.join(run, "oracle-closures")
    os.makedirs(work, exist_ok=True)
    configs = optimize_configs(run, work)
    print("\n| closures given to rs-optimize | number | " + " | ".join(configs) + " |")
    print("|---|---:|" + "---:|" * len(configs))
    odometry = None
    for k, (label, cs) in enumerate(closure_sets(loops, closures, true_d).items()):
        cells = []
        for j, (robust, yaml) in enumerate(configs.items()):
            rmse, odometry = solve(bin_dir, run, work, loops, f"set{k}-{j}", cs, yaml)
            cells.append(f"{rmse:.2f}")
        print(f"| {label} | {len(cs)} | " + " | ".join(cells) + " |")
    print(f"\nWiFi SLAM ATE rmse (m) after SE2 alignment; odometry (PDR) {odometry:.2f} m.")


if __name__ == "__main__":
    main()
