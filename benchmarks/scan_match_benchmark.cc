// Scan matching speed and accuracy: PCL's default pcl::IterativeClosestPoint against our
// point-to-line ICP (pipeline/lidar/icp.h) on the SAME pairs of 600-point scans, ray cast in
// a room-like environment with 1 cm range noise and a known relative motion of 0.3 m / 5 deg.
// Both start from the identity. Counters: translation error (mm) and rotation error (deg)
// against the known truth and the fitness (m^2), each averaged over the 16 pairs.
// The paper reports 13.04 ms per 600-point match with PCL.
#include <benchmark/benchmark.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "pipeline/core/types.h"
#include "pipeline/lidar/icp.h"

namespace {

using rs::Se2;

struct Wall {
  Eigen::Vector2d a, b;
};

// 12 m x 8 m room with a column, a cabinet row and a diagonal wall piece.
std::vector<Wall> Room() {
  auto w = [](double x0, double y0, double x1, double y1) {
    return Wall{Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1)};
  };
  return {w(0, 0, 12, 0),  w(12, 0, 12, 8),     w(12, 8, 0, 8),      w(0, 8, 0, 0),
          w(5, 3, 5.6, 3), w(5.6, 3, 5.6, 3.6), w(5.6, 3.6, 5, 3.6), w(5, 3.6, 5, 3),
          w(8, 0, 8, 2),   w(8, 2, 10, 2),      w(1, 6, 2.5, 7.2),   w(3, 8, 3, 6.5)};
}

// 600 beams over 270 deg, 20 m max range, Gaussian range noise.
std::vector<Eigen::Vector2d> Cast(const std::vector<Wall>& walls, const Se2& world_from_sensor,
                                  std::mt19937* rng) {
  constexpr int kBeams = 600;
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < kBeams; ++k) {
    const double b = -0.75 * rs::kPi + k * 1.5 * rs::kPi / (kBeams - 1);
    const double a = world_from_sensor.theta() + b;
    const Eigen::Vector2d d(std::cos(a), std::sin(a)), o = world_from_sensor.translation();
    double best = std::numeric_limits<double>::infinity();
    for (const Wall& w : walls) {
      const Eigen::Vector2d e = w.b - w.a, ao = w.a - o;
      const double den = d.x() * e.y() - d.y() * e.x();
      if (std::abs(den) < 1e-12) continue;
      const double t = (ao.x() * e.y() - ao.y() * e.x()) / den;
      const double u = (ao.x() * d.y() - ao.y() * d.x()) / den;
      if (t > 0 && u >= 0 && u <= 1 && t < best) best = t;
    }
    if (best < 20.0) {
      const double r = best + noise(*rng);
      points.emplace_back(r * std::cos(b), r * std::sin(b));
    }
  }
  return points;
}

struct Pair {
  std::vector<Eigen::Vector2d> target, source;
  Se2 target_from_source;  // Truth.
  pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_target, pcl_source;
};

pcl::PointCloud<pcl::PointXYZ>::Ptr ToPcl(const std::vector<Eigen::Vector2d>& points) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& p : points) {
    cloud->push_back(pcl::PointXYZ(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  }
  return cloud;
}

const std::vector<Pair>& Pairs() {
  static const std::vector<Pair> pairs = [] {
    std::mt19937 rng(20240613);
    std::uniform_real_distribution<double> ux(2.0, 10.0), uy(1.5, 6.5), ua(-rs::kPi, rs::kPi);
    const auto walls = Room();
    std::vector<Pair> out;
    while (out.size() < 16) {
      const Se2 world_from_a(ux(rng), uy(rng), ua(rng));
      const double dir = ua(rng);
      const double turn = (out.size() % 2 ? 5.0 : -5.0) * rs::kPi / 180.0;
      const Se2 a_from_b(0.3 * std::cos(dir), 0.3 * std::sin(dir), turn);
      Pair p;
      p.target = Cast(walls, world_from_a, &rng);
      p.source = Cast(walls, world_from_a * a_from_b, &rng);
      if (p.target.size() != 600 || p.source.size() != 600) continue;  // Inside obstacles.
      p.target_from_source = a_from_b;
      p.pcl_target = ToPcl(p.target);
      p.pcl_source = ToPcl(p.source);
      out.push_back(std::move(p));
    }
    return out;
  }();
  return pairs;
}

struct Errors {
  double translation_mm = 0.0, rotation_deg = 0.0, fitness = 0.0;
  int n = 0;
  void Add(const Se2& truth, const Se2& estimate, double fitness_m2) {
    const Se2 e = rs::Between(truth, estimate);
    translation_mm += 1000.0 * e.translation().norm();
    rotation_deg += std::abs(e.theta()) * 180.0 / rs::kPi;
    fitness += fitness_m2;
    ++n;
  }
  void Report(benchmark::State& state) const {
    state.counters["trans_err_mm"] = translation_mm / n;
    state.counters["rot_err_deg"] = rotation_deg / n;
    state.counters["fitness_m2"] = fitness / n;
  }
};

// PCL's ICP, default settings or tuned (1 m correspondence distance, 50 iterations).
Se2 MatchPcl(const Pair& p, bool tuned, double* fitness_m2) {
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  if (tuned) {
    icp.setMaxCorrespondenceDistance(1.0);
    icp.setMaximumIterations(50);
    icp.setTransformationEpsilon(1e-10);
  }
  icp.setInputSource(p.pcl_source);
  icp.setInputTarget(p.pcl_target);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned);
  const Eigen::Matrix4f t = icp.getFinalTransformation();
  if (fitness_m2 != nullptr) *fitness_m2 = icp.getFitnessScore();
  return Se2(t(0, 3), t(1, 3), std::atan2(t(1, 0), t(0, 0)));
}

// Accuracy over every pair once (untimed), then the timed loop cycles through the pairs.
template <class Match>
void Run(benchmark::State& state, const Match& match) {
  const auto& pairs = Pairs();
  Errors errors;
  for (const Pair& p : pairs) {
    double fitness = 0.0;
    const Se2 estimate = match(p, &fitness);
    errors.Add(p.target_from_source, estimate, fitness);
  }
  size_t k = 0;
  for (auto _ : state) {
    const Se2 estimate = match(pairs[k++ % pairs.size()], nullptr);
    benchmark::DoNotOptimize(estimate);
  }
  errors.Report(state);
}

void BM_PclIcpDefault(benchmark::State& state) {
  Run(state, [](const Pair& p, double* f) { return MatchPcl(p, false, f); });
}
void BM_PclIcpTuned(benchmark::State& state) {
  Run(state, [](const Pair& p, double* f) { return MatchPcl(p, true, f); });
}
void BM_PointToLineIcp(benchmark::State& state) {
  const rs::IcpOptions options;
  Run(state, [&](const Pair& p, double* f) {
    // Includes building the target's KD-tree and normals, as PCL's align() does.
    const rs::IcpResult r = rs::MatchScans(p.target, p.source, Se2(), options);
    if (f != nullptr) *f = r.fitness_m2;
    return r.target_from_source;
  });
}

BENCHMARK(BM_PclIcpDefault)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclIcpTuned)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointToLineIcp)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
