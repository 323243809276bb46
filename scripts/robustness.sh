#!/usr/bin/env bash
# False-closure robustness study (issue 9): injects labelled false WiFi closures into a
# finished pipeline run (rs-inject-outliers), re-optimises with plain least squares, the fixed
# Cauchy kernel, the default back-end (GNC-TLS; GNC_CONFIG=file.yaml overrides its
# optimize section) and GNC-TLS after the front-end sequence consistency test of the loaded
# closures (optimize.gnc.consistency, min_support 3; SEQ_CONFIG=file.yaml overrides), and
# prints a markdown table of ATE (mean, m) and the rejection precision / recall of both
# against the labels and against the true distance.
# Usage: scripts/robustness.sh BUILD_DIR RUN_DIR...   (RUN_DIR: an OUT of `make pipeline`)
# 48 optimisations per run (4 rates x 3 seeds x 4 methods): the longest part of
# `make results` on the building world. RATES= and SEEDS= narrow it.
set -euo pipefail
BUILD=$1
shift
BIN=$BUILD/bin
RATES=${RATES:-"0 0.1 0.2 0.5"}
SEEDS=${SEEDS:-"1 2 3"}
declare -A LOSSES=(
  [ls]='["odometry:none", "icp:none", "*:none"]'
  [cauchy]='["odometry:none", "icp:none", "*:cauchy:2"]'
)
METHODS="ls cauchy gnc seq"

for run in "$@"; do
  w=$run/robustness
  mkdir -p "$w"
  for m in ls cauchy; do
    printf 'optimize:\n  robust_losses: %s\n' "${LOSSES[$m]}" >"$w/optimize_$m.yaml"
  done
  if [ -n "${GNC_CONFIG:-}" ]; then cp "$GNC_CONFIG" "$w/optimize_gnc.yaml"; else
    printf 'optimize:\n  max_iterations: 100\n' >"$w/optimize_gnc.yaml"; fi
  if [ -n "${SEQ_CONFIG:-}" ]; then cp "$SEQ_CONFIG" "$w/optimize_seq.yaml"; else
    printf 'optimize:\n  max_iterations: 100\n  gnc:\n    consistency:\n      method: sequence\n      min_support: 3\n' \
      >"$w/optimize_seq.yaml"; fi
  for rate in $RATES; do
    for seed in $SEEDS; do
      tag="r${rate}_s${seed}"
      printf 'inject_outliers:\n  rate: %s\n  seed: %s\n' "$rate" "$seed" >"$w/inject_$tag.yaml"
      "$BIN/rs-inject-outliers" --constraints "$run/radio/loops_wifi.json" \
        --ground-truth "$run/parsed/ground_truth.json" --config "$w/inject_$tag.yaml" \
        --out "$w/loops_$tag.json" 2>>"$w/log.txt"
      for m in $METHODS; do
        "$BIN/rs-optimize" --odometry "$run/parsed/odometry.json" \
          --constraints "$w/loops_$tag.json" --config "$w/optimize_$m.yaml" \
          --out "$w/traj_${tag}_$m.json" --out-closures "$w/closures_${tag}_$m.json" \
          2>>"$w/log.txt"
        "$BIN/rs-evaluate" --ground-truth "$run/parsed/ground_truth.json" \
          --campaign-summary "$run/parsed/campaign.json" \
          --trajectory "odometry=$run/parsed/odometry.json" \
          --trajectory "wifi=$w/traj_${tag}_$m.json" --out-metrics "$w/metrics_${tag}_$m.json" \
          --out-table "$w/table_${tag}_$m.md" --out-plot "$w/overlay_${tag}_$m.png" \
          2>>"$w/log.txt"
      done
      for m in gnc seq; do
        "$BIN/rs-inject-outliers" --constraints "$w/closures_${tag}_$m.json" \
          --ground-truth "$run/parsed/ground_truth.json" --config "$w/inject_$tag.yaml" \
          --score "$w/score_${tag}_$m.json" 2>>"$w/log.txt"
      done
    done
  done
done

python3 - "$RATES" "$SEEDS" "$@" <<'PY'
import json, sys
rates, seeds, runs = sys.argv[1].split(), sys.argv[2].split(), sys.argv[3:]
print("| world | false share | odometry | least squares | Cauchy (2 sigma) | defaults (GNC-TLS) "
      "| GNC vs clean | GNC precision / recall (labels) | GNC precision / recall (truth) "
      "| sequence consistency + GNC-TLS | vs clean | its precision / recall (labels) "
      "| its precision / recall (truth) |")
print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
for run in runs:
    w = f"{run}/robustness"
    def ate(tag, m, name="wifi"):
        return json.load(open(f"{w}/metrics_{tag}_{m}.json"))["trajectories"][name]["ate_m"]["mean"]
    for r in rates:
        tags = [f"r{r}_s{s}" for s in seeds]
        cell = lambda m: " / ".join(f"{ate(t, m):.2f}" for t in tags)
        def scored(m):
            clean = {s: ate(f"r{rates[0]}_s{s}", m) for s in seeds}
            worst = max(ate(f"r{r}_s{s}", m) / clean[s] - 1 for s in seeds)
            sc = [json.load(open(f"{w}/score_{t}_{m}.json")) for t in tags]
            pl = " / ".join(f"{s['precision_labels']:.2f}, {s['recall_labels']:.2f}" for s in sc)
            pt = " / ".join(f"{s['precision_truth']:.2f}, {s['recall_truth']:.2f}" for s in sc)
            return f"{cell(m)} | worst {100 * worst:+.0f} % | {pl} | {pt}"
        print(f"| {run.rstrip('/').split('/')[-1]} | {100 * float(r):.0f} % | {ate(tags[0], 'ls', 'odometry'):.2f} "
              f"| {cell('ls')} | {cell('cauchy')} | {scored('gnc')} | {scored('seq')} |")
PY
