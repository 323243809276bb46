#!/usr/bin/env bash
# The ICP chain's trajectory (lidar/traj_icp.json) is built only where a stage reads it: with
# RADIO=0 (the loop search's seed) and, with radio, when lidar_loops.chain_seed is on (passed
# to both loop searches as --chain-trajectory). Checked on make's plan (make -n) of the small
# world: no stage runs.
#   chain_seed_test.sh SOURCE_DIR BUILD_DIR
set -u
src=$1 build=$2
work=$build/chain_seed_test
rm -rf "$work" && mkdir -p "$work" || exit 1
cd "$src" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
printf 'lidar_loops:\n  chain_seed: true\n' >"$work/on.yaml"
plan() {  # plan NAME MAKE-ARGS...: make's commands for a fresh OUT
  local name=$1
  shift
  make -n --no-print-directory pipeline BUILD="$build" WORLD=data/worlds/small.yaml \
    OUT="$work/$name" "$@" >"$work/$name.plan" 2>&1 || fail "make -n $*: $(tail -3 "$work/$name.plan")"
}
builds_icp() { grep -q -- "--out $work/$1/lidar/traj_icp.json" "$work/$1.plan"; }
chained() { grep -c -- "--chain-trajectory $work/$1/lidar/traj_icp.json" "$work/$1.plan"; }
plan off
builds_icp off && fail "chain_seed off (the default) builds traj_icp.json"
[ "$(chained off)" = 0 ] || fail "chain_seed off passes --chain-trajectory"
plan on CONFIG="$work/on.yaml"
builds_icp on || fail "chain_seed on does not build traj_icp.json"
[ "$(chained on)" = 2 ] || fail "chain_seed on: $(chained on) loop searches get the chain, not 2"
plan noradio RADIO=0
builds_icp noradio || fail "RADIO=0 does not build traj_icp.json (its loop seed)"
grep -q -- "--trajectory $work/noradio/lidar/traj_icp.json" "$work/noradio.plan" ||
  fail "RADIO=0: the loop search is not seeded by traj_icp.json"
plan nolidar LIDAR=0
builds_icp nolidar && fail "LIDAR=0 builds traj_icp.json"
echo ok
