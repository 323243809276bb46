// Global scan-to-submap search by branch and bound (Cartographer's fast correlative scan
// matcher, Hess et al., "Real-Time Loop Closure in 2D LIDAR SLAM", ICRA 2016, Sec. V):
// the submap (several keyframes assembled in one frame) becomes a likelihood grid; grids of
// block maxima over 2^h x 2^h cells (precomputed grids, Eq. 14) bound the score of every pose
// whose translation lies in a 2^h block (Eq. 12-13), so a depth-first search over
// (x, y, theta) prunes whole blocks whose bound is below the best score found (Algorithm 3).
// It finds the best pose in a window of metres and a full turn without a good estimate.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/se2.h"

namespace rs {

struct BranchBoundOptions {
  // Half-width of the translation window around the guess, in x and y (m).
  double linear_window_m = 8.0;
  // Half-width of the rotation window around the guess (rad); pi = every heading. A drifted
  // seed is off by degrees, not by a turn; every heading lets the symmetric corridors of
  // tests/lidar/ring_run.h alias (consistent wrong closures 10 m off, turned by pi or pi/2).
  double angular_window_rad = 0.5;
  // Rotation step (rad); Cartographer's Eq. 7 would give about 1 degree at 10 m range.
  double angular_step_rad = 0.02;
  // Likelihood grid cell and finest translation step (m).
  double resolution_m = 0.1;
  // Standard deviation of the likelihood around each submap point (m).
  double sigma_m = 0.1;
  // Precomputed grids: depths 0 .. depth, the coarsest with 2^depth-cell blocks.
  int depth = 6;
  // Source points used (uniform stride).
  int max_source_points = 150;
  // Only poses scoring at least this (mean likelihood of the source points, in [0, 1]) are
  // returned; it also prunes the search from the start (Cartographer's min_score).
  double min_score = 0.4;

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct BranchBoundMatch {
  Se2 target_from_source;
  double score = 0.0;  // Mean likelihood of the source points, in [0, 1].
  int nodes = 0;       // Search nodes scored (for the benchmark and the statistics).
};

// A submap prepared for repeated searches: the likelihood grid and its block-maximum grids.
class BranchBoundSubmap {
 public:
  BranchBoundSubmap(const std::vector<Eigen::Vector2d>& points, const BranchBoundOptions& options);

  // Best pose of `source` (points in its own frame) within the window around `guess`
  // (target_from_source), if one scores at least min_score.
  std::optional<BranchBoundMatch> Match(const std::vector<Eigen::Vector2d>& source,
                                        const Se2& guess) const;

 private:
  struct Grid {
    int cols = 0, rows = 0;
    std::vector<float> v;
    float At(int x, int y) const {
      return (x < 0 || y < 0 || x >= cols || y >= rows) ? 0.0f : v[y * cols + x];
    }
  };
  struct Search;  // One Match's search state (branch_bound.cc).
  BranchBoundOptions options_;
  Eigen::Vector2d origin_;   // World coordinates of cell (0, 0)'s lower-left corner.
  std::vector<Grid> grids_;  // grids_[h](x, y) = max of the fine grid over [x, x + 2^h)^2.
};

}  // namespace rs
