// A small static 2D KD-tree for nearest-neighbour queries in scan matching.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace rs {

class KdTree2d {
 public:
  static constexpr int kMaxK = 32;
  KdTree2d() = default;
  explicit KdTree2d(std::vector<Eigen::Vector2d> points);

  // Index (into the constructor's points) of the nearest point whose squared distance is
  // below max_distance_sq, or -1. Writes its squared distance.
  int Nearest(const Eigen::Vector2d& query, double max_distance_sq, double* distance_sq) const;

  // Up to k (at most kMaxK) nearest points within max_distance_sq, sorted by distance.
  void KNearest(const Eigen::Vector2d& query, int k, double max_distance_sq,
                std::vector<int>* indices) const;

  size_t size() const { return points_.size(); }
  // Points in tree order; point(i) is the constructor's point i.
  const Eigen::Vector2d& point(int i) const { return points_[slot_of_[i]]; }

 private:
  void Build(int lo, int hi);
  void Search(int lo, int hi, const Eigen::Vector2d& q, int* best, double* best_sq) const;
  struct Best {
    double d_sq;
    int slot;
  };
  void SearchK(int lo, int hi, const Eigen::Vector2d& q, int k, Best* best, int* count) const;

  std::vector<Eigen::Vector2d> points_;  // Permuted into tree order.
  std::vector<int> index_;               // Tree slot -> original index.
  std::vector<int> slot_of_;             // Original index -> tree slot.
  std::vector<unsigned char> axis_;      // Split axis of the node whose median is at a slot.
};

}  // namespace rs
