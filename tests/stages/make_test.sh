#!/usr/bin/env bash
# make-level tests of the pipeline on the small world (ctest: stages.make_*):
#   incremental   make -q after a run; an unchanged config copy re-runs nothing; a changed
#                 section re-runs only the stages that read it; an older config re-runs;
#                 a failed stage leaves make out of date; stage exit codes.
#   determinism   the same campaign into two OUT paths gives byte-identical outputs.
#   kill          the pipeline killed (kill -9 of make and its stages) at seeded random
#                 points, then re-run, equals the uninterrupted reference run byte for byte,
#                 with no temporary file left.
#   campaign      a recorded campaign without ground truth parsed into a used OUT: no stale
#                 truth or scores remain, evaluate is not retried, an edit of a campaign
#                 file re-parses.
#   noradio       a recorded campaign with scans and odometry but no WiFi or LTE: `make run`
#                 detects it and runs odometry + LiDAR SLAM, saying so; no Radio SLAM stage.
# Usage: make_test.sh TEST SOURCE_DIR BUILD_DIR. The reference run is the fixture's
# BUILD_DIR/regression/small (ctest's pipeline.small).
set -euo pipefail
test=$1 src=$2 build=$3
ref=$build/regression/small
work=$build/make_test/$test
bin=$build/bin
rm -rf "$work"
mkdir -p "$work"
cd "$src"

fail() {
  echo "FAIL ($test): $*" >&2
  exit 1
}
pipe() { make --no-print-directory BUILD="$build" "$@"; }
# Stage commands a make run executed (one line per stage run).
stages_run() { grep -o "$bin/rs-[a-z-]*" "$1" | sed "s|$bin/||" | sort | tr '\n' ' ' || true; }
# Every output file of two OUT folders is byte-identical (stamps list OUT paths, timings.tsv
# holds wall times: skipped).
same_outputs() {
  diff -r --exclude=.done --exclude=.identity --exclude=timings.tsv "$1" "$2" >"$work/diff.txt" 2>&1 ||
    fail "$1 and $2 differ: $(head -c 600 "$work/diff.txt")"
}
[ -f "$ref/.done/evaluate.d" ] || fail "no reference run in $ref (run ctest's pipeline.small)"

case $test in
incremental)
  pipe -q pipeline OUT="$ref" || fail "make -q after a complete run says out of date"
  out=$work/out
  cp -a "$ref" "$out"  # With its stamps and mtimes: up to date.
  pipe pipeline OUT="$out" >"$work/log0" 2>&1 || fail "run into a copy failed"
  [ -z "$(stages_run "$work/log0")" ] || fail "a copy of a run re-ran: $(stages_run "$work/log0")"
  # A config copy with the same content: one rs-config call, no stage re-runs.
  cp configs/default.yaml "$work/copy.yaml"
  pipe pipeline OUT="$out" CONFIG="$work/copy.yaml" >"$work/log1" 2>&1 || fail "copy run"
  pipe -q pipeline OUT="$out" CONFIG="$work/copy.yaml" || fail "make -q after the copy run"
  [ -z "$(stages_run "$work/log1")" ] || fail "same config re-ran: $(stages_run "$work/log1")"
  touch "$work/copy.yaml"
  pipe -q pipeline OUT="$out" CONFIG="$work/copy.yaml" || fail "touching the config re-runs"
  # One changed section: only its stage re-runs (both technologies, each placed with the
  # Radio SLAM and with the Radio+LiDAR trajectory).
  sed 's/^  num_heatmaps: 4$/  num_heatmaps: 2/' configs/default.yaml >"$work/heatmaps.yaml"
  cmp -s configs/default.yaml "$work/heatmaps.yaml" && fail "sed did not change num_heatmaps"
  pipe pipeline OUT="$out" CONFIG="$work/heatmaps.yaml" >"$work/log2" 2>&1 || fail "edit run"
  [ "$(stages_run "$work/log2")" = "rs-radio-map rs-radio-map rs-radio-map rs-radio-map " ] ||
    fail "radio_map edit ran: $(stages_run "$work/log2")"
  # Each heatmap is a PNG plus its PGM + YAML grid.
  n=$(ls "$out/radio/radio_map_wifi" | grep -c '^heatmap_')
  [ "$n" = 6 ] || fail "$n heatmap files (3 per heatmap) after num_heatmaps 4 -> 2 (old ones left)"
  # Switching to an older file with other content re-runs what reads the changed section.
  sed 's/^  plot_width_px: 1000$/  plot_width_px: 900/' "$work/heatmaps.yaml" >"$work/old.yaml"
  touch -d '2001-01-01' "$work/old.yaml"
  pipe pipeline OUT="$out" CONFIG="$work/old.yaml" >"$work/log3" 2>&1 || fail "older config"
  [ "$(stages_run "$work/log3")" = "rs-evaluate " ] ||
    fail "older config with an evaluate edit ran: $(stages_run "$work/log3")"
  # Back to the defaults: outputs equal the reference again.
  pipe pipeline OUT="$out" >"$work/log4" 2>&1 || fail "back to the defaults"
  same_outputs "$ref" "$out"
  # A stage that fails (corrupt input) exits 2, and make stays out of date.
  echo '{"schema": "garbage"' >"$out/radio/loops_wifi.json"
  set +e
  pipe pipeline OUT="$out" >"$work/log5" 2>&1
  rc=$?
  set -e
  [ $rc -ne 0 ] || fail "pipeline on a corrupt loops_wifi.json succeeded"
  grep -q "rs-optimize: error: .*loops_wifi.json" "$work/log5" ||
    fail "no message naming loops_wifi.json: $(tail -3 "$work/log5")"
  if pipe -q pipeline OUT="$out"; then fail "make -q up to date after a failed stage"; fi
  # Every stage's config section is registered: rs-config wrote one file per registered one.
  for exe in "$bin"/rs-*; do
    s=$("$exe" --help | sed -n "s/.*reads section '\([a-z_]*\)'.*/\1/p")
    [ -z "$s" ] || [ -f "$ref/config/$s.yaml" ] || fail "$(basename "$exe") reads unregistered '$s'"
  done
  [ "$(ls "$ref/config" | wc -l)" -ge 12 ] || fail "fewer than 12 config sections extracted"
  # Stage exit codes: help 0, usage errors 2, bad config 2 (no output written).
  "$bin/rs-optimize" --help >/dev/null || fail "--help exit code"
  set +e
  "$bin/rs-optimize" >/dev/null 2>&1
  [ $? -eq 2 ] || fail "missing flags: exit code not 2"
  "$bin/rs-optimize" --odometry a --odometry b --bogus 1 >/dev/null 2>&1
  [ $? -eq 2 ] || fail "unknown flag: exit code not 2"
  printf 'optimize:\n  no_such_key: 1\n' >"$work/bad.yaml"
  "$bin/rs-optimize" --odometry "$ref/parsed/odometry.json" --config "$work/bad.yaml" \
    --out "$work/x.json" --depfile "$work/x.d" 2>"$work/err"
  rc=$?
  set -e
  [ $rc -eq 2 ] || fail "unknown config key: exit code $rc, not 2"
  grep -q "no_such_key" "$work/err" || fail "unknown key not named: $(cat "$work/err")"
  [ ! -e "$work/x.json" ] && [ ! -e "$work/x.d" ] || fail "failed stage wrote an output"
  ;;
determinism)
  # A relative OUT, unlike the fixture's absolute one.
  out=$(realpath --relative-to="$src" "$work")/out
  pipe pipeline OUT="$out" >"$work/log" 2>&1 || fail "run into $out failed"
  same_outputs "$ref" "$out"
  n=$(find "$out" -name '*.json' -not -path '*/.done/*' | wc -l)
  [ "$n" -ge 16 ] || fail "only $n JSON outputs compared"
  ! grep -rl --include='*.json' "$(realpath "$out")\|$out/" "$out" ||
    fail "OUT path recorded in outputs"
  ;;
kill)
  # Kill points: after the n-th of the 17 stage stamps appears, n seeded at random in the
  # first, middle and last third of the run, plus a seeded delay of up to 0.4 s (mostly in the
  # middle of a stage; n = 0: while make reads the Makefile, identities and rs-config).
  RANDOM=11
  for k in 1 2 3; do
    n=$(((k - 1) * 6 + RANDOM % 5)) delay=$(printf '0.%02d' $((RANDOM % 40)))
    out=$work/killed_$k
    setsid make --no-print-directory BUILD="$build" pipeline OUT="$out" >"$work/log_$k" 2>&1 &
    pid=$!
    while kill -0 "$pid" 2>/dev/null && [ "$(ls "$out/.done" 2>/dev/null | wc -l)" -lt "$n" ]; do
      sleep 0.05
    done
    sleep "$delay"
    kill -9 -- -"$pid" 2>/dev/null || fail "the run ended before kill $k"
    wait "$pid" 2>/dev/null || true
    echo "kill $k after $n stamps + ${delay}s: ran $(stages_run "$work/log_$k")"
    pipe pipeline OUT="$out" >"$work/log_${k}_rerun" 2>&1 || fail "re-run after kill $k failed"
    pipe -q pipeline OUT="$out" || fail "make -q after the re-run of kill $k"
    same_outputs "$ref" "$out"
    left=$(find "$out" -name '*.tmp.*')
    [ -z "$left" ] || fail "temporary files left after kill $k: $left"
  done
  ;;
campaign)
  out=$work/out
  cp -a "$ref" "$out"
  cp -r "$ref/campaign" "$work/nogt"
  rm "$work/nogt/ground_truth.csv" "$work/nogt/walls.csv"
  args=(OUT="$out" CAMPAIGN="$work/nogt" LIDAR=0 TECHS=wifi)
  pipe pipeline "${args[@]}" >"$work/log1" 2>&1 || fail "campaign without ground truth"
  grep -q "rs-parse" "$work/log1" || fail "another campaign in a used OUT did not re-parse"
  for f in parsed/ground_truth.json parsed/ground_truth.tum parsed/walls.csv eval/metrics.json \
    eval/table.md; do
    [ ! -e "$out/$f" ] || fail "stale $f kept after parsing a campaign without it"
  done
  pipe -q pipeline "${args[@]}" || fail "evaluate without ground truth is retried"
  touch "$work/nogt/wifi.csv"
  if pipe -q pipeline "${args[@]}"; then fail "touching a campaign file is not noticed"; fi
  pipe pipeline "${args[@]}" >"$work/log2" 2>&1 || fail "re-run after touching wifi.csv"
  grep -q "rs-parse" "$work/log2" || fail "touching wifi.csv did not re-parse"
  ;;
noradio)
  out=$work/out
  cp -r "$ref/campaign" "$work/scans_only"
  rm "$work/scans_only/wifi.csv" "$work/scans_only/lte.csv"
  args=(OUT="$out" CAMPAIGN="$work/scans_only")
  pipe run "${args[@]}" >"$work/log1" 2>&1 || fail "a campaign without radio: $(tail -3 "$work/log1")"
  grep -q "RADIO=0 (the campaign has no WiFi or LTE scans" "$work/log1" ||
    fail "no line saying that the campaign has no radio"
  ran=$(stages_run "$work/log1")
  case "$ran" in *rs-train* | *rs-radio-loops* | *rs-radio-map*) fail "Radio SLAM ran: $ran" ;; esac
  case "$ran" in *rs-lidar-loops*) ;; *) fail "LiDAR SLAM did not run: $ran" ;; esac
  grep -q -- "--radio none" "$work/log1" || fail "rs-lidar-loops not told that there is no radio"
  [ -f "$out/lidar/traj_lidar.json" ] && [ -f "$out/eval/metrics.json" ] ||
    fail "no final trajectory or evaluation"
  pipe -q pipeline "${args[@]}" || fail "make -q after the detected RADIO=0 run"
  ;;
*) fail "unknown test" ;;
esac
echo "PASS ($test)"
