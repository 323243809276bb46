#include "pipeline/lidar/kdtree2d.h"

#include <algorithm>
#include <numeric>

namespace rs {
namespace {
constexpr int kLeafSize = 8;
}  // namespace

KdTree2d::KdTree2d(std::vector<Eigen::Vector2d> points) : points_(std::move(points)) {
  const int n = static_cast<int>(points_.size());
  index_.resize(n);
  std::iota(index_.begin(), index_.end(), 0);
  axis_.assign(n, 0);
  Build(0, n);
  std::vector<Eigen::Vector2d> ordered(n);
  slot_of_.resize(n);
  for (int s = 0; s < n; ++s) {
    ordered[s] = points_[index_[s]];
    slot_of_[index_[s]] = s;
  }
  points_ = std::move(ordered);
}

void KdTree2d::Build(int lo, int hi) {
  if (hi - lo <= kLeafSize) return;
  Eigen::Vector2d lo_corner = points_[index_[lo]], hi_corner = lo_corner;
  for (int s = lo + 1; s < hi; ++s) {
    lo_corner = lo_corner.cwiseMin(points_[index_[s]]);
    hi_corner = hi_corner.cwiseMax(points_[index_[s]]);
  }
  const int axis = (hi_corner - lo_corner).x() >= (hi_corner - lo_corner).y() ? 0 : 1;
  const int mid = (lo + hi) / 2;
  // Ties broken by index so the tree (and every query result) is deterministic.
  std::nth_element(index_.begin() + lo, index_.begin() + mid, index_.begin() + hi,
                   [&](int a, int b) {
                     const double va = points_[a][axis], vb = points_[b][axis];
                     return va < vb || (va == vb && a < b);
                   });
  axis_[mid] = static_cast<unsigned char>(axis);
  Build(lo, mid);
  Build(mid + 1, hi);
}

void KdTree2d::Search(int lo, int hi, const Eigen::Vector2d& q, int* best, double* best_sq) const {
  if (hi - lo <= kLeafSize) {
    for (int s = lo; s < hi; ++s) {
      const double d = (points_[s] - q).squaredNorm();
      if (d < *best_sq) {
        *best_sq = d;
        *best = s;
      }
    }
    return;
  }
  const int mid = (lo + hi) / 2;
  const int axis = axis_[mid];
  const double diff = q[axis] - points_[mid][axis];
  const double d = (points_[mid] - q).squaredNorm();
  if (d < *best_sq) {
    *best_sq = d;
    *best = mid;
  }
  if (diff < 0) {
    Search(lo, mid, q, best, best_sq);
    if (diff * diff < *best_sq) Search(mid + 1, hi, q, best, best_sq);
  } else {
    Search(mid + 1, hi, q, best, best_sq);
    if (diff * diff < *best_sq) Search(lo, mid, q, best, best_sq);
  }
}

int KdTree2d::Nearest(const Eigen::Vector2d& query, double max_distance_sq,
                      double* distance_sq) const {
  int best = -1;
  double best_sq = max_distance_sq;
  Search(0, static_cast<int>(points_.size()), query, &best, &best_sq);
  if (best < 0) return -1;
  if (distance_sq != nullptr) *distance_sq = best_sq;
  return index_[best];
}

void KdTree2d::SearchK(int lo, int hi, const Eigen::Vector2d& q, int k, Best* best,
                       int* count) const {
  // best[0..count) sorted by distance; insertion keeps at most k entries.
  auto consider = [&](int s) {
    const double d = (points_[s] - q).squaredNorm();
    if (d >= best[k - 1].d_sq) return;
    int pos = std::min(*count, k - 1);
    while (pos > 0 && best[pos - 1].d_sq > d) {
      best[pos] = best[pos - 1];
      --pos;
    }
    best[pos] = {d, s};
    if (*count < k) ++*count;
  };
  if (hi - lo <= kLeafSize) {
    for (int s = lo; s < hi; ++s) consider(s);
    return;
  }
  const int mid = (lo + hi) / 2;
  const int axis = axis_[mid];
  const double diff = q[axis] - points_[mid][axis];
  consider(mid);
  if (diff < 0) {
    SearchK(lo, mid, q, k, best, count);
    if (diff * diff < best[k - 1].d_sq) SearchK(mid + 1, hi, q, k, best, count);
  } else {
    SearchK(mid + 1, hi, q, k, best, count);
    if (diff * diff < best[k - 1].d_sq) SearchK(lo, mid, q, k, best, count);
  }
}

void KdTree2d::KNearest(const Eigen::Vector2d& query, int k, double max_distance_sq,
                        std::vector<int>* indices) const {
  indices->clear();
  if (k <= 0 || points_.empty()) return;
  k = std::min(k, kMaxK);
  Best best[kMaxK];
  for (int i = 0; i < k; ++i) best[i] = {max_distance_sq, -1};
  int count = 0;
  SearchK(0, static_cast<int>(points_.size()), query, k, best, &count);
  for (int i = 0; i < count; ++i) indices->push_back(index_[best[i].slot]);
}

}  // namespace rs
