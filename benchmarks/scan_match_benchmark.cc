// Scan matching speed and accuracy on the SAME pairs of 600-point scans, ray cast in a
// room-like environment with 1 cm range noise and a known relative motion of 0.3 m / 5 deg,
// every method starting from the identity:
//   - PCL's pcl::IterativeClosestPoint with its defaults;
//   - the same with the convergence criteria of our ICP (40 iterations, 1 m correspondence
//     distance, stop below 1e-4 m / 1e-4 rad);
//   - PCL's point-to-plane ICP (pcl::IterativeClosestPointWithNormals, Levenberg-Marquardt
//     over x, y, yaw via WarpPointRigid3D, target normals from a 2D PCA of 6 neighbours as
//     ours), same criteria: the best 2D registration PCL offers;
//   - our point-to-line ICP (pipeline/lidar/icp.h).
// Counters, each averaged over the 16 pairs and scored by ONE function (Score) for every
// method: translation error (mm), rotation error (deg) against the known truth, fitness
// (m^2; uncapped mean squared nearest-neighbour distance, as pcl getFitnessScore() and
// rs::IcpResult::fitness_m2) and the share of source points within 0.3 m.
// The paper reports 13.04 ms per 600-point match with PCL.
#include <benchmark/benchmark.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_point_to_plane.h>
#include <pcl/registration/warp_point_rigid_3d.h>

#include <Eigen/Eigenvalues>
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

// Matched convergence criteria (IcpOptions defaults): iterations, coarse correspondence
// distance, and PCL's thresholds on the squared translation and the cosine of the rotation.
constexpr int kMaxIterations = 40;
constexpr double kCorrespondenceM = 1.0;
constexpr double kTranslationEpsM = 1e-4, kRotationEpsRad = 1e-4;

// The one scoring function of every method: errors against the truth, and the fitness and
// matched share of the estimate, computed by rs::IcpTarget::Fitness on the pair's target.
struct Errors {
  double translation_mm = 0.0, rotation_deg = 0.0, fitness = 0.0, matched = 0.0;
  int n = 0;
  void Score(const Pair& p, const Se2& estimate) {
    const Se2 e = rs::Between(p.target_from_source, estimate);
    translation_mm += 1000.0 * e.translation().norm();
    rotation_deg += std::abs(e.theta()) * 180.0 / rs::kPi;
    int num_matched = 0;
    fitness +=
        rs::IcpTarget(p.target, rs::IcpOptions()).Fitness(p.source, estimate, 0.3, &num_matched);
    matched += static_cast<double>(num_matched) / p.source.size();
    ++n;
  }
  void Report(benchmark::State& state) const {
    state.counters["trans_err_mm"] = translation_mm / n;
    state.counters["rot_err_deg"] = rotation_deg / n;
    state.counters["fitness_m2"] = fitness / n;
    state.counters["matched_share"] = matched / n;
  }
};

Se2 ToSe2(const Eigen::Matrix4f& t) { return Se2(t(0, 3), t(1, 3), std::atan2(t(1, 0), t(0, 0))); }

template <class Icp>
void MatchedCriteria(Icp* icp) {
  icp->setMaxCorrespondenceDistance(kCorrespondenceM);
  icp->setMaximumIterations(kMaxIterations);
  icp->setTransformationEpsilon(kTranslationEpsM * kTranslationEpsM);
  icp->setTransformationRotationEpsilon(std::cos(kRotationEpsRad));
}

// PCL's point-to-point ICP, default settings or the matched criteria.
Se2 MatchPcl(const Pair& p, bool matched_criteria) {
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  if (matched_criteria) MatchedCriteria(&icp);
  icp.setInputSource(p.pcl_source);
  icp.setInputTarget(p.pcl_target);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned);
  return ToSe2(icp.getFinalTransformation());
}

// In-plane normals (2D PCA of the 6 nearest neighbours, pcl::KdTreeFLANN), as point-to-plane
// needs; a 3D normal estimation of a z = 0 cloud would return the z axis everywhere.
pcl::PointCloud<pcl::PointNormal>::Ptr WithNormals(
    const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud) {
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  pcl::PointCloud<pcl::PointNormal>::Ptr out(new pcl::PointCloud<pcl::PointNormal>);
  std::vector<int> nn;
  std::vector<float> d_sq;
  for (const pcl::PointXYZ& q : cloud->points) {
    pcl::PointNormal pn;
    pn.x = q.x;
    pn.y = q.y;
    pn.z = 0.0f;
    tree.nearestKSearch(q, 6, nn, d_sq);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int k : nn) mean += Eigen::Vector2d((*cloud)[k].x, (*cloud)[k].y);
    mean /= static_cast<double>(nn.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (int k : nn) {
      const Eigen::Vector2d d = Eigen::Vector2d((*cloud)[k].x, (*cloud)[k].y) - mean;
      cov += d * d.transpose();
    }
    const Eigen::Vector2d n =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(0);
    pn.normal_x = static_cast<float>(n.x());
    pn.normal_y = static_cast<float>(n.y());
    pn.normal_z = 0.0f;
    out->push_back(pn);
  }
  return out;
}

// PCL's point-to-plane ICP in the plane (x, y, yaw), matched criteria. Normals are computed
// inside, as our ICP computes its target normals inside MatchScans.
Se2 MatchPclPointToPlane(const Pair& p) {
  using PointT = pcl::PointNormal;
  pcl::IterativeClosestPointWithNormals<PointT, PointT> icp;
  MatchedCriteria(&icp);
  auto estimation =
      pcl::make_shared<pcl::registration::TransformationEstimationPointToPlane<PointT, PointT>>();
  estimation->setWarpFunction(
      pcl::make_shared<pcl::registration::WarpPointRigid3D<PointT, PointT>>());
  icp.setTransformationEstimation(estimation);
  icp.setInputSource(WithNormals(p.pcl_source));
  icp.setInputTarget(WithNormals(p.pcl_target));
  pcl::PointCloud<PointT> aligned;
  icp.align(aligned);
  return ToSe2(icp.getFinalTransformation());
}

// Accuracy over every pair once (untimed), then the timed loop cycles through the pairs.
template <class Match>
void Run(benchmark::State& state, const Match& match) {
  const auto& pairs = Pairs();
  Errors errors;
  for (const Pair& p : pairs) errors.Score(p, match(p));
  size_t k = 0;
  for (auto _ : state) {
    const Se2 estimate = match(pairs[k++ % pairs.size()]);
    benchmark::DoNotOptimize(estimate);
  }
  errors.Report(state);
}

void BM_PclIcpDefault(benchmark::State& state) {
  Run(state, [](const Pair& p) { return MatchPcl(p, false); });
}
void BM_PclIcpMatchedCriteria(benchmark::State& state) {
  Run(state, [](const Pair& p) { return MatchPcl(p, true); });
}
void BM_PclPointToPlaneIcp(benchmark::State& state) {
  Run(state, [](const Pair& p) { return MatchPclPointToPlane(p); });
}
void BM_PointToLineIcp(benchmark::State& state) {
  const rs::IcpOptions options;
  Run(state, [&](const Pair& p) {
    // Includes building the target's KD-tree and normals, as PCL's align() does.
    return rs::MatchScans(p.target, p.source, Se2(), options).target_from_source;
  });
}

BENCHMARK(BM_PclIcpDefault)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclIcpMatchedCriteria)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclPointToPlaneIcp)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PointToLineIcp)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
