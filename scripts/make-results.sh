#!/usr/bin/env bash
# Regenerates docs/results.md: runs the pipeline on the sample worlds (defaults and the
# paper's settings), the benchmarks, and the real-data checks, then writes the tables.
# Usage: scripts/make-results.sh [BUILD_DIR]   (called by `make results`)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
OUTROOT=out/results
DOC=docs/results.md
mkdir -p "$OUTROOT"

# The independent runs go RESULTS_JOBS at a time (default: one per core); each writes its own
# OUT and log, so the results do not depend on the order.
RESULTS_JOBS=${RESULTS_JOBS:-$(nproc)}
FAILED=0
spawn() {  # spawn COMMAND...: runs it in the background once a job slot is free
  while [ "$(jobs -rp | wc -l)" -ge "$RESULTS_JOBS" ]; do wait -n || FAILED=1; done
  "$@" &
}
join() {  # join: waits for every spawned job; stops when one failed
  while [ -n "$(jobs -rp)" ]; do wait -n || FAILED=1; done
  wait || FAILED=1
  [ "$FAILED" = 0 ] || { echo "make-results: a run failed (see the logs above)" >&2; exit 1; }
}
pipeline() {  # pipeline NAME LOG MAKE-ARGS...: one `make pipeline` into $OUTROOT/NAME
  local name=$1 log=$2
  shift 2
  make --no-print-directory pipeline BUILD="$BUILD" OUT="$OUTROOT/$name" "$@" >>"$log" 2>&1 ||
    { echo "pipeline $name failed; see $log" >&2; return 1; }
}
run() {  # run NAME WORLD [CONFIG]
  : >"$OUTROOT/$1.log"
  pipeline "$1" "$OUTROOT/$1.log" WORLD="data/worlds/$2.yaml" CONFIG="${3:-configs/default.yaml}"
}
ilc20() {  # WiFi SLAM on the ILC floor, and the same model trained on true distances
  : >"$OUTROOT/ilc20.log"
  pipeline ilc20 "$OUTROOT/ilc20.log" CAMPAIGN="$ILC" CONFIG=configs/ilc20.yaml LIDAR=0 \
    TECHS=wifi || return 1
  # (waypoints as the "odometry" labels).
  "$BUILD/bin/rs-train" --fingerprints "$OUTROOT/ilc20/parsed/fingerprints.json" \
    --odometry "$OUTROOT/ilc20/parsed/ground_truth.json" --technology wifi \
    --config "$OUTROOT/ilc20/config/train.yaml" --out "$OUTROOT/ilc20/radio/model_wifi_true.json" \
    --plot "$OUTROOT/ilc20/radio/model_wifi_true.png" >>"$OUTROOT/ilc20.log" 2>&1
  # Session placement (session_link none) per likelihood and similarity threshold.
  scripts/ilc-placement.sh "$BUILD" "$OUTROOT/ilc20" >"$OUTROOT/ilc20-placement.md" \
    2>>"$OUTROOT/ilc20.log"
}
likelihood() {  # likelihood NAME BASE_CONFIG LIKELIHOOD MAKE-ARGS...: WiFi SLAM, one likelihood
  local name="lik-$1-$3" base=$2 l=$3
  shift 3
  # BASE_CONFIG with radio_loops.likelihood set ("" = the defaults); "oracle" in NAME also
  # anchors each ILC trace at its true first waypoint (a diagnosis, never a real run).
  { if [ -n "$base" ]; then cat "$base"; fi
    grep -q '^radio_loops:' "${base:-/dev/null}" || echo "radio_loops:"; } |
    sed "/^radio_loops:/a\\  likelihood: $l" |
    if [[ $name == *oracle* ]]; then sed '/^parse:/a\\  ilc20:\n    anchor: first_waypoint'; else cat; fi \
      >"$OUTROOT/$name.yaml"
  : >"$OUTROOT/$name.log"
  pipeline "$name" "$OUTROOT/$name.log" CONFIG="$OUTROOT/$name.yaml" LIDAR=0 TECHS=wifi "$@"
}
carmen() {  # carmen LOG [RADIO=0]: the real log with synthesized odometry and radio
  local name="carmen-$1${2:+-lidar-only}"
  : >"$OUTROOT/$name.log"
  pipeline "$name" "$OUTROOT/$name.log" LOG="$CARMEN/$1-corrected.log.gz" \
    LOG_CONFIG=configs/carmen.yaml RADIO_WORLD="data/worlds/carmen-$1-radio.yaml" ${2:+"$2"}
}
ros2_intel() {  # ros2_intel STORAGE: the Intel campaign as a ROS 2 bag, then the pipeline
  local bag="$OUTROOT/bags/intel_$1" log="$OUTROOT/ros2-$1.log"
  rm -rf "$bag"
  "$BUILD/bin/campaign_to_rosbag2" "$CARMEN/intel-corrected.log.gz" configs/carmen.yaml "$bag" \
    "$1" $([ "$1" = mcap ] && echo zstd) >"$log" 2>&1 || return 1
  pipeline "ros2-intel-$1" "$log" LOG="$bag" LOG_CONFIG="$OUTROOT/intel-ros2.yaml" \
    RADIO_WORLD=data/worlds/carmen-intel-radio.yaml
}
b14() {  # b14 NAME CAMPAIGN-DIR...: the robot's WiFi runs, one alone or several merged
  local name=$1
  shift
  : >"$OUTROOT/$name.log"
  pipeline "$name" "$OUTROOT/$name.log" CAMPAIGNS="$*" CONFIG=configs/robot-wifi.yaml LIDAR=0 \
    TECHS=wifi
}
oracle_closures() {  # the ILC oracle run's closures against the truth (a diagnosis, issue 10)
  python3 scripts/ilc-oracle-closures.py "$BUILD" "$OUTROOT/lik-ilc20-oracle-within" \
    >"$OUTROOT/ilc20-oracle-closures.md" 2>"$OUTROOT/ilc20-oracle-closures.log" ||
    { echo "oracle closure study failed; see $OUTROOT/ilc20-oracle-closures.log" >&2; return 1; }
}
fused_seed() {  # fused_seed WORLD SEED: Radio SLAM (WiFi, LTE, fused) on WORLD simulated with SEED
  local name="fused-$1-seed$2"
  printf 'simulate:\n  seed: %s\n' "$2" >"$OUTROOT/$name.yaml"
  : >"$OUTROOT/$name.log"
  pipeline "$name" "$OUTROOT/$name.log" WORLD="data/worlds/$1.yaml" CONFIG="$OUTROOT/$name.yaml" \
    LIDAR=0
}
robustness() {  # robustness RUN: the false-closure study on one sample run
  scripts/robustness.sh "$BUILD" "$OUTROOT/$1" >"$OUTROOT/robustness-$1.md" \
    2>"$OUTROOT/robustness-$1.log" ||
    { echo "robustness study $1 failed; see $OUTROOT/robustness-$1.log" >&2; return 1; }
}

run_cost_measure() {  # -> $OUTROOT/cost-building.json: wall and CPU of a building run, from scratch
  rm -rf "$OUTROOT/cost-building"
  python3 - "$BUILD" "$OUTROOT/cost-building" <<'PY'
import json, os, resource, subprocess, sys, time
build, out = sys.argv[1:]
env = dict(os.environ, MAKEFLAGS="", MAKELEVEL="", MFLAGS="")
r0, t0 = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
with open(out + ".log", "w") as log:
    subprocess.run(["make", "--no-print-directory", "pipeline", f"BUILD={build}",
                    "WORLD=data/worlds/building.yaml", "CONFIG=configs/default.yaml",
                    f"OUT={out}"], stdout=log, stderr=subprocess.STDOUT, check=True, env=env)
r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
cpu = r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime
json.dump({"wall_s": time.perf_counter() - t0, "cpu_s": cpu,
           "load_average": os.getloadavg()}, open(out + ".json", "w"))
PY
}
ILC=../shared/datasets/ilc20-site1-F1
CARMEN=../shared/datasets/carmen-corrected
B14=../shared/datasets/robot-wifi-miyagusuku
# The longest runs first.
spawn run building building
spawn run building-paper building configs/paper.yaml
# Held out (issue 14): a world and seed no default was tuned on, reported beside the tuned runs.
spawn run building-heldout building-heldout configs/heldout.yaml
spawn run small small
[ -d "$ILC" ] && spawn ilc20
# Multi-session: the building campaign split into sessions with unknown start poses, and the
# robot's three WiFi runs alone and merged.
spawn run building-split building configs/split.yaml
spawn run building-heldout-split building-heldout configs/heldout-split.yaml
# The fused WiFi+LTE graph judged on seeds no fused default was chosen on (issue 9).
for seed in 3 5; do spawn fused_seed building "$seed"; done
spawn fused_seed small 3
B14_RUNS=()
for r in 1 2 3; do
  [ -d "$B14/b14test$r" ] || continue
  spawn b14 "b14test$r" "$B14/b14test$r"
  B14_RUNS+=("$B14/b14test$r")
done
[ ${#B14_RUNS[@]} -eq 3 ] && spawn b14 b14-merged "${B14_RUNS[@]}"
# The radio closure likelihoods side by side (issue 10): WiFi only, no LiDAR.
ROBOT=../shared/datasets/robot-wifi-miyagusuku
printf 'evaluate:\n  align: se2\n' >"$OUTROOT/robot-se2.yaml"
# The oracle anchor with the closures truncated at the anchored estimate (GNC-TLS decided once
# there, at 1 sigma): does radio still hurt a well-placed campaign?
sed '/^optimize:/a\  robust_losses: [odometry:none, "wifi:gnc:1"]\n  gnc:\n    start: initial' \
  configs/ilc20.yaml >"$OUTROOT/ilc20-truncated.yaml"
[ -d "$ILC" ] && spawn likelihood ilc20-oracle-truncated "$OUTROOT/ilc20-truncated.yaml" within \
  CAMPAIGN="$ILC"
for l in gaussian within; do
  spawn likelihood building "" "$l" WORLD=data/worlds/building.yaml
  spawn likelihood small "" "$l" WORLD=data/worlds/small.yaml
  if [ -d "$ILC" ]; then
    spawn likelihood ilc20 configs/ilc20.yaml "$l" CAMPAIGN="$ILC"
    spawn likelihood ilc20-oracle configs/ilc20.yaml "$l" CAMPAIGN="$ILC"
  fi
  for run in b14test1 b14test2 b14test3; do
    [ -d "$ROBOT/$run" ] && spawn likelihood "$run" "$OUTROOT/robot-se2.yaml" "$l" CAMPAIGN="$ROBOT/$run"
  done
done
for log in intel aces; do
  [ -f "$CARMEN/$log-corrected.log.gz" ] || continue
  spawn carmen "$log"
  # LiDAR-only baseline (GMapping-class input): the same scans and odometry, radio ignored.
  spawn carmen "$log" RADIO=0
done
# The Intel campaign as ROS 2 bags (tests/ros/campaign_to_rosbag2: odometry, truth and scans of
# the CARMEN parse, the mount on /tf_static), then the same pipeline from each bag.
ROS2_RUNS=()
if [ -f "$CARMEN/intel-corrected.log.gz" ] && [ -x "$BUILD/bin/campaign_to_rosbag2" ]; then
  printf 'parse:\n  format: rosbag\n  rosbag:\n    ground_truth_topic: /ground_truth\n' \
    >"$OUTROOT/intel-ros2.yaml"
  for storage in sqlite3 mcap; do
    spawn ros2_intel "$storage"
    ROS2_RUNS+=("$storage")
  done
fi
join
# False-closure study (issue 9): labelled false WiFi closures injected into the two sample
# runs, re-optimised with least squares, the fixed Cauchy kernel and the defaults (GNC-TLS).
spawn robustness building
spawn robustness small
[ -f "$OUTROOT/lik-ilc20-oracle-within/eval/metrics.json" ] && spawn oracle_closures
join
# Run cost (issue 15): one more building run from scratch, alone (no other make-results job).
run_cost_measure
{ cat "$OUTROOT/robustness-small.md"; tail -n +3 "$OUTROOT/robustness-building.md"; } \
  >"$OUTROOT/robustness.md"

# Images linked from results.md: the final CARMEN maps and the building map comparison.
mkdir -p docs/img
for log in intel aces; do
  m="$OUTROOT/carmen-$log/map/map.png"
  if [ -f "$m" ]; then cp "$m" "docs/img/carmen-$log-map.png"; fi
done
cp "$OUTROOT/building/map/map_compare.png" docs/img/building-map-compare.png

map_quality() {  # map_quality OUT -> "near-wall share / observed share" of the final map
  python3 - "$1/map/map_quality.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))["maps"][0]
print(f"{100 * m['occupied_near_wall_share']:.1f} % / {100 * m['observed_wall_share']:.1f} %")
PY
}
lidar_rmse() {  # lidar_rmse OUT -> ATE rmse of the final LiDAR trajectory
  python3 - "$1/eval/metrics.json" <<'PY'
import json, sys
print(f"{json.load(open(sys.argv[1]))['trajectories']['lidar']['ate_m']['rmse']:.3f} m")
PY
}
icp_stats() {  # icp_stats OUT -> chain and skip edges of rs-lidar-odometry
  python3 - "$1/lidar/icp.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))["statistics"]
print(f"{s['num_keyframes']} keyframes, {s['num_icp']} ICP matches, {s['num_fallback']} odometry "
      f"fallbacks, {s['num_skip']} skip edges ({s['num_skip_rejected']} rejected)")
PY
}
closure_truth() {  # closure_truth OUT -> true distance of the accepted radio closures
  python3 - "$1" <<'PY'
import bisect, json, math, sys
out = sys.argv[1]
gt = json.load(open(f"{out}/parsed/ground_truth.json"))["poses"]
ts = [p[0] for p in gt]
def at(t):
    i = min(max(bisect.bisect_left(ts, t), 1), len(ts) - 1)
    a, b = gt[i - 1], gt[i]
    w = min(max((t - a[0]) / (b[0] - a[0]), 0.0), 1.0) if b[0] > a[0] else 0.0
    return a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2])
parts = []
for tech in ("wifi", "lte"):
    cs = json.load(open(f"{out}/radio/loops_{tech}.json"))["constraints"]
    d = sorted(math.dist(at(c["t_i_s"]), at(c["t_j_s"])) for c in cs)
    if not d:
        continue
    far = sum(x > 15.0 for x in d) / len(d)
    parts.append(f"{tech.replace('wifi', 'WiFi').replace('lte', 'LTE')} {len(d)} closures, true "
                 f"distance median {d[len(d) // 2]:.1f} m, {100 * far:.0f} % over 15 m")
print("; ".join(parts))
PY
}
loop_stats() {  # loop_stats OUT -> accepted radio and LiDAR closures
  python3 - "$1" <<'PY'
import json, sys
out = sys.argv[1]
wj = json.load(open(f"{out}/radio/loops_wifi.json"))
lj = json.load(open(f"{out}/radio/loops_lte.json"))
w, l = wj["stats"], lj["stats"]
d = json.load(open(f"{out}/lidar/loops_lidar.json"))["statistics"]
def merged(j):  # radio_loops.merge: closures after merging, when it merged any
    m = j.get("merge", {})
    return f" ({m['num_output']} after merging)" if m and m["num_output"] != m["num_input"] else ""
print(f"WiFi {w['accepted']} of {w['candidates_examined']} examined{merged(wj)}; LTE "
      f"{l['accepted']} of {l['candidates_examined']}{merged(lj)}; LiDAR {d['num_accepted']} of "
      f"{d['num_candidates']} candidates")
PY
}

summary() {  # the headline numbers next to the paper's
  python3 - "$OUTROOT" <<'PY'
import json, os, sys
root = sys.argv[1]
def ate(run, name, stat="mean"):
    m = json.load(open(f"{root}/{run}/eval/metrics.json"))["trajectories"]
    return m[name]["ate_m"][stat]
b = "building"
o, w, l, x = (ate(b, n) for n in ("odometry", "wifi", "lte", "lidar"))
print("| | this run (building world, defaults) | paper |")
print("|---|---|---|")
print(f"| WiFi SLAM mean error | {w:.2f} m, {100 * (1 - w / o):.0f} % better than odometry ({o:.2f} m) "
      "| 3.69–8.82 m, 63–91 % better |")
print(f"| LTE SLAM mean error | {l:.2f} m ({100 * (1 - l / o):.0f} % better than odometry) "
      "| 5.18–18.38 m |")
print(f"| WiFi+LTE SLAM (one graph) mean error | {ate(b, 'fused'):.2f} m | |")
print(f"| Radio+LiDAR SLAM mean error | {x:.3f} m | 0.84 m (GMapping 4.31 m) |")
pw, po = ate(b + "-paper", "wifi"), ate(b + "-paper", "odometry")
print(f"| WiFi SLAM with the paper's settings | {pw:.2f} m (odometry {po:.2f} m) | |")
h = b + "-heldout"
ho, hw, hx = (ate(h, n) for n in ("odometry", "wifi", "lidar"))
print(f"| Held-out world (building-heldout, seed 7): WiFi SLAM / Radio+LiDAR SLAM mean error "
      f"| {hw:.2f} m ({100 * (1 - hw / ho):.0f} % better than odometry, {ho:.2f} m) / "
      f"{hx:.3f} m | |")
if os.path.exists(f"{root}/ilc20/eval/metrics.json"):
    i_w, i_o = ate("ilc20", "wifi", "rmse"), ate("ilc20", "odometry", "rmse")
    print(f"| Real ILC 2.0 floor: WiFi SLAM vs PDR (rmse) | {i_w:.1f} m vs {i_o:.1f} m | |")
PY
}
fused_table() {  # the fused WiFi+LTE graph against WiFi SLAM alone, on every world and log
  python3 - "$OUTROOT" <<'PY'
import json, os, sys
root = sys.argv[1]
print("| run | WiFi SLAM rmse / mean (m) | fused WiFi+LTE rmse / mean (m) | fused no worse |")
print("|---|---:|---:|---|")
for run in ("small", "building", "building-heldout", "building-split", "building-heldout-split",
            "building-paper", "carmen-intel", "carmen-aces", "fused-building-seed3",
            "fused-building-seed5", "fused-small-seed3"):
    f = f"{root}/{run}/eval/metrics.json"
    if not os.path.exists(f):
        continue
    m = json.load(open(f))["trajectories"]
    if "fused" not in m:
        continue
    w, x = m["wifi"]["ate_m"], m["fused"]["ate_m"]
    ok = "yes" if x["rmse"] <= w["rmse"] and x["mean"] <= w["mean"] else "no"
    print(f"| {run} | {w['rmse']:.2f} / {w['mean']:.2f} | {x['rmse']:.2f} / {x['mean']:.2f} | {ok} |")
PY
}
multi_session() {  # sessions of the ILC floor, the robot's runs alone and merged, the split
  python3 - "$OUTROOT" <<'PY'
import json, os, sys
root = sys.argv[1]
def metrics(run):
    p = f"{root}/{run}/eval/metrics.json"
    return json.load(open(p))["trajectories"] if os.path.exists(p) else None
m = metrics("ilc20")
if m and "sessions" in m["wifi"]:
    w, o = m["wifi"]["sessions"], m["odometry"]["sessions"]
    print(f"- ILC 2.0 site 1 F1 (configs/ilc20.yaml): sessions (traces) within {w['within_m']:g} m "
          f"of the truth (mean position error after the campaign's SE2 alignment): WiFi SLAM "
          f"{w['num_within']} of {w['num_scored']}, PDR {o['num_within']} of {o['num_scored']}.")
for one, parts, what in (
        ("building", "building-split", "Building world split into 4 sessions with unknown start "
         "poses (configs/split.yaml; session 0 keeps the true start)"),
        ("building-heldout", "building-heldout-split", "Held-out world split the same way "
         "(configs/heldout-split.yaml; it judges the placement defaults chosen on the building "
         "split)")):
    single, split = metrics(one), metrics(parts)
    if not (single and split):
        continue
    print(f"- {what}, ATE rmse against the single-session run:")
    print()
    print("  | trajectory | single session | split into sessions | ratio |")
    print("  |---|---:|---:|---:|")
    for n in ("odometry", "wifi", "lte", "fused", "lidar"):
        if n in single and n in split:
            a, b = single[n]["ate_m"]["rmse"], split[n]["ate_m"]["rmse"]
            print(f"  | {n} | {a:.2f} m | {b:.2f} m | {b / a:.2f} |")
    if "sessions" in split["wifi"]:
        s = split["wifi"]["sessions"]
        print()
        print(f"  WiFi SLAM sessions within {s['within_m']:g} m: {s['num_within']} of {s['num_scored']}.")
merged = metrics("b14-merged")
alone = {r: metrics(f"b14test{r}") for r in (1, 2, 3)}
if merged and all(alone.values()):
    print()
    print("- The robot's WiFi runs (../shared/datasets/robot-wifi-miyagusuku, configs/robot-wifi.yaml, "
          "`LIDAR=0 TECHS=wifi`, SE2 alignment), ATE rmse against each run's reference: alone, and "
          "merged as the sessions of one campaign (`CAMPAIGNS=...`; one alignment for all):")
    print()
    print("  | run | wheel odometry alone | WiFi SLAM alone | wheel odometry merged | WiFi SLAM merged |")
    print("  |---|---:|---:|---:|---:|")
    sess = {k: {s["name"]: s for s in merged[k]["sessions"]["list"]} for k in ("odometry", "wifi")}
    for r in (1, 2, 3):
        a = alone[r]
        name = next((n for n in sess["wifi"] if n.endswith(f"b14test{r}")), None)
        if name is None:
            continue
        f = lambda k: sess[k][name]["ate_m"]["rmse"]
        print(f"  | b14test{r} | {a['odometry']['ate_m']['rmse']:.2f} m | {a['wifi']['ate_m']['rmse']:.2f} m "
              f"| {f('odometry'):.2f} m | {f('wifi'):.2f} m |")
PY
}
run_cost() {  # run_cost -> the table of the building run's cost against its recording duration
  python3 - "$OUTROOT/cost-building" <<'PY'
import collections, json, sys
out = sys.argv[1]
cost = json.load(open(out + ".json"))
duration = json.load(open(out + "/parsed/campaign.json"))["duration_s"]
stages = collections.Counter()
for line in open(out + "/timings.tsv"):
    tool, seconds = line.split("\t")[:2]
    stages[tool] += float(seconds)
share = lambda s: 100 * s / duration
print(f"`make pipeline WORLD=data/worlds/building.yaml` from scratch ({duration:,.0f} s recorded): "
      f"**{cost['wall_s']:.1f} s wall = {share(cost['wall_s']):.2f} %** of the recording, "
      f"{cost['cpu_s']:.1f} s CPU = {share(cost['cpu_s']):.2f} % (target: 1.5 %). Load average "
      f"{' '.join(f'{x:.1f}' for x in cost['load_average'])} at the end.")
print()
print("| stage | runs | wall (s) | share of the run's wall |")
print("|---|---:|---:|---:|")
runs = collections.Counter(line.split("\t")[0] for line in open(out + "/timings.tsv"))
for tool, seconds in stages.most_common():
    print(f"| {tool} | {runs[tool]} | {seconds:.1f} | {100 * seconds / cost['wall_s']:.0f} % |")
PY
}
fixed_cost() {  # fixed_cost -> the cost of a run that does not depend on the data (small world)
  python3 - "$BUILD" "$OUTROOT/small" <<'PY'
import os, resource, statistics, subprocess, sys, time
build, out = sys.argv[1:]
env = dict(os.environ, MAKEFLAGS="", MAKELEVEL="", MFLAGS="")
def cost(cmd):  # -> (wall s, CPU s of the process and its children), medians of 5 runs
    walls, cpus = [], []
    for _ in range(5):
        r0, t = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, env=env)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        walls.append(time.perf_counter() - t)
        cpus.append(r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)
    return statistics.median(walls), statistics.median(cpus)
up_to_date = cost(["make", "--no-print-directory", "-s", "pipeline", f"BUILD={build}",
                   "WORLD=data/worlds/small.yaml", "CONFIG=configs/default.yaml", f"OUT={out}"])
# Stage runs in one pipeline run (2 technologies; rs-config only when CONFIG changed).
runs = {"config": 1, "simulate": 1, "parse": 1, "train": 2, "radio-loops": 2, "optimize": 4,
        "radio-map": 2, "lidar-odometry": 1, "lidar-loops": 2, "rasterize": 1, "evaluate": 1}
print("| stage | runs per pipeline | shared libraries | start-up wall / CPU (`--help`, median of 5) |")
print("|---|---|---|---|")
total = list(up_to_date)
for stage, n in runs.items():
    exe = f"{build}/bin/rs-{stage}"
    libs = len(subprocess.run(["ldd", exe], capture_output=True, text=True).stdout.splitlines())
    w, c = cost([exe, "--help"])
    total[0] += n * w
    total[1] += n * c
    print(f"| rs-{stage} | {n} | {libs} | {1000 * w:.0f} ms / {1000 * c:.0f} ms |")
print()
print(f"`make pipeline` on the up-to-date small-world OUT: {1000 * up_to_date[0]:.0f} ms wall, "
      f"{1000 * up_to_date[1]:.0f} ms CPU (median of 5). Fixed cost of a full run (that, plus "
      f"every stage start-up): {total[0]:.2f} s wall, {total[1]:.2f} s CPU.")
PY
}

{
  echo "# radioslam results"
  echo
  echo "Generated by \`make results\` (scripts/make-results.sh) on $(nproc) cores; every"
  echo "number below comes from the files of that run (out/results/)."
  echo "Errors are ATE against ground truth (nearest timestamp, no alignment: the simulated"
  echo "odometry starts at the true pose)."
  echo
  echo "## Summary"
  echo
  summary
  echo
  echo "WiFi and LTE in one graph (rs-optimize --section optimize_fused, issue 9): a second"
  echo "stage from the WiFi SLAM trajectory and its closure decisions, the LTE closures as"
  echo "within bounds (at most the 0.9 quantile of d|s apart) decided once by TLS at 1 sigma at"
  echo "the WiFi estimate. Chosen on building and carmen-intel; the other runs judge it."
  echo "An LTE closure joins only places no kept WiFi closure already ties (both ends within"
  echo "3 m of path of a WiFi closure's ends; optimize_fused.tied_sources, tie_window_m): chosen"
  echo "on building, building-heldout and building-split; the other runs, and the fused-* runs"
  echo "(other simulation seeds, no LiDAR), judge it."
  echo
  fused_table
  echo
  echo "Timing (benchmarks below): one Eq. 2 similarity of 44-transmitter fingerprints and one"
  echo "600-point scan match, against the paper's 0.029 ms and 13.04 ms."
  echo
  echo "The paper's Radio SLAM settings (offset features, similarity > 0.7, no thinning) admit"
  echo "tens of thousands of closures between places 20+ m apart on the simulated building,"
  echo "(configs/paper.yaml merges those of one 10 m x 10 m place pair into one closure with"
  echo "their combined information, radio_loops.merge, so that the solve takes seconds)."
  echo "Most of those below similarity 0.9 are false and consistent with each other; GNC-TLS"
  echo "admitting the closures in similarity bands, most similar first (optimize.gnc."
  echo "admission_step), keeps WiFi SLAM below odometry, but the defaults (linear features,"
  echo "> 0.9, thinned) stay more accurate: they are the result of that comparison. LTE cells are few and distant, so LTE"
  echo "SLAM gains less than WiFi, as in the paper. Radio+LiDAR SLAM is accurate with either"
  echo "radio setting because its second LiDAR loop search is seeded by the first"
  echo "Radio+LiDAR trajectory. Its ICP chain carries skip edges (keyframe n against n - 2,"
  echo "4, 8, 16), which bound the heading drift between loop closures."
  for name in small building building-paper building-heldout; do
    echo
    case $name in
      small) echo "## Sample world \`small\` (defaults)";;
      building) echo "## Building-scale world \`building\` (defaults)";;
      building-paper) echo "## Building-scale world with the paper's settings (configs/paper.yaml)";;
      building-heldout)
        echo "## Held-out world \`building-heldout\` (defaults, simulate.seed 7)"
        echo
        echo "Every default was chosen on the small and building worlds at seed 1. This world"
        echo "(data/worlds/building-heldout.yaml: the building route driven backwards, other"
        echo "odometry errors, more WiFi shadowing, a quarter of the access points removed) and"
        echo "seed (configs/heldout.yaml) were used for none of them.";;
    esac
    echo
    cat "$OUTROOT/$name/eval/table.md"
    echo
    echo "- Occupancy map (Radio+LiDAR SLAM poses): occupied cells within 0.10 m of a true wall /"
    echo "  share of true wall length observed: $(map_quality "$OUTROOT/$name")."
    echo "- Loop closures: $(loop_stats "$OUTROOT/$name")."
    echo "- Accepted radio closures against the truth: $(closure_truth "$OUTROOT/$name")."
    echo "- ICP chain: $(icp_stats "$OUTROOT/$name")."
    if [ "$name" = building ]; then
      echo
      echo "Maps from the odometry, WiFi SLAM and Radio+LiDAR SLAM poses (rs-rasterize --compare):"
      echo
      echo "![building maps](img/building-map-compare.png)"
    fi
  done
  if [ -f "$OUTROOT/ilc20/eval/table.md" ]; then
    echo
    echo "## Real smartphone traces: ILC 2.0 site 1 floor F1 (configs/ilc20.yaml)"
    echo
    echo "106 traces concatenated in time (PDR chained from trace to trace), real WiFi,"
    echo "waypoints as ground truth; errors after an SE2 alignment (PDR has no absolute frame)."
    echo "Each trace after the first starts an odometry segment: the step between two traces"
    echo "was not walked, so the pose graph links them by a weak odometry-gap edge"
    echo "(optimize.graph.segment_gap_sigma_*) and training takes no pair across them."
    echo
    cat "$OUTROOT/ilc20/eval/table.md"
    echo
    echo "Self-trained model (labels: PDR distances of pairs less than"
    echo "train.max_path_separation_m apart) against the same model trained on true distances"
    echo "(labels from the waypoints), per similarity bin: mean ± std of the distance, pairs."
    echo
    python3 - "$OUTROOT/ilc20/radio" <<'PY'
import json, sys
d = sys.argv[1]
a = json.load(open(f"{d}/model_wifi.json"))["bins"]
b = json.load(open(f"{d}/model_wifi_true.json"))["bins"]
print("| similarity | self-trained (PDR) | true distances |")
print("|---|---|---|")
for x, y in zip(a, b):
    if x["count"] < 20 and y["count"] < 20:
        continue
    f = lambda z: (f"{z['mean_d_m']:.1f} ± {z['var_d_m2'] ** 0.5:.1f} m ({z['count']})"
                   if z["count"] else "–")
    print(f"| {x['s_lo']:.2f}–{x['s_hi']:.2f} | {f(x)} | {f(y)} |")
PY
    echo
    echo "Session placement instead of the gap edges (scripts/ilc-placement.sh: session_link"
    echo "none, closures recomputed per likelihood and radio_loops.min_similarity): the largest"
    echo "placement component alone, SE2-aligned on its own poses, after placement (the joint"
    echo "solve's initial estimate) and after the joint solve; traces within 10 m by mean error."
    echo "The other traces have no radio tie to it."
    echo
    cat "$OUTROOT/ilc20-placement.md"
  fi
  echo
  echo "## Multi-session campaigns"
  echo
  multi_session
  for log in intel aces; do
    [ -f "$OUTROOT/carmen-$log/eval/table.md" ] || continue
    echo
    echo "## Real LiDAR log: CARMEN $log (corrected), with synthesized odometry and radio"
    echo
    echo "\`make run LOG=$CARMEN/$log-corrected.log.gz LOG_CONFIG=configs/carmen.yaml"
    echo "RADIO_WORLD=data/worlds/carmen-$log-radio.yaml\`: real scans and corrected poses (ground"
    echo "truth); wheel odometry drift and WiFi/LTE of data/worlds/carmen-$log-radio.yaml simulated"
    echo "along the ground truth by rs-synthesize. The corrected log has one pose per scan; it is"
    echo "resampled to 10 Hz by interpolation (synthesize.ground_truth_rate_hz, real poses kept),"
    echo "and the synthesized sensors are generated along, and scored against, that truth."
    echo "Where LTE SLAM ends worse than odometry, the cause is in the closures line below: few,"
    echo "distant cells make fingerprints repeat across the floor, and many accepted LTE closures"
    echo "join places more than 15 m apart."
    echo
    cat "$OUTROOT/carmen-$log/eval/table.md"
    echo
    echo "- Accepted radio closures against the truth: $(closure_truth "$OUTROOT/carmen-$log")."
    echo "- ICP chain: $(icp_stats "$OUTROOT/carmen-$log")."
    if [ -f "$OUTROOT/carmen-$log-lidar-only/eval/metrics.json" ]; then
      echo "- LiDAR-only baseline (\`RADIO=0\`: the same scans and odometry, radio ignored; LiDAR"
      echo "  loops seeded by the ICP chain with a window growing along the route, and the global"
      echo "  branch-and-bound search over submaps, lidar_loops.global_stride_without_radio): ATE rmse"
      echo "  $(lidar_rmse "$OUTROOT/carmen-$log-lidar-only"), beside Radio+LiDAR"
      echo "  $(lidar_rmse "$OUTROOT/carmen-$log")."
    fi
    echo
    echo "Final map: occupancy grid at the Radio+LiDAR SLAM poses (0.05 m cells; black occupied,"
    echo "white free, grey unknown)."
    echo
    echo "![CARMEN $log map, Radio+LiDAR SLAM](img/carmen-$log-map.png)"
  done
  if [ ${#ROS2_RUNS[@]} -gt 0 ]; then
    echo
    echo "## The Intel campaign from ROS 2 bags"
    echo
    echo "The CARMEN run above, with rs-parse reading a ROS 2 bag (written by"
    echo "tests/ros/campaign_to_rosbag2 from the same parse) instead of the log. ATE rmse (m):"
    echo
    echo "| input | odometry | wifi | lte | lidar |"
    echo "|---|---:|---:|---:|---:|"
    for run in "carmen-intel:CARMEN log" "ros2-intel-sqlite3:ROS 2 .db3" "ros2-intel-mcap:ROS 2 .mcap (zstd)"; do
      python3 - "$OUTROOT/${run%%:*}/eval/metrics.json" "${run#*:}" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))["trajectories"]
cells = " | ".join(f"{t[n]['ate_m']['rmse']:.3f}" if n in t else "–"
                   for n in ("odometry", "wifi", "lte", "lidar"))
print(f"| {sys.argv[2]} | {cells} |")
PY
    done
    echo
    echo "LaserScan stores its angles and range limits as float32; rs-parse gives the scans of every"
    echo "recorded log that float32 geometry (pipeline/io/parse.h, CanonicalizeScanGeometry), so the"
    echo "bags and the log give the same doubles, and odometry, truth and ranges are the same too."
  fi
  echo
  echo "## Radio closure likelihood: the paper's Gaussian against \"within\""
  echo
  echo "WiFi SLAM (LIDAR=0 TECHS=wifi) with radio_loops.likelihood gaussian (the paper's Eq. 5:"
  echo "z = mu(d|s), sigma = sd(d|s)) and within (at most z = the radio_loops.within_quantile"
  echo "quantile of d|s apart, no cost inside, quadratic beyond with the same sigma); everything"
  echo "else at its defaults (ILC: configs/ilc20.yaml; robot runs: evaluate.align se2). ATE rmse"
  echo "(m); ILC and the robot runs after an SE2 alignment. \"ILC oracle\" anchors each trace at"
  echo "its true first waypoint (parse.ilc20.anchor: first_waypoint), a diagnosis of the radio"
  echo "constraints on a well-placed campaign, never a real run."
  echo
  python3 - "$OUTROOT" <<'PY'
import json, os, sys
root = sys.argv[1]
rows = [("building", "building world"), ("small", "small world"), ("ilc20", "ILC site 1 F1"),
        ("ilc20-oracle", "ILC oracle anchor"), ("b14test1", "robot b14test1"),
        ("b14test2", "robot b14test2"), ("b14test3", "robot b14test3")]
print("| data | odometry | WiFi SLAM, gaussian | WiFi SLAM, within |")
print("|---|---:|---:|---:|")
for key, label in rows:
    cells = {}
    for l in ("gaussian", "within"):
        f = f"{root}/lik-{key}-{l}/eval/metrics.json"
        if os.path.exists(f):
            cells[l] = json.load(open(f))["trajectories"]
    if len(cells) < 2:
        continue
    rmse = lambda t, n: f"{t[n]['ate_m']['rmse']:.2f}"
    print(f"| {label} | {rmse(cells['gaussian'], 'odometry')} | {rmse(cells['gaussian'], 'wifi')} "
          f"| {rmse(cells['within'], 'wifi')} |")
f = f"{root}/lik-ilc20-oracle-truncated-within/eval/metrics.json"
if os.path.exists(f):
    t = json.load(open(f))["trajectories"]
    print(f"\nILC oracle anchor, within, closures truncated at the anchored estimate (GNC-TLS at "
          f"1 sigma, gnc.start initial): WiFi SLAM {t['wifi']['ate_m']['rmse']:.2f} m, odometry "
          f"{t['odometry']['ate_m']['rmse']:.2f} m.")
PY
  if [ -s "$OUTROOT/ilc20-oracle-closures.md" ]; then
    echo
    echo "What the ILC oracle run's closures (within) are worth, against the truth (a diagnosis:"
    echo "scripts/ilc-oracle-closures.py; ground truth builds the closure sets, rs-optimize never"
    echo "sees it). True distance d of each closure's two poses per similarity bin, then the same"
    echo "pairs re-solved with the run's config, with no robust loss, and decided once at the start:"
    echo
    cat "$OUTROOT/ilc20-oracle-closures.md"
  fi
  echo
  echo "## Fixed cost per run"
  echo
  echo "What a run costs whatever the data: make reading the Makefile (input identities, stage"
  echo "stamps) and the start-up of every stage process; one rs-config call extracts every config"
  echo "section, and only when CONFIG changed. Measured on the machine above, under its load."
  echo
  fixed_cost
  echo
  echo "## Run cost against the recording (building world)"
  echo
  echo "One run from scratch after every other run of make results (simulate to evaluate, WiFi,"
  echo "LTE and LiDAR), wall and CPU of make and every stage; per stage the wall time each"
  echo "stage reports (\$OUT/timings.tsv). Measured on the machine above, under its load."
  echo
  run_cost
  echo
  echo "## False radio closures: least squares, fixed kernel, GNC-TLS"
  echo
  echo "scripts/robustness.sh on the two sample runs above: rs-inject-outliers adds false WiFi"
  echo "closures (share of the output; endpoints more than 10 m apart in truth, measurement"
  echo "copied from a real closure of similarity 0.9-0.99, labelled), then rs-optimize with"
  echo "plain least squares, a Cauchy kernel at 2 sigma (the former default) and the defaults"
  echo "(GNC-TLS at 3 sigma, Yang et al. 2020). WiFi SLAM ATE mean (m) for seeds 1 / 2 / 3;"
  echo "\"GNC vs clean\": worst relative change over the seeds against the 0 % run; precision /"
  echo "recall of GNC's rejections (weight < 0.5) against the labels and against the truth"
  echo "(endpoints more than 10 m apart). Last columns: the same after the front-end sequence"
  echo "consistency test of the loaded closures (optimize.gnc.consistency, min_support 3, off"
  echo "by default; closures with fewer supporters are left out, those whose run the path's"
  echo "start or end cuts short are decided once at the estimate of the others)."
  echo
  cat "$OUTROOT/robustness.md"
  echo
  echo "## Benchmarks"
  echo
  echo '```'
  for b in "$BUILD"/bin/*_benchmark; do
    "$b" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>/dev/null |
      grep -E "^(BM_|Benchmark|-)" || true
  done
  echo '```'
} >"$DOC.tmp"
mv "$DOC.tmp" "$DOC"
echo "wrote $DOC"
