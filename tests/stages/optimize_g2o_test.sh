#!/usr/bin/env bash
# rs-optimize --g2o: solves an edges-only g2o file with a distance edge, keeps its vertex ids,
# writes the optimized graph; bad flag combinations and bad lines exit 2 with no output.
#   optimize_g2o_test.sh BIN_DIR WORK_DIR
set -u
BIN=$1
DIR=$2
rm -rf "$DIR" && mkdir -p "$DIR" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
# A 2 m square, ids 10..13: odometry 10->11->12->13 (1 m short each side, weak), a closure
# 13->10 and a distance edge 10-12 (the diagonal, 2 sqrt 2 m) that pull it to the square.
cat >"$DIR/in.g2o" <<'G2O'
EDGE_SE2 10 11 1.5 0 1.5707963267948966 1 0 0 1 0 100
EDGE_SE2 11 12 1.5 0 1.5707963267948966 1 0 0 1 0 100
EDGE_SE2 12 13 1.5 0 1.5707963267948966 1 0 0 1 0 100
EDGE_SE2 13 10 2 0 1.5707963267948966 100 0 0 100 0 100
EDGE_SE2_DISTANCE 10 12 2.8284271247461903 100
G2O
"$BIN/rs-optimize" --g2o "$DIR/in.g2o" --out-g2o "$DIR/out.g2o" 2>"$DIR/log" ||
  fail "exit $? on a good file: $(cat "$DIR/log")"
grep -q '^VERTEX_SE2 10 0 0 0$' "$DIR/out.g2o" || fail "vertex 10 not fixed at the origin"
grep -q '^EDGE_SE2_DISTANCE 10 12 ' "$DIR/out.g2o" || fail "distance edge lost"
grep -q '"termination":"CONVERGENCE"' "$DIR/out.g2o" || fail "no converged summary"
# The distance edge holds vertex 12 at 2 sqrt 2 m from vertex 10 (odometry alone: 2.12 m).
awk '$1 == "VERTEX_SE2" && $2 == 12 { d = sqrt($3 * $3 + $4 * $4); exit !(d > 2.78 && d < 2.88) }' \
  "$DIR/out.g2o" || fail "vertex 12 not 2.83 m from 10: $(grep 'VERTEX_SE2 12' "$DIR/out.g2o")"
# Solving the optimized graph again starts at its minimum.
"$BIN/rs-optimize" --g2o "$DIR/out.g2o" --out-g2o "$DIR/again.g2o" 2>"$DIR/log2" || fail "re-solve"
grep -q 'in [0-9]* iterations' "$DIR/log2" || fail "no summary line"
expect2() {
  local what=$1; shift
  "$@" 2>"$DIR/err"
  local rc=$?
  [[ $rc == 2 ]] || fail "$what: exit $rc, want 2"
  [[ -s "$DIR/err" ]] || fail "$what: no message"
}
expect2 "--g2o with --odometry" "$BIN/rs-optimize" --g2o "$DIR/in.g2o" --out-g2o "$DIR/x.g2o" \
  --odometry "$DIR/in.g2o"
expect2 "--g2o without --out-g2o" "$BIN/rs-optimize" --g2o "$DIR/in.g2o"
expect2 "no --g2o, no --odometry" "$BIN/rs-optimize" --out "$DIR/x.json"
printf 'EDGE_SE2 0 1 1 0 zero 1 0 0 1 0 1\n' >"$DIR/bad.g2o"
expect2 "bad number" "$BIN/rs-optimize" --g2o "$DIR/bad.g2o" --out-g2o "$DIR/x.g2o"
grep -q 'bad.g2o:1' "$DIR/err" || fail "message does not name file:line: $(cat "$DIR/err")"
[[ ! -e "$DIR/x.g2o" && ! -e "$DIR/x.json" ]] || fail "a failed run left an output"
echo "ok"
