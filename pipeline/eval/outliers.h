// Outlier injection for robustness experiments (issue 9): adds false radio loop closures to a
// constraints file at a given rate, each labelled, so that a robust front- or back-end's
// rejection can be scored (precision and recall) against the labels and against the truth.
// Evaluation tooling only: no SLAM stage calls it.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"

namespace rs {

// Options of rs-inject-outliers (config section "inject_outliers").
struct InjectOutliersOptions {
  // Share of false closures in the output: n_false = round(rate / (1 - rate) * n_true).
  double rate = 0.2;
  int seed = 1;  // RNG seed (std::mt19937_64), >= 0
  // A false closure joins two closure endpoint times whose true positions lie more than this
  // far apart (m).
  double min_true_distance_m = 10.0;
  // Its measurement is copied from a real closure with similarity in [min, max] (the whole
  // input when none is in range), so it looks like a confident match.
  double min_similarity = 0.9;
  double max_similarity = 0.99;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// Name of the label attribute: 1 on injected closures (absent on the input's).
inline constexpr const char* kInjectedAttribute = "injected_outlier";

// The input distance closures followed by the injected ones. Endpoints are drawn uniformly
// from the input closures' endpoint times; pairs closer than min_true_distance_m in
// `ground_truth` (or outside it) are redrawn (up to 1000 tries per closure, then fewer are
// injected). Throws std::invalid_argument when the input has no distance closure and rate > 0.
std::vector<Constraint> InjectOutliers(const std::vector<Constraint>& closures,
                                       const Trajectory& ground_truth,
                                       const InjectOutliersOptions& options);

// Rejection scores of a robust method. `decisions`: constraints with the attributes
// "robust_weight" (rs-optimize --out-closures; weight < 0.5 = rejected) and optionally
// kInjectedAttribute. A closure is "false by truth" when its true endpoints lie more than
// false_distance_m apart.
struct RejectionScore {
  int num_closures = 0, num_rejected = 0;
  int num_injected = 0, injected_rejected = 0;        // Against the labels.
  int num_false_truth = 0, false_truth_rejected = 0;  // Against the true distance.
  double precision_labels = 0, recall_labels = 0;     // 1 when undefined (0 / 0).
  double precision_truth = 0, recall_truth = 0;
};
RejectionScore ScoreRejection(const std::vector<Constraint>& decisions,
                              const Trajectory& ground_truth, double false_distance_m);

}  // namespace rs
