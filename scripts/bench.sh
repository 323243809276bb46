#!/usr/bin/env bash
# make bench: runs every build/bin/*_benchmark (Google Benchmark, JSON output) and writes
# docs/benchmarks.md: the machine, the commands, the pose-graph table (chi2, iterations, time
# for every shared graph, from its own and from a corrupted initial guess) and the kernels.
#   scripts/bench.sh BIN_DIR OUT_MD
set -euo pipefail
BIN=${1:-build/bin}
OUT=${2:-docs/benchmarks.md}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for b in "$BIN"/*_benchmark; do
  name=$(basename "$b")
  reps=5
  [[ $name == graph_benchmark ]] && reps=1  # Each row is one full solve (Iterations(1)).
  echo "== $b" >&2
  "$b" --benchmark_repetitions=$reps --benchmark_report_aggregates_only=$([[ $reps -gt 1 ]] &&
    echo true || echo false) --benchmark_format=json --benchmark_out="$TMP/$name.json" \
    --benchmark_out_format=json >/dev/null
done
python3 - "$TMP" "$OUT" "$BIN" <<'PY'
import glob, json, os, sys
tmp, out, bin_dir = sys.argv[1:4]
runs = {os.path.basename(p)[:-5]: json.load(open(p)) for p in sorted(glob.glob(tmp + "/*.json"))}
ctx = next(iter(runs.values()))["context"] if runs else {}
lines = ["# Benchmarks", "",
         "Written by `make bench` (scripts/bench.sh); do not edit by hand.", "",
         f"Machine: {ctx.get('host_name', '?')}, {ctx.get('num_cpus', '?')} CPUs at "
         f"{ctx.get('mhz_per_cpu', '?')} MHz, load average {ctx.get('load_avg', '?')} at the "
         f"start (the machine may be shared; compare rows of one run, not runs). "
         f"Date: {ctx.get('date', '?')}. The project is built as `make build` does (Release); "
         f"the Google Benchmark library reports itself as {ctx.get('library_build_type', '?')}.",
         "",
         f"Commands: `make bench`, i.e. each `{bin_dir}/*_benchmark --benchmark_format=json` "
         "(graph_benchmark: one solve per row; the others: 5 repetitions, median).", ""]
g = runs.get("graph_benchmark")
if g:
    rows = [b for b in g["benchmarks"] if b.get("run_type") == "iteration" and "error_occurred" not in b]
    graphs = {}
    for b in rows:
        case = b["name"].split("/")[1]
        graph = case.split("_")[0]
        graphs.setdefault(graph, []).append((case[len(graph) + 1:], b))
    lines += ["## Pose graphs (../shared/datasets/posegraphs-2d)", "",
              "chi2 = 2 x the Ceres cost (sum of squared whitened residuals). Best known: the "
              "lowest chi2 of any row of this graph (the `reference` row runs LM, then dog-leg "
              "after a cap, to tolerances of 1e-15). `default` is SolverOptions{} (initialization auto: the "
              "orientation-first guess when its cost is lower; no dog-leg fallback); "
              "`given_lm` is the solver before issue 15 (LM from the given guess, no fallback); "
              "`corrupted`: every heading turned by up to +-pi and every position moved by up to "
              "5 m (seed 3). Time is wall clock of one solve on the shared machine.", "",
              "| graph | nodes | edges | configuration | initial chi2 | final chi2 | vs best known | "
              "iterations | converged | orientation-first | time (ms) |",
              "|---|---:|---:|---|---:|---:|---:|---:|---|---|---:|"]
    for graph, cases in graphs.items():
        best = min(2 * b["final_cost"] for _, b in cases)
        for case, b in cases:
            chi2 = 2 * b["final_cost"]
            lines.append(
                f"| {graph} | {int(b['nodes'])} | {int(b['edges'])} | {case} | "
                f"{2 * b['initial_cost']:.6g} | {chi2:.6g} | {100 * (chi2 / best - 1):+.3f} % | "
                f"{int(b['iterations'])} | {'yes' if b['converged'] else '**no**'} | "
                f"{'yes' if b['orientation_first'] else 'no'} | {b['real_time']:.0f} |")
    lines.append("")
kernels = [(n, b) for n, r in runs.items() if n != "graph_benchmark" for b in r["benchmarks"]
           if b.get("aggregate_name") == "median"]
if kernels:
    lines += ["## Kernels (median of 5)", "", "| benchmark | binary | time | CPU time | unit |",
              "|---|---|---:|---:|---|"]
    for n, b in kernels:
        lines.append(f"| {b['run_name']} | {n} | {b['real_time']:.4g} | {b['cpu_time']:.4g} | "
                     f"{b['time_unit']} |")
    lines.append("")
open(out, "w").write("\n".join(lines) + "\n")
print("wrote", out)
PY
