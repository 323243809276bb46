// Solves of the standard 2D pose-graph benchmarks (../shared/datasets/posegraphs-2d): each
// graph from its own initial guess and from a corrupted one (every heading turned by up to
// +-pi, every position moved by up to 5 m; fixed seed), with the default solver
// (initialization auto), the old default (LM from the given guess), the Eigen sparse back-end,
// CGNR preconditioned by the odometry chain (linear_solver cgnr_chain) and a reference run (dog-leg
// fallback, tolerances 1e-15). Counters: initial and final cost (0.5 chi2), iterations, whether the
// orientation-first guess was used, nodes, edges.
//   build/bin/graph_benchmark [--benchmark_filter=intel]
// scripts/bench.sh turns the JSON output into the pose-graph table of docs/benchmarks.md.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <string>

#include "pipeline/graph/g2o.h"
#include "pipeline/graph/pose_graph.h"

namespace {

enum Config { kDefault, kGivenLm, kEigenSparse, kCgnrChain, kReference };

rs::SolverOptions Options(Config c) {
  rs::SolverOptions o;
  if (c == kGivenLm) {
    o.initialization = "given";
    o.fallback_iterations = 0;
  } else if (c == kEigenSparse) {
    o.sparse_backend = "eigen_sparse";
  } else if (c == kCgnrChain) {
    o.linear_solver = "cgnr_chain";
  } else if (c == kReference) {
    o.max_iterations = 500;
    o.fallback_iterations = 500;
    o.function_tolerance = 1e-15;
    o.gradient_tolerance = 1e-16;
    o.parameter_tolerance = 1e-16;
  }
  return o;
}

void Corrupt(rs::PoseGraph* g) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> turn(-rs::kPi, rs::kPi), move(-5.0, 5.0);
  for (size_t k = 1; k < g->world_from_node.size(); ++k) {
    const rs::Se2& p = g->world_from_node[k];
    g->world_from_node[k] = rs::Se2(p.x() + move(rng), p.y() + move(rng), p.theta() + turn(rng));
  }
}

void BM_SolveG2o(benchmark::State& state, const std::string& file, bool corrupt, Config config) {
  const std::string path = RS_SOURCE_DIR "/../shared/datasets/posegraphs-2d/" + file;
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("dataset absent: " + path).c_str());
    return;
  }
  rs::PoseGraph input = rs::ReadG2o(path);
  if (corrupt) Corrupt(&input);
  const rs::SolverOptions options = Options(config);
  rs::SolveSummary summary;
  for (auto _ : state) {
    rs::PoseGraph graph = input;
    summary = rs::SolvePoseGraph(graph, options);
    benchmark::DoNotOptimize(graph.world_from_node.data());
  }
  state.counters["initial_cost"] = summary.initial_cost;
  state.counters["final_cost"] = summary.final_cost;
  state.counters["iterations"] = summary.iterations;
  state.counters["orientation_first"] = summary.initialization == "orientation_first";
  state.counters["converged"] = summary.termination == "CONVERGENCE";
  state.counters["nodes"] = summary.num_nodes;
  state.counters["edges"] = summary.num_edges;
}

#define RS_GRAPH_BENCH(name, file, corrupt, config)                        \
  BENCHMARK_CAPTURE(BM_SolveG2o, name, std::string(file), corrupt, config) \
      ->Unit(benchmark::kMillisecond)                                      \
      ->Iterations(1)

#define RS_GRAPH_BENCHES(graph)                                              \
  RS_GRAPH_BENCH(graph##_default, #graph ".g2o", false, kDefault);           \
  RS_GRAPH_BENCH(graph##_given_lm, #graph ".g2o", false, kGivenLm);          \
  RS_GRAPH_BENCH(graph##_eigen_sparse, #graph ".g2o", false, kEigenSparse);  \
  RS_GRAPH_BENCH(graph##_cgnr_chain, #graph ".g2o", false, kCgnrChain);      \
  RS_GRAPH_BENCH(graph##_corrupted_default, #graph ".g2o", true, kDefault);  \
  RS_GRAPH_BENCH(graph##_corrupted_given_lm, #graph ".g2o", true, kGivenLm); \
  RS_GRAPH_BENCH(graph##_reference, #graph ".g2o", false, kReference)

RS_GRAPH_BENCHES(intel);
RS_GRAPH_BENCHES(manhattan);
RS_GRAPH_BENCHES(city10000);

}  // namespace

BENCHMARK_MAIN();
