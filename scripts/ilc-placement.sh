#!/usr/bin/env bash
# Session placement study on a multi-session run (issue 10): for each radio closure likelihood
# and closure similarity threshold, the closures are recomputed (rs-radio-loops) and the
# sessions placed with session_link none (rs-optimize); the largest placement component is
# scored alone (scripts/placement_component.py, SE2 alignment on its own poses) before the
# joint solve (the placement: rs-optimize's initial estimates) and after it.
# Usage: scripts/ilc-placement.sh BUILD_DIR RUN_DIR   (RUN_DIR: an OUT of `make pipeline` with
# ground truth, e.g. the ILC floor with configs/ilc20.yaml). Prints a markdown table.
# SIMILARITIES= and LIKELIHOODS= narrow it.
set -euo pipefail
BIN=$1/bin
run=$2
SIMILARITIES=${SIMILARITIES:-"0.85 0.8"}
LIKELIHOODS=${LIKELIHOODS:-"gaussian within"}
here=$(dirname "$0")
w=$run/placement
mkdir -p "$w"
sed 's/session_link: gap/session_link: none/' "$run/config/optimize.yaml" >"$w/optimize.yaml"
grep -q 'session_link: none' "$w/optimize.yaml" ||
  sed -i '/^optimize:/a\  graph:\n    session_link: none' "$w/optimize.yaml"
echo "| likelihood | min similarity | placed sessions | placement rmse (m) | within 10 m | joint rmse (m) | within 10 m |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for l in $LIKELIHOODS; do
  for s in $SIMILARITIES; do
    d=$w/$l-$s
    mkdir -p "$d"
    sed "/min_similarity:/d; /^radio_loops:/a\\  min_similarity: $s\n  likelihood: $l" \
      "$run/config/radio_loops.yaml" >"$d/radio_loops.yaml"
    "$BIN/rs-radio-loops" --fingerprints "$run/parsed/fingerprints.json" \
      --odometry "$run/parsed/odometry.json" --model "$run/radio/model_wifi.json" \
      --technology wifi --config "$d/radio_loops.yaml" --out "$d/loops.json" >"$d/log" 2>&1
    "$BIN/rs-optimize" --odometry "$run/parsed/odometry.json" --constraints "$d/loops.json" \
      --config "$w/optimize.yaml" --out "$d/traj.json" --out-g2o "$d/graph.g2o" \
      --out-g2o-optimized "$d/optimized.g2o" >>"$d/log" 2>&1
    gt=$run/parsed/ground_truth.json
    score=(python3 "$here/placement_component.py" "$d/traj.json" "$d/log" "$gt" "$d/optimized.g2o")
    read -r n p pw < <("${score[@]}" "$d/graph.g2o")
    read -r _ j jw < <("${score[@]}")
    echo "| $l | $s | $n | $p | $pw | $j | $jw |"
  done
done
