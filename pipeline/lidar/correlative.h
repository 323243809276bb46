// Coarse-to-fine correlative scan matching (in the spirit of Olson's real-time correlative
// matching): exhaustive search over a translation/rotation window on a smoothed likelihood
// grid of the target, with a block-max grid giving an upper bound for coarse steps.
// Used to seed ICP when the initial guess (e.g. the radio trajectory) is metres off.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/se2.h"

namespace rs {

struct CorrelativeOptions {
  // Half-width of the translation window around the guess, in x and y (m).
  double linear_window_m = 3.0;
  // Half-width of the rotation window around the guess (rad).
  double angular_window_rad = 0.5;
  // Rotation step (rad).
  double angular_step_rad = 0.03;
  // Likelihood grid cell and fine translation step (m).
  double resolution_m = 0.1;
  // Coarse translation step in fine cells.
  int coarse_factor = 4;
  // Standard deviation of the likelihood around each target point (m).
  double sigma_m = 0.1;
  // Source points used (uniform stride).
  int max_source_points = 200;
  // Coarse cells (best upper bounds over all angles) refined at the fine step.
  int num_coarse_kept = 24;
  // Distinct best poses returned (non-maximum suppressed).
  int num_results = 3;

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct CorrelativeMatch {
  Se2 target_from_source;
  double score = 0.0;  // Mean likelihood of the source points, in [0, 1].
};

// Best poses of the source (points in its own frame) against the target, best first.
std::vector<CorrelativeMatch> CorrelativeSearch(const std::vector<Eigen::Vector2d>& target,
                                                const std::vector<Eigen::Vector2d>& source,
                                                const Se2& guess,
                                                const CorrelativeOptions& options);

}  // namespace rs
