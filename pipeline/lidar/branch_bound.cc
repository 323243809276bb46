#include "pipeline/lidar/branch_bound.h"

#include <algorithm>
#include <cmath>

namespace rs {

void BranchBoundOptions::Visit(FieldVisitor& v) {
  v.Field("linear_window_m", &linear_window_m,
          "translation search half-width around the estimate (m)");
  v.Field("angular_window_rad", &angular_window_rad,
          "rotation search half-width around the estimate (rad); pi = every heading");
  v.Field("angular_step_rad", &angular_step_rad, "rotation step (rad)");
  v.Field("resolution_m", &resolution_m, "likelihood grid cell and finest translation step (m)");
  v.Field("sigma_m", &sigma_m, "likelihood standard deviation around submap points (m)");
  v.Field("depth", &depth, "precomputed grids 0 .. depth (coarsest block 2^depth cells)");
  v.Field("max_source_points", &max_source_points, "source points used (uniform stride)");
  v.Field("min_score", &min_score, "poses scoring below this mean likelihood are not returned");
}

void BranchBoundOptions::Check() const {
  Require(linear_window_m >= 0.0, "linear_window_m", "must be >= 0");
  Require(angular_window_rad >= 0.0 && angular_window_rad <= kPi, "angular_window_rad",
          "must be in [0, pi]");
  Require(angular_step_rad > 0.0, "angular_step_rad", "must be > 0");
  Require(resolution_m > 0.0, "resolution_m", "must be > 0");
  Require(sigma_m > 0.0, "sigma_m", "must be > 0");
  Require(depth >= 0 && depth <= 10, "depth", "must be in [0, 10]");
  Require(max_source_points >= 3, "max_source_points", "must be >= 3");
  Require(min_score >= 0.0 && min_score < 1.0, "min_score", "must be in [0, 1)");
}

BranchBoundSubmap::BranchBoundSubmap(const std::vector<Eigen::Vector2d>& points,
                                     const BranchBoundOptions& options)
    : options_(options), origin_(Eigen::Vector2d::Zero()) {
  grids_.resize(options.depth + 1);
  if (points.empty()) return;
  const double res = options.resolution_m;
  Eigen::Vector2d lo = points.front(), hi = points.front();
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Blocks start at their lower-left cell: pad the low side by the coarsest block, so a block
  // starting left of or below the points still has its maximum stored.
  const double margin = 3.0 * options.sigma_m + res;
  const double pad = margin + res * (1 << options.depth);
  origin_ = lo - Eigen::Vector2d::Constant(pad);
  Grid& fine = grids_[0];
  fine.cols = static_cast<int>(std::ceil((hi.x() - origin_.x() + margin) / res)) + 1;
  fine.rows = static_cast<int>(std::ceil((hi.y() - origin_.y() + margin) / res)) + 1;
  fine.v.assign(static_cast<size_t>(fine.cols) * fine.rows, 0.0f);
  const int reach = static_cast<int>(std::ceil(3.0 * options.sigma_m / res));
  const double inv_two_var = 1.0 / (2.0 * options.sigma_m * options.sigma_m);
  for (const auto& p : points) {
    const int cx = static_cast<int>(std::floor((p.x() - origin_.x()) / res));
    const int cy = static_cast<int>(std::floor((p.y() - origin_.y()) / res));
    for (int y = std::max(0, cy - reach); y <= std::min(fine.rows - 1, cy + reach); ++y) {
      for (int x = std::max(0, cx - reach); x <= std::min(fine.cols - 1, cx + reach); ++x) {
        const Eigen::Vector2d centre = origin_ + res * Eigen::Vector2d(x + 0.5, y + 0.5);
        const float val = static_cast<float>(std::exp(-(centre - p).squaredNorm() * inv_two_var));
        float& cell = fine.v[static_cast<size_t>(y) * fine.cols + x];
        cell = std::max(cell, val);
      }
    }
  }
  // Eq. 14 by doubling: the max over a 2^h block is the max of four 2^(h-1) blocks.
  for (int h = 1; h <= options.depth; ++h) {
    const Grid& prev = grids_[h - 1];
    Grid& g = grids_[h];
    g = prev;
    const int s = 1 << (h - 1);
    for (int y = 0; y < g.rows; ++y) {
      for (int x = 0; x < g.cols; ++x) {
        g.v[static_cast<size_t>(y) * g.cols + x] =
            std::max({prev.At(x, y), prev.At(x + s, y), prev.At(x, y + s), prev.At(x + s, y + s)});
      }
    }
  }
}

namespace {

// The source points used: a uniform stride down to at most max_points.
std::vector<Eigen::Vector2d> Subsample(const std::vector<Eigen::Vector2d>& source, int max_points) {
  std::vector<Eigen::Vector2d> src;
  const double stride = std::max(1.0, static_cast<double>(source.size()) / max_points);
  for (double i = 0; i < source.size(); i += stride) src.push_back(source[static_cast<size_t>(i)]);
  return src;
}

// Angles searched, 2 half + 1 steps around the guess; with a full turn the last one, which
// coincides with the first, is dropped.
int NumAngles(int half_angles, double step_rad) {
  return 2 * half_angles + 1 - (2 * half_angles * step_rad >= 2.0 * kPi - 0.5 * step_rad ? 1 : 0);
}

}  // namespace

// The state of one Match: the discretised source per angle and Algorithm 3's best so far.
struct BranchBoundSubmap::Search {
  struct Node {
    int angle = 0, ox = 0, oy = 0;  // Angle index and translation offset (cells).
    double score = 0.0;
  };
  const BranchBoundSubmap& map;
  std::vector<std::vector<Eigen::Vector2i>> cells;  // Source cells per angle (Eq. 11).
  double num_points = 0.0;
  int reach = 0;  // Translation window (cells).
  int nodes = 0;
  Node best;
  double best_score = 0.0;
  bool found = false;

  // Bound (h > 0) or score (h = 0) of node c: the mean of grid h over its source cells.
  double Score(int h, const Node& c) {
    ++nodes;
    const Grid& g = map.grids_[h];
    double s = 0.0;
    for (const auto& p : cells[c.angle]) s += g.At(p.x() + c.ox, p.y() + c.oy);
    return s / num_points;
  }

  // Algorithm 3, depth first: children in descending bound, pruned below the best so far.
  void Descend(int h, std::vector<Node> nodes_h) {
    std::sort(nodes_h.begin(), nodes_h.end(),
              [](const Node& l, const Node& r) { return l.score > r.score; });
    for (const Node& c : nodes_h) {
      if (c.score <= best_score) break;
      if (h == 0) {
        best = c;
        best_score = c.score;
        found = true;
        continue;
      }
      const int s = 1 << (h - 1);
      std::vector<Node> children;
      for (int dy = 0; dy <= s; dy += s) {
        for (int dx = 0; dx <= s; dx += s) {
          Node child{c.angle, c.ox + dx, c.oy + dy, 0.0};
          if (child.ox > reach || child.oy > reach) continue;
          child.score = Score(h - 1, child);
          children.push_back(child);
        }
      }
      Descend(h - 1, std::move(children));
    }
  }

  // The coarsest level: every angle, translations in 2^depth blocks over the window.
  std::vector<Node> Roots(int depth) {
    const int step = 1 << depth;
    std::vector<Node> roots;
    for (int a = 0; a < static_cast<int>(cells.size()); ++a) {
      for (int oy = -reach; oy <= reach; oy += step) {
        for (int ox = -reach; ox <= reach; ox += step) {
          Node c{a, ox, oy, 0.0};
          c.score = Score(depth, c);
          roots.push_back(c);
        }
      }
    }
    return roots;
  }
};

std::optional<BranchBoundMatch> BranchBoundSubmap::Match(const std::vector<Eigen::Vector2d>& source,
                                                         const Se2& guess) const {
  if (source.empty() || grids_[0].v.empty()) return std::nullopt;
  const BranchBoundOptions& o = options_;
  const double res = o.resolution_m;
  const std::vector<Eigen::Vector2d> src = Subsample(source, o.max_source_points);
  const int half_angles = static_cast<int>(std::floor(o.angular_window_rad / o.angular_step_rad));
  Search search{*this, {}, static_cast<double>(src.size()), 0, 0, {}};
  search.cells.resize(NumAngles(half_angles, o.angular_step_rad));
  // Discretised source cells per angle, translation offsets applied in cells (Eq. 11).
  for (size_t a = 0; a < search.cells.size(); ++a) {
    const Se2 rotated(guess.translation(),
                      guess.theta() + (static_cast<int>(a) - half_angles) * o.angular_step_rad);
    search.cells[a].reserve(src.size());
    for (const auto& p : src) {
      const Eigen::Vector2d q = (rotated * p - origin_) / res;
      search.cells[a].emplace_back(static_cast<int>(std::floor(q.x())),
                                   static_cast<int>(std::floor(q.y())));
    }
  }
  search.reach = static_cast<int>(std::ceil(o.linear_window_m / res));
  search.best_score = o.min_score;
  search.Descend(o.depth, search.Roots(o.depth));
  if (!search.found) return std::nullopt;
  const Search::Node& best = search.best;
  BranchBoundMatch m;
  m.target_from_source =
      Se2(guess.translation() + res * Eigen::Vector2d(best.ox, best.oy),
          NormalizeAngle(guess.theta() + (best.angle - half_angles) * o.angular_step_rad));
  m.score = best.score;
  m.nodes = search.nodes;
  return m;
}

}  // namespace rs
