// Geometry of the floor plan: segment tests and a uniform grid over the walls for fast ray
// casting (LiDAR) and wall-crossing counts (radio attenuation).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "pipeline/sim/world.h"

namespace rs {
namespace sim {

double PointSegmentDistance(const Eigen::Vector2d& p, const Segment& s);
bool SegmentsIntersect(const Segment& a, const Segment& b);
double SegmentDistance(const Segment& a, const Segment& b);

// Parameter t >= 0 where origin + t * dir hits segment s, or a negative value for no hit.
double RaySegmentHit(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, const Segment& s);

// Queries are const and keep no state: safe from several threads at once.
class WallGrid {
 public:
  explicit WallGrid(const std::vector<Wall>& walls, double cell_m = 1.0);

  // Distance from `origin` along the unit vector `dir` to the first wall, or +infinity when
  // nothing is hit within max_range_m.
  double CastRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                 double max_range_m) const;

  // Summed attenuation_db of the walls the segment a-b crosses (each wall once) and their count.
  double CrossingLoss(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int* count) const;

  // min(cap_db, scale * CrossingLoss(a, b)), bit for bit, for the radio model's capped wall
  // loss: the traversal stops as soon as the walls crossed so far reach the cap (with every
  // attenuation and the scale >= 0; otherwise it sums them all).
  double CappedLoss(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double scale,
                    double cap_db) const;

  // True when min(cap, scale * CrossingLoss(a, b)) >= level_db for every cap >= level_db, i.e.
  // the walls crossed reach level_db (the traversal stops there). Always true for level_db <= 0
  // and false when it cannot be proven: an attenuation or the scale is negative.
  bool LossReaches(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double scale,
                   double level_db) const;

  // The same answers from testing every wall (no grid): references for tests and benchmarks.
  // The cast is bit-identical to CastRay; the loss sums in wall order, not traversal order.
  double BruteForceCastRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                           double max_range_m) const;
  double BruteForceCrossingLoss(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                int* count) const;

 private:
  // Sums the losses of the walls a-b crosses in traversal order, each wall once, until
  // stop(partial sum) is true.
  template <class Stop>
  double SumLoss(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int* count, Stop stop) const;
  // Visits the cells the segment origin + t * dir, t in [t0, t1], passes through, in order;
  // visit(cell_index, t_exit) returns false to stop.
  template <class Fn>
  void Traverse(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double t0, double t1,
                Fn visit) const;
  // Clips origin + t * dir, t in [0, t_max] to the grid box; false when it misses the box.
  bool Clip(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double t_max, double* t0,
            double* t1) const;

  std::vector<Wall> walls_;
  bool monotone_ = true;  // Every attenuation_db >= 0 (CappedLoss may stop early).
  double cell_m_;
  Eigen::Vector2d min_m_;
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<int>> cells_;  // Wall indices per cell, row-major (iy * nx + ix).
};

}  // namespace sim
}  // namespace rs
