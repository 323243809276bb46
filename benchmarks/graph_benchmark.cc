// Solve times of the standard 2D pose-graph benchmarks (../shared/datasets/posegraphs-2d)
// with SolvePoseGraph's defaults. Counters report the initial and final cost and iterations.
//   build/bin/graph_benchmark [--benchmark_filter=intel]
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "pipeline/graph/g2o.h"
#include "pipeline/graph/pose_graph.h"

namespace {

void BM_SolveG2o(benchmark::State& state, const std::string& file) {
  const std::string path = RS_SOURCE_DIR "/../shared/datasets/posegraphs-2d/" + file;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("dataset absent: " + path).c_str());
    return;
  }
  const rs::PoseGraph input = rs::ReadG2o(path);
  rs::SolverOptions options;
  options.num_threads = static_cast<int>(state.range(0));
  rs::SolveSummary summary;
  for (auto _ : state) {
    rs::PoseGraph graph = input;
    summary = rs::SolvePoseGraph(graph, options);
    benchmark::DoNotOptimize(graph.world_from_node.data());
  }
  state.counters["initial_cost"] = summary.initial_cost;
  state.counters["final_cost"] = summary.final_cost;
  state.counters["iterations"] = summary.iterations;
  state.counters["nodes"] = summary.num_nodes;
  state.counters["edges"] = summary.num_edges;
}

BENCHMARK_CAPTURE(BM_SolveG2o, intel, std::string("intel.g2o"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SolveG2o, manhattan, std::string("manhattan.g2o"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SolveG2o, city10000, std::string("city10000.g2o"))
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
