#!/usr/bin/env bash
# make scale: WiFi Radio SLAM on revisited space at growing size. For each N in REPEATS the
# building world's route is driven N times (scripts/repeat-route.py; one pass gives about 1,000
# fingerprints), simulated without LiDAR and LTE (configs/scale.yaml), parsed, and run through
# rs-train, rs-radio-loops and rs-optimize. Every stage runs under GNU time (wall, user time,
# peak RSS) and `timeout SCALE_TIMEOUT`; the table goes to OUT_MD.
#   scripts/scale.sh BIN_DIR WORK_DIR OUT_MD "REPEATS" SCALE_TIMEOUT
set -euo pipefail
BIN=${1:-build/bin}
WORK=${2:-out/scale}
OUT_MD=${3:-docs/scale.md}
REPEATS=${4:-1 4 16}
LIMIT_S=${5:-600}
if [ ! -x /usr/bin/time ]; then
  echo "scale.sh: /usr/bin/time (GNU time) is missing: apt-get install time" >&2
  exit 2
fi
mkdir -p "$WORK"
C=$WORK/config
"$BIN"/rs-config --in configs/scale.yaml --out-dir "$C" >/dev/null
ROWS=$WORK/rows.tsv
: >"$ROWS"

# run N STAGE ARGS...: one stage under time and timeout; appends a row, returns its status.
run() {
  local n=$1 stage=$2
  shift 2
  local t=$WORK/${n}x/$stage.time status=ok rc=0
  echo "== ${n}x $stage" >&2
  /usr/bin/time -v -o "$t" timeout "$LIMIT_S" "$BIN/$stage" "$@" >"$WORK/${n}x/$stage.log" 2>&1 ||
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

for n in $REPEATS; do
  D=$WORK/${n}x
  rm -rf "$D"
  mkdir -p "$D"
  python3 scripts/repeat-route.py data/worlds/building.yaml "$n" "$D/world.yaml"
  run "$n" rs-simulate --world "$D/world.yaml" --config "$C/simulate.yaml" --out "$D/campaign" ||
    continue
  run "$n" rs-parse --campaign "$D/campaign" --config "$C/parse.yaml" --out "$D/parsed" || continue
  P=$D/parsed
  run "$n" rs-train --fingerprints "$P/fingerprints.json" --odometry "$P/odometry.json" \
    --technology wifi --config "$C/train.yaml" --out "$D/model_wifi.json" || continue
  run "$n" rs-radio-loops --fingerprints "$P/fingerprints.json" --odometry "$P/odometry.json" \
    --model "$D/model_wifi.json" --technology wifi --config "$C/radio_loops.yaml" \
    --out "$D/loops_wifi.json" || continue
  run "$n" rs-optimize --odometry "$P/odometry.json" --constraints "$D/loops_wifi.json" \
    --config "$C/optimize.yaml" --out "$D/traj_wifi.json" || true
done

python3 - "$WORK" "$OUT_MD" "$REPEATS" "$LIMIT_S" <<'PY'
import json, os, platform, subprocess, sys, datetime
work, out, repeats, limit = sys.argv[1:5]
rows = [l.rstrip("\n").split("\t") for l in open(os.path.join(work, "rows.tsv"))]
def stats(n):
    p = os.path.join(work, f"{n}x", "loops_wifi.json")
    return json.load(open(p))["stats"] if os.path.exists(p) else None
def secs(s):
    parts = [float(x) for x in s.split(":")]
    return sum(v * 60 ** (len(parts) - 1 - k) for k, v in enumerate(parts))
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
lines = ["# Scale", "",
         "Written by `make scale` (scripts/scale.sh); do not edit by hand.", "",
         f"Machine: {platform.node()}, {os.cpu_count()} CPUs ({cpu}), load average "
         f"{' '.join(f'{x:.1f}' for x in os.getloadavg())} at the end (the machine may be shared: "
         f"wall times include waiting for a core; user time does not). Date: "
         f"{datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')}.", "",
         f"Commands: `make scale SCALE_REPEATS=\"{repeats}\" SCALE_TIMEOUT={limit}`. Data: the "
         "building world (data/worlds/building.yaml) with its route driven N times "
         "(scripts/repeat-route.py), simulated with WiFi only (configs/scale.yaml); every stage with "
         "its defaults. A stage stopped by the timeout gets no later stages.", "",
         "| route repeats | fingerprints | places / anchors | pairs examined | closures | stage | "
         "wall (s) | user (s) | peak RSS (MB) | status |",
         "|---:|---:|---|---:|---:|---|---:|---:|---:|---|"]
for n, stage, wall, user, rss, status in rows:
    s = stats(n)
    fp = f"{s['num_fingerprints']:,}" if s else "-"
    pl = f"{s['num_places']} / {s['num_anchors']:,}" if s else "-"
    ex = f"{s['candidates_examined']:,}" if s else "-"
    ac = f"{s['accepted']:,}" if s else "-"
    lines.append(f"| {n} | {fp} | {pl} | {ex} | {ac} | {stage} | {secs(wall):.1f} | "
                 f"{float(user):.1f} | {int(rss) / 1024:.0f} | {status} |")
open(out, "w").write("\n".join(lines) + "\n")
print("wrote", out)
PY
