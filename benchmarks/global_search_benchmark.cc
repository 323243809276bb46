// Global loop search (pipeline/lidar/branch_bound.h): one scan of the 10 m x 7 m room of
// tests/lidar/synthetic_scans.h against a scan of the same room from 1.7 m and 2.5 rad away,
// guessed 3.4 m off, over the default 8 m window and every heading, and
// the same window over 0.3 rad without pruning (depth 0: every pose scored) for scale.
// Counters: nodes scored per search and the best score.
#include <benchmark/benchmark.h>

#include "pipeline/lidar/branch_bound.h"
#include "pipeline/lidar/scan_prep.h"
#include "tests/lidar/synthetic_scans.h"

namespace {

struct Pair {
  std::vector<Eigen::Vector2d> a, b;
  Pair() {
    std::mt19937 rng(5);
    const auto walls = rs::test::Room();
    const rs::Se2 world_from_a(2.5, 3.0, 0.0);
    const rs::Se2 a_from_b(1.5, 0.8, 2.5);
    a = rs::PrepareScan(rs::test::CastScan(walls, world_from_a, rs::Se2(), 0.01, &rng),
                        rs::ScanPrepOptions())
            .p_in_robot;
    b = rs::PrepareScan(rs::test::CastScan(walls, world_from_a * a_from_b, rs::Se2(), 0.01, &rng),
                        rs::ScanPrepOptions())
            .p_in_robot;
  }
};

void Search(benchmark::State& state, const rs::BranchBoundOptions& o) {
  static const Pair pair;
  const rs::Se2 guess(-1.0, 3.2, 0.0);
  double nodes = 0, score = 0;
  for (auto _ : state) {
    const auto m = rs::BranchBoundSubmap(pair.a, o).Match(pair.b, guess);
    benchmark::DoNotOptimize(m);
    nodes = m ? m->nodes : 0;
    score = m ? m->score : 0;
  }
  state.counters["nodes"] = nodes;
  state.counters["score"] = score;
}

void BM_BranchBoundGlobal(benchmark::State& state) {
  rs::BranchBoundOptions o;
  o.angular_window_rad = rs::kPi;
  Search(state, o);
}

void BM_ExhaustiveSmallTurn(benchmark::State& state) {
  rs::BranchBoundOptions o;
  o.angular_window_rad = 0.3;
  o.depth = 0;
  o.min_score = 0.0;  // Scored in full whatever the heading.
  Search(state, o);
}

}  // namespace

BENCHMARK(BM_BranchBoundGlobal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExhaustiveSmallTurn)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
