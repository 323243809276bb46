// The radio simulator's kernels (pipeline/sim/radio_model.h): the exact shadowing field (256
// cosines through libm), its vectorized upper bound (what skips readings that cannot reach the
// threshold) and the capped wall loss on the building world's walls. Fixed seeds.
#include <benchmark/benchmark.h>

#include <random>

#include "pipeline/sim/geometry.h"
#include "pipeline/sim/radio_model.h"
#include "pipeline/sim/world.h"

namespace {

// 64 fields of 4 dB, 6 m decorrelation (the building world's WiFi) and 2,000 points of a
// 1,600 m x 64 m site (16 buildings side by side).
struct Fields {
  std::vector<rs::sim::ShadowingField> fields;
  std::vector<Eigen::Vector2d> points;
  Fields() {
    for (int i = 0; i < 64; ++i) fields.emplace_back(4.0, 6.0, rs::sim::DeriveSeed(1, "bench", i));
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> x(0.0, 1600.0), y(0.0, 64.0);
    for (int i = 0; i < 2000; ++i) points.emplace_back(x(rng), y(rng));
  }
};

// state.range(0) = 0: ShadowingField::At; 1: ShadowingField::UpperBound. One call per item.
void BM_Shadowing(benchmark::State& state) {
  static const Fields f;
  size_t k = 0;
  for (auto _ : state) {
    const auto& field = f.fields[k % 64];
    const Eigen::Vector2d& p = f.points[(k / 64) % 2000];
    benchmark::DoNotOptimize(state.range(0) == 0 ? field.At(p) : field.UpperBound(p));
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Shadowing)->ArgName("upper_bound")->Arg(0)->Arg(1);

// CappedLoss (30 dB cap) on the building world's walls between random points.
void BM_CappedLoss(benchmark::State& state) {
  const rs::World world = rs::LoadWorld(RS_SOURCE_DIR "/data/worlds/building.yaml");
  const rs::sim::WallGrid grid(world.walls, 1.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> x(0.0, 96.0), y(0.0, 60.0);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 1000; ++i) points.emplace_back(x(rng), y(rng));
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        grid.CappedLoss(points[k % 1000], points[(k * 7 + 3) % 1000], 1.0, 30.0));
    ++k;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CappedLoss);

}  // namespace

BENCHMARK_MAIN();
