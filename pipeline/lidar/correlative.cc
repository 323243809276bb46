#include "pipeline/lidar/correlative.h"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace rs {

void CorrelativeOptions::Visit(FieldVisitor& v) {
  v.Field("linear_window_m", &linear_window_m,
          "translation search half-width around the guess (m)");
  v.Field("angular_window_rad", &angular_window_rad,
          "rotation search half-width around the guess (rad)");
  v.Field("angular_step_rad", &angular_step_rad, "rotation step (rad)");
  v.Field("resolution_m", &resolution_m, "likelihood grid cell and fine translation step (m)");
  v.Field("coarse_factor", &coarse_factor, "coarse translation step, in fine cells");
  v.Field("sigma_m", &sigma_m, "likelihood standard deviation around target points (m)");
  v.Field("max_source_points", &max_source_points, "source points used (uniform stride)");
  v.Field("num_coarse_kept", &num_coarse_kept, "coarse cells refined at the fine step");
  v.Field("num_results", &num_results, "distinct best poses handed to ICP");
}

void CorrelativeOptions::Check() const {
  Require(linear_window_m >= 0.0, "linear_window_m", "must be >= 0");
  Require(angular_window_rad >= 0.0 && angular_window_rad <= kPi, "angular_window_rad",
          "must be in [0, pi]");
  Require(angular_step_rad > 0.0, "angular_step_rad", "must be > 0");
  Require(resolution_m > 0.0, "resolution_m", "must be > 0");
  Require(coarse_factor >= 1 && coarse_factor <= 16, "coarse_factor", "must be in [1, 16]");
  Require(sigma_m > 0.0, "sigma_m", "must be > 0");
  Require(max_source_points >= 3, "max_source_points", "must be >= 3");
  Require(num_coarse_kept >= 1, "num_coarse_kept", "must be >= 1");
  Require(num_results >= 1, "num_results", "must be >= 1");
}

namespace {

struct Grid {
  int cols = 0, rows = 0;
  Eigen::Vector2d origin;  // World coordinates of cell (0, 0)'s lower-left corner.
  double res = 0.1;
  std::vector<float> v;
  float At(int cx, int cy) const {
    return (cx < 0 || cy < 0 || cx >= cols || cy >= rows) ? 0.0f : v[cy * cols + cx];
  }
};

Grid LikelihoodGrid(const std::vector<Eigen::Vector2d>& target, const CorrelativeOptions& o) {
  Grid g;
  g.res = o.resolution_m;
  Eigen::Vector2d lo = target.front(), hi = target.front();
  for (const auto& p : target) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double margin = 3.0 * o.sigma_m + g.res;
  g.origin = lo - Eigen::Vector2d::Constant(margin);
  g.cols = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * margin) / g.res)) + 1;
  g.rows = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * margin) / g.res)) + 1;
  g.v.assign(static_cast<size_t>(g.cols) * g.rows, 0.0f);
  const int reach = static_cast<int>(std::ceil(3.0 * o.sigma_m / g.res));
  const double inv_two_var = 1.0 / (2.0 * o.sigma_m * o.sigma_m);
  for (const auto& p : target) {
    const int cx = static_cast<int>(std::floor((p.x() - g.origin.x()) / g.res));
    const int cy = static_cast<int>(std::floor((p.y() - g.origin.y()) / g.res));
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if (x < 0 || y < 0 || x >= g.cols || y >= g.rows) continue;
        const Eigen::Vector2d centre = g.origin + g.res * Eigen::Vector2d(x + 0.5, y + 0.5);
        const float val = static_cast<float>(std::exp(-(centre - p).squaredNorm() * inv_two_var));
        float& cell = g.v[y * g.cols + x];
        cell = std::max(cell, val);
      }
    }
  }
  return g;
}

// bm(x, y) = max of g over [x, x + f) x [y, y + f): an upper bound for any fine offset
// inside a coarse block.
Grid BlockMax(const Grid& g, int f) {
  Grid rows_max = g, out = g;
  for (int y = 0; y < g.rows; ++y)
    for (int x = 0; x < g.cols; ++x) {
      float m = 0.0f;
      for (int k = 0; k < f; ++k) m = std::max(m, g.At(x + k, y));
      rows_max.v[y * g.cols + x] = m;
    }
  for (int y = 0; y < g.rows; ++y)
    for (int x = 0; x < g.cols; ++x) {
      float m = 0.0f;
      for (int k = 0; k < f; ++k) m = std::max(m, rows_max.At(x, y + k));
      out.v[y * g.cols + x] = m;
    }
  return out;
}

}  // namespace

std::vector<CorrelativeMatch> CorrelativeSearch(const std::vector<Eigen::Vector2d>& target,
                                                const std::vector<Eigen::Vector2d>& source,
                                                const Se2& guess, const CorrelativeOptions& o) {
  std::vector<CorrelativeMatch> out;
  if (target.empty() || source.empty()) return out;
  const Grid fine = LikelihoodGrid(target, o);
  const int f = o.coarse_factor;
  const Grid block = BlockMax(fine, f);

  std::vector<Eigen::Vector2d> src;
  const double stride = std::max(1.0, static_cast<double>(source.size()) / o.max_source_points);
  for (double i = 0; i < source.size(); i += stride) src.push_back(source[static_cast<size_t>(i)]);
  const double n = static_cast<double>(src.size());

  const int reach = static_cast<int>(std::ceil(o.linear_window_m / fine.res));
  const int num_angles =
      2 * static_cast<int>(std::floor(o.angular_window_rad / o.angular_step_rad)) + 1;
  // (bound, angle index, ox, oy) of the best coarse cells.
  using Coarse = std::tuple<double, int, int, int>;
  std::vector<Coarse> coarse;
  std::vector<std::vector<Eigen::Vector2i>> cells(num_angles);
  for (int a = 0; a < num_angles; ++a) {
    const double theta = guess.theta() + (a - num_angles / 2) * o.angular_step_rad;
    const Se2 rotated(guess.translation(), theta);
    cells[a].reserve(src.size());
    for (const auto& p : src) {
      const Eigen::Vector2d q = (rotated * p - fine.origin) / fine.res;
      cells[a].emplace_back(static_cast<int>(std::floor(q.x())),
                            static_cast<int>(std::floor(q.y())));
    }
    for (int oy = -reach; oy <= reach; oy += f) {
      for (int ox = -reach; ox <= reach; ox += f) {
        double bound = 0.0;
        for (const auto& c : cells[a]) bound += block.At(c.x() + ox, c.y() + oy);
        coarse.emplace_back(bound, a, ox, oy);
      }
    }
  }
  const size_t keep = std::min<size_t>(coarse.size(), o.num_coarse_kept);
  std::partial_sort(coarse.begin(), coarse.begin() + keep, coarse.end(),
                    [](const Coarse& l, const Coarse& r) { return l > r; });
  std::vector<std::tuple<double, int, int, int>> refined;  // (score, a, x, y)
  for (size_t k = 0; k < keep; ++k) {
    const auto [bound, a, ox, oy] = coarse[k];
    double best = -1.0;
    int bx = ox, by = oy;
    for (int dy = 0; dy < f; ++dy) {
      for (int dx = 0; dx < f; ++dx) {
        double score = 0.0;
        for (const auto& c : cells[a]) score += fine.At(c.x() + ox + dx, c.y() + oy + dy);
        if (score > best) {
          best = score;
          bx = ox + dx;
          by = oy + dy;
        }
      }
    }
    refined.emplace_back(best, a, bx, by);
  }
  std::sort(refined.begin(), refined.end(), [](const auto& l, const auto& r) { return l > r; });
  for (const auto& [score, a, x, y] : refined) {
    bool duplicate = false;
    const double theta = guess.theta() + (a - num_angles / 2) * o.angular_step_rad;
    const Se2 pose(guess.translation() + fine.res * Eigen::Vector2d(x, y), theta);
    for (const auto& m : out) {
      if ((m.target_from_source.translation() - pose.translation()).norm() <= 2.0 * f * fine.res &&
          std::abs(NormalizeAngle(m.target_from_source.theta() - theta)) <=
              2.0 * o.angular_step_rad) {
        duplicate = true;
      }
    }
    if (duplicate) continue;
    out.push_back({pose, score / n});
    if (static_cast<int>(out.size()) >= o.num_results) break;
  }
  return out;
}

}  // namespace rs
