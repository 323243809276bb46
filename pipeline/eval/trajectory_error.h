// Trajectory error metrics as evo (github.com/MichaelGrupp/evo) computes them, in 2D:
//   * association: for every pose of the shorter trajectory, the nearest-in-time pose of the
//     longer one, kept when |dt| <= max_dt_s (evo's associate_trajectories);
//   * alignment: optional SE(2) Umeyama fit without scale of the estimate onto the reference;
//   * ATE: per matched pair the translation error ||t_ref - t_est|| (evo APE, translation part);
//   * RPE: relative pose error E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) over consecutive, non-overlapping
//     pairs (i, j) chosen on the estimate by a path length or frame delta (evo all_pairs=false);
//   * statistics rmse, mean, median, std (population, divide by n), min, max.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pipeline/core/align.h"  // AlignSe2, the SE(2) alignment of ComputeAte.
#include "pipeline/core/types.h"

namespace rs {

struct ErrorStats {
  int n = 0;
  double rmse = 0.0, mean = 0.0, median = 0.0, std = 0.0, min = 0.0, max = 0.0;
};

// Statistics of the values (all zero for an empty list).
ErrorStats ComputeErrorStats(std::vector<double> values);

// Matched index pairs, in the order of the shorter trajectory.
struct Association {
  std::vector<int> reference, estimate;
};
Association AssociateByTime(const Trajectory& reference, const Trajectory& estimate,
                            double max_dt_s);

struct AteResult {
  int num_matched = 0;
  Se2 reference_from_estimate;  // Identity without alignment.
  ErrorStats translation_m;
  ErrorStats rotation_rad;      // |wrap(theta_ref - theta_est)| after alignment.
  Trajectory aligned_estimate;  // The matched estimate poses after alignment.
};

// align: "none" or "se2". Throws std::invalid_argument for another value.
AteResult ComputeAte(const Trajectory& reference, const Trajectory& estimate, double max_dt_s,
                     const std::string& align);

struct RpeResult {
  int num_pairs = 0;
  ErrorStats translation_m;
  ErrorStats rotation_rad;
};

// delta_unit: "m" (path length along the matched estimate) or "frames" (matched poses).
RpeResult ComputeRpe(const Trajectory& reference, const Trajectory& estimate, double max_dt_s,
                     double delta, const std::string& delta_unit);

// Per-session error of a multi-session campaign: the estimate (already aligned, e.g. by the
// whole campaign's ComputeAte) split into sessions by time (`session_starts_s`: start of each
// session after the first; `names` one per session or empty), each scored against the
// reference by the same association as ComputeAte.
struct SessionError {
  std::string name;
  int num_poses = 0;      // Estimate poses in the session.
  double length_m = 0.0;  // Path length of the estimate within the session.
  ErrorStats ate_m;       // Position error of its matched poses (n = 0: none matched).
};
std::vector<SessionError> SessionErrors(const Trajectory& reference, const Trajectory& aligned,
                                        const std::vector<double>& session_starts_s,
                                        const std::vector<std::string>& names, double max_dt_s);

// Sessions with matched poses (`scored`) and those of them whose mean error is <= within_m.
struct SessionShare {
  int scored = 0;
  int within = 0;
};
SessionShare ShareWithin(const std::vector<SessionError>& sessions, double within_m);

}  // namespace rs
