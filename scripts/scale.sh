#!/usr/bin/env bash
# make scale: WiFi Radio SLAM at growing size, on revisited space and on a large site. For each
# N in REPEATS the building world's route is driven N times (scripts/repeat-route.py; one pass
# gives about 1,000 fingerprints, so 10 and 100 give 10^4 and 10^5); for each N in SITES, N
# copies of the building stand side by side and the route drives through all of them
# (scripts/tile-world.py). Each world is simulated without LiDAR and LTE (configs/scale.yaml),
# parsed, and run through rs-train, rs-radio-loops and rs-optimize (which read the binary
# odometry.bin). Every stage runs under GNU time (wall, user time, peak RSS) and
# `timeout SCALE_TIMEOUT`; the table and the growth exponents go to OUT_MD.
#   scripts/scale.sh BIN_DIR WORK_DIR OUT_MD "REPEATS" SCALE_TIMEOUT "SITES"
set -euo pipefail
BIN=${1:-build/bin}
WORK=${2:-out/scale}
OUT_MD=${3:-docs/scale.md}
REPEATS=${4:-1 10 100}
LIMIT_S=${5:-600}
SITES=${6-16}  # "" = no site
if [ ! -x /usr/bin/time ]; then
  echo "scale.sh: /usr/bin/time (GNU time) is missing: apt-get install time" >&2
  exit 2
fi
mkdir -p "$WORK"
C=$WORK/config
"$BIN"/rs-config --in configs/scale.yaml --out-dir "$C" >/dev/null
ROWS=$WORK/rows.tsv
: >"$ROWS"

# run CASE STAGE ARGS...: one stage under time and timeout; appends a row, returns its status.
run() {
  local n=$1 stage=$2
  shift 2
  local t=$WORK/$n/$stage.time status=ok rc=0
  echo "== $n $stage" >&2
  /usr/bin/time -v -o "$t" timeout "$LIMIT_S" "$BIN/$stage" "$@" >"$WORK/$n/$stage.log" 2>&1 ||
    rc=$?
  [ $rc -eq 124 ] && status="timeout (${LIMIT_S} s)"
  [ $rc -ne 0 ] && [ $rc -ne 124 ] && status="failed ($rc)"
  local wall user rss
  wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$t")
  user=$(awk -F': ' '/User time/ {print $2}' "$t")
  rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$t")
  printf '%s\t%s\t%s\t%s\t%s\t%s\n' "$n" "$stage" "$wall" "$user" "$rss" "$status" >>"$ROWS"
  return $rc
}

# chain CASE: simulate, parse, train, radio-loops, optimize on $WORK/CASE/world.yaml.
chain() {
  local n=$1 D=$WORK/$1 P=$WORK/$1/parsed
  run "$n" rs-simulate --world "$D/world.yaml" --config "$C/simulate.yaml" --out "$D/campaign" ||
    return 0
  run "$n" rs-parse --campaign "$D/campaign" --config "$C/parse.yaml" --out "$P" || return 0
  run "$n" rs-train --fingerprints "$P/fingerprints.json" --odometry "$P/odometry.bin" \
    --technology wifi --config "$C/train.yaml" --out "$D/model_wifi.json" || return 0
  run "$n" rs-radio-loops --fingerprints "$P/fingerprints.json" --odometry "$P/odometry.bin" \
    --model "$D/model_wifi.json" --technology wifi --config "$C/radio_loops.yaml" \
    --out "$D/loops_wifi.json" || return 0
  run "$n" rs-optimize --odometry "$P/odometry.bin" --constraints "$D/loops_wifi.json" \
    --config "$C/optimize.yaml" --out "$D/traj_wifi.json" || true
}

for n in $REPEATS; do
  rm -rf "$WORK/${n}x"
  mkdir -p "$WORK/${n}x"
  python3 scripts/repeat-route.py data/worlds/building.yaml "$n" "$WORK/${n}x/world.yaml"
  chain "${n}x"
done
for n in $SITES; do
  rm -rf "$WORK/${n}wide"
  mkdir -p "$WORK/${n}wide"
  python3 scripts/tile-world.py data/worlds/building.yaml "$n" 4 "$WORK/${n}wide/world.yaml"
  chain "${n}wide"
done

python3 - "$WORK" "$OUT_MD" "$REPEATS" "$LIMIT_S" "$SITES" <<'PY'
import json, math, os, platform, sys, datetime
work, out, repeats, limit, sites = sys.argv[1:6]
rows = [l.rstrip("\n").split("\t") for l in open(os.path.join(work, "rows.tsv"))]
def stats(case):
    p = os.path.join(work, case, "loops_wifi.json")
    return json.load(open(p))["stats"] if os.path.exists(p) else None
def secs(s):
    parts = [float(x) for x in s.split(":")]
    return sum(v * 60 ** (len(parts) - 1 - k) for k, v in enumerate(parts))
def label(case):
    return (f"route x{case[:-1]}" if case.endswith("x") else
            f"{case[:-4]} buildings side by side")
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
lines = ["# Scale", "",
         "Written by `make scale` (scripts/scale.sh); do not edit by hand.", "",
         f"Machine: {platform.node()}, {os.cpu_count()} CPUs ({cpu}), load average "
         f"{' '.join(f'{x:.1f}' for x in os.getloadavg())} at the end (the machine may be shared: "
         f"wall times include waiting for a core; user time does not). Date: "
         f"{datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')}.", "",
         f"Commands: `make scale SCALE_REPEATS=\"{repeats}\" SCALE_SITES=\"{sites}\" "
         f"SCALE_TIMEOUT={limit}`. Data: the building world (data/worlds/building.yaml) with its "
         "route driven N times (revisited space, scripts/repeat-route.py), and N copies of the "
         "building side by side 4 m apart with the route driven through each in turn (a large "
         "site, scripts/tile-world.py); simulated with WiFi only on 2 threads (configs/scale.yaml); "
         "every other stage with its defaults, reading the binary odometry (odometry.bin). "
         "A stage stopped by the timeout gets no later stages.", "",
         "| world | fingerprints | places / anchors | pairs examined | closures | stage | "
         "wall (s) | user (s) | peak RSS (MB) | status |",
         "|---|---:|---|---:|---:|---|---:|---:|---:|---|"]
for case, stage, wall, user, rss, status in rows:
    s = stats(case)
    fp = f"{s['num_fingerprints']:,}" if s else "-"
    pl = f"{s['num_places']} / {s['num_anchors']:,}" if s else "-"
    ex = f"{s['candidates_examined']:,}" if s else "-"
    ac = f"{s['accepted']:,}" if s else "-"
    lines.append(f"| {label(case)} | {fp} | {pl} | {ex} | {ac} | {stage} | {secs(wall):.1f} | "
                 f"{float(user):.1f} | {int(rss) / 1024:.0f} | {status} |")
# Growth: user time and peak RSS against fingerprints between consecutive revisit sizes,
# as the exponent k of t ~ n^k (1 = linear; N log N is slightly above 1).
by = {}
for case, stage, wall, user, rss, status in rows:
    s = stats(case)
    if case.endswith("x") and s and status == "ok":
        by.setdefault(stage, []).append((s["num_fingerprints"], float(user), int(rss) / 1024))
growth = []
for stage, pts in by.items():
    pts.sort()
    for (n0, t0, m0), (n1, t1, m1) in zip(pts, pts[1:]):
        if n1 > n0 and t0 > 0.05 and t1 > 0:
            k_t = math.log(t1 / t0) / math.log(n1 / n0)
            k_m = math.log(m1 / m0) / math.log(n1 / n0)
            growth.append(f"| {stage} | {n0:,} -> {n1:,} | {t0:.1f} -> {t1:.1f} | {k_t:.2f} | "
                          f"{m0:.0f} -> {m1:.0f} | {k_m:.2f} | {1024 * m1 / n1:.1f} |")
if growth:
    lines += ["", "## Growth with revisits", "",
              "Exponent k of user time ~ n^k and of peak RSS ~ n^k between consecutive sizes of "
              "the revisited building (stages that finished in both; a user time under 0.05 s is "
              "too coarse to fit). The last column is the peak RSS per fingerprint at the larger "
              "size.", "",
              "| stage | fingerprints | user (s) | k (time) | peak RSS (MB) | k (RSS) | "
              "KB per fingerprint |",
              "|---|---|---|---:|---|---:|---:|"] + growth
open(out, "w").write("\n".join(lines) + "\n")
print("wrote", out)
PY
