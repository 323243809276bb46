#include "pipeline/sim/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rs {
namespace sim {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

double PointSegmentDistance(const Eigen::Vector2d& p, const Segment& s) {
  const Eigen::Vector2d ab = s.b - s.a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - s.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (s.a + u * ab - p).norm();
}

bool SegmentsIntersect(const Segment& a, const Segment& b) {
  const Eigen::Vector2d r = a.b - a.a, s = b.b - b.a, qp = b.a - a.a;
  const double denom = Cross(r, s);
  if (std::abs(denom) < 1e-12) return false;  // Parallel: treated via distances.
  const double t = Cross(qp, s) / denom, u = Cross(qp, r) / denom;
  return t >= 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
}

double SegmentDistance(const Segment& a, const Segment& b) {
  if (SegmentsIntersect(a, b)) return 0.0;
  return std::min({PointSegmentDistance(a.a, b), PointSegmentDistance(a.b, b),
                   PointSegmentDistance(b.a, a), PointSegmentDistance(b.b, a)});
}

double RaySegmentHit(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, const Segment& s) {
  const Eigen::Vector2d e = s.b - s.a, w = s.a - origin;
  const double denom = Cross(dir, e);
  if (std::abs(denom) < 1e-12) return -1.0;
  const double t = Cross(w, e) / denom;
  const double u = Cross(w, dir) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return -1.0;
  return t;
}

WallGrid::WallGrid(const std::vector<Wall>& walls, double cell_m) : walls_(walls), cell_m_(cell_m) {
  for (const Wall& w : walls_) monotone_ = monotone_ && w.attenuation_db >= 0.0;
  Eigen::Vector2d lo(0.0, 0.0), hi(1.0, 1.0);
  if (!walls_.empty()) {
    lo = hi = walls_[0].segment.a;
    for (const Wall& w : walls_) {
      lo = lo.cwiseMin(w.segment.a).cwiseMin(w.segment.b);
      hi = hi.cwiseMax(w.segment.a).cwiseMax(w.segment.b);
    }
  }
  min_m_ = lo - Eigen::Vector2d(cell_m_, cell_m_);
  nx_ = static_cast<int>(std::ceil((hi.x() - min_m_.x()) / cell_m_)) + 1;
  ny_ = static_cast<int>(std::ceil((hi.y() - min_m_.y()) / cell_m_)) + 1;
  cells_.assign(static_cast<size_t>(nx_) * ny_, {});
  // Rasterize each wall conservatively: every cell its (slightly padded) bounding box touches
  // and the segment passes within half a cell diagonal of.
  for (size_t i = 0; i < walls_.size(); ++i) {
    const Segment& s = walls_[i].segment;
    const Eigen::Vector2d a = s.a.cwiseMin(s.b), b = s.a.cwiseMax(s.b);
    const int x0 = static_cast<int>(std::floor((a.x() - min_m_.x()) / cell_m_ - 1e-9));
    const int x1 = static_cast<int>(std::floor((b.x() - min_m_.x()) / cell_m_ + 1e-9));
    const int y0 = static_cast<int>(std::floor((a.y() - min_m_.y()) / cell_m_ - 1e-9));
    const int y1 = static_cast<int>(std::floor((b.y() - min_m_.y()) / cell_m_ + 1e-9));
    for (int iy = std::max(0, y0); iy <= std::min(ny_ - 1, y1); ++iy) {
      for (int ix = std::max(0, x0); ix <= std::min(nx_ - 1, x1); ++ix) {
        const Eigen::Vector2d centre = min_m_ + cell_m_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
        if (PointSegmentDistance(centre, s) <= 0.7072 * cell_m_ + 1e-9) {
          cells_[static_cast<size_t>(iy) * nx_ + ix].push_back(static_cast<int>(i));
        }
      }
    }
  }
}

bool WallGrid::Clip(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double t_max,
                    double* t0, double* t1) const {
  *t0 = 0.0;
  *t1 = t_max;
  const Eigen::Vector2d hi = min_m_ + cell_m_ * Eigen::Vector2d(nx_, ny_);
  for (int k = 0; k < 2; ++k) {
    if (std::abs(dir[k]) < 1e-15) {
      if (origin[k] < min_m_[k] || origin[k] > hi[k]) return false;
      continue;
    }
    double ta = (min_m_[k] - origin[k]) / dir[k], tb = (hi[k] - origin[k]) / dir[k];
    if (ta > tb) std::swap(ta, tb);
    *t0 = std::max(*t0, ta);
    *t1 = std::min(*t1, tb);
  }
  return *t0 <= *t1;
}

template <class Fn>
void WallGrid::Traverse(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double t0,
                        double t1, Fn visit) const {
  // Amanatides & Woo voxel traversal.
  const Eigen::Vector2d start = (origin + t0 * dir - min_m_) / cell_m_;
  int ix = std::clamp(static_cast<int>(std::floor(start.x())), 0, nx_ - 1);
  int iy = std::clamp(static_cast<int>(std::floor(start.y())), 0, ny_ - 1);
  const double inf = std::numeric_limits<double>::infinity();
  const int step_x = dir.x() > 0 ? 1 : -1, step_y = dir.y() > 0 ? 1 : -1;
  const double dtx = std::abs(dir.x()) > 1e-15 ? cell_m_ / std::abs(dir.x()) : inf;
  const double dty = std::abs(dir.y()) > 1e-15 ? cell_m_ / std::abs(dir.y()) : inf;
  auto boundary_t = [&](int i, int step, double o, double d, double lo) {
    if (std::abs(d) <= 1e-15) return inf;
    const double edge = lo + cell_m_ * (step > 0 ? i + 1 : i);
    return (edge - o) / d;
  };
  double tx = boundary_t(ix, step_x, origin.x(), dir.x(), min_m_.x());
  double ty = boundary_t(iy, step_y, origin.y(), dir.y(), min_m_.y());
  while (true) {
    const double t_exit = std::min({tx, ty, t1});
    if (!visit(static_cast<size_t>(iy) * nx_ + ix, t_exit)) return;
    if (t_exit >= t1) return;
    if (tx < ty) {
      ix += step_x;
      tx += dtx;
    } else {
      iy += step_y;
      ty += dty;
    }
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return;
  }
}

double WallGrid::CastRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                         double max_range_m) const {
  double best = std::numeric_limits<double>::infinity();
  double t0, t1;
  if (!Clip(origin, dir, max_range_m, &t0, &t1)) return best;
  Traverse(origin, dir, t0, t1, [&](size_t cell, double t_exit) {
    for (int i : cells_[cell]) {
      const double t = RaySegmentHit(origin, dir, walls_[i].segment);
      if (t >= 0.0 && t < best) best = t;
    }
    return best > t_exit;  // A hit inside this cell cannot be beaten by later cells.
  });
  return best <= max_range_m ? best : std::numeric_limits<double>::infinity();
}

template <class Stop>
double WallGrid::SumLoss(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int* count,
                         Stop stop) const {
  // Walls already counted (a wall spans several cells); a path crosses few walls, so a short
  // list per thread keeps queries independent (thread-safe) without per-wall state.
  thread_local std::vector<int> crossed;
  crossed.clear();
  const Segment path{a, b};
  const double length = (b - a).norm();
  double loss = 0.0;
  int n = 0;
  double t0, t1;
  if (length > 0.0) {
    const Eigen::Vector2d dir = (b - a) / length;
    if (Clip(a, dir, length, &t0, &t1)) {
      Traverse(a, dir, t0, t1, [&](size_t cell, double) {
        for (int i : cells_[cell]) {
          if (!SegmentsIntersect(path, walls_[i].segment)) continue;
          if (std::find(crossed.begin(), crossed.end(), i) != crossed.end()) continue;
          crossed.push_back(i);
          loss += walls_[i].attenuation_db;
          ++n;
          if (stop(loss)) return false;
        }
        return true;
      });
    }
  }
  if (count) *count = n;
  return loss;
}

double WallGrid::CrossingLoss(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                              int* count) const {
  return SumLoss(a, b, count, [](double) { return false; });
}

double WallGrid::CappedLoss(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double scale,
                            double cap_db) const {
  // With every attenuation and the scale >= 0 the partial sums only grow (also in floating
  // point: rounding is monotone), so once scale * partial >= cap the result is the cap.
  const bool can_stop = monotone_ && scale >= 0.0;
  const double loss =
      SumLoss(a, b, nullptr, [&](double partial) { return can_stop && scale * partial >= cap_db; });
  return std::min(cap_db, scale * loss);
}

bool WallGrid::LossReaches(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double scale,
                           double level_db) const {
  if (!monotone_ || scale < 0.0) return false;
  if (level_db <= 0.0) return true;
  // Stops at the first partial sum with scale * partial >= level_db, and then returns the level.
  return CappedLoss(a, b, scale, level_db) >= level_db;
}

double WallGrid::BruteForceCastRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                                   double max_range_m) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Wall& w : walls_) {
    const double t = RaySegmentHit(origin, dir, w.segment);
    if (t >= 0.0 && t < best) best = t;
  }
  return best <= max_range_m ? best : std::numeric_limits<double>::infinity();
}

double WallGrid::BruteForceCrossingLoss(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                        int* count) const {
  const Segment path{a, b};
  double loss = 0.0;
  int n = 0;
  if ((b - a).norm() > 0.0) {
    for (const Wall& w : walls_) {
      if (!SegmentsIntersect(path, w.segment)) continue;
      loss += w.attenuation_db;
      ++n;
    }
  }
  if (count) *count = n;
  return loss;
}

}  // namespace sim
}  // namespace rs
