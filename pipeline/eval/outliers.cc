#include "pipeline/eval/outliers.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"

namespace rs {

void InjectOutliersOptions::Visit(FieldVisitor& v) {
  v.Field("rate", &rate, "share of false closures in the output, in [0, 0.9]");
  v.Field("seed", &seed, "RNG seed (>= 0)");
  v.Field("min_true_distance_m", &min_true_distance_m,
          "false closures join places more than this far apart in truth (m)");
  v.Field("min_similarity", &min_similarity, "copied closures' similarity at least this");
  v.Field("max_similarity", &max_similarity, "copied closures' similarity at most this");
}

void InjectOutliersOptions::Check() const {
  Require(seed >= 0, "seed", "must be >= 0");
  Require(rate >= 0.0 && rate <= 0.9, "rate", "must be in [0, 0.9]");
  Require(std::isfinite(min_true_distance_m) && min_true_distance_m >= 0.0, "min_true_distance_m",
          "must be >= 0");
  Require(min_similarity >= 0.0 && min_similarity <= max_similarity && max_similarity <= 1.0,
          "min_similarity", "need 0 <= min_similarity <= max_similarity <= 1");
}

namespace {

double Attribute(const Constraint& c, const std::string& name, double fallback) {
  const double* value = FindAttribute(c, name);
  return value != nullptr ? *value : fallback;
}

}  // namespace

std::vector<Constraint> InjectOutliers(const std::vector<Constraint>& closures,
                                       const Trajectory& ground_truth,
                                       const InjectOutliersOptions& options) {
  std::vector<const Constraint*> templates, in_range;
  std::vector<double> times;
  for (const Constraint& c : closures) {
    if (c.type != Constraint::Type::kDistance) continue;
    templates.push_back(&c);
    const double s = Attribute(c, "similarity", -1.0);
    if (s >= options.min_similarity && s <= options.max_similarity) in_range.push_back(&c);
    times.push_back(c.t_i_s);
    times.push_back(c.t_j_s);
  }
  std::vector<Constraint> out = closures;
  if (options.rate <= 0.0) return out;
  if (templates.empty()) {
    throw std::invalid_argument("InjectOutliers: the input has no distance closure to copy");
  }
  if (!in_range.empty()) templates = in_range;
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  const int n_false = static_cast<int>(
      std::lround(options.rate / (1.0 - options.rate) * static_cast<double>(closures.size())));
  std::mt19937_64 rng(static_cast<std::uint64_t>(options.seed));
  std::uniform_int_distribution<size_t> pick_time(0, times.size() - 1);
  std::uniform_int_distribution<size_t> pick_template(0, templates.size() - 1);
  for (int n = 0; n < n_false; ++n) {
    for (int attempt = 0; attempt < 1000; ++attempt) {
      double a = times[pick_time(rng)], b = times[pick_time(rng)];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      const auto pa = InterpolateAt(ground_truth, a), pb = InterpolateAt(ground_truth, b);
      if (!pa || !pb) continue;
      if ((pa->translation() - pb->translation()).norm() <= options.min_true_distance_m) continue;
      Constraint c = *templates[pick_template(rng)];
      c.t_i_s = a;
      c.t_j_s = b;
      c.attributes.emplace_back(kInjectedAttribute, 1.0);
      out.push_back(std::move(c));
      break;
    }
  }
  return out;
}

RejectionScore ScoreRejection(const std::vector<Constraint>& decisions,
                              const Trajectory& ground_truth, double false_distance_m) {
  RejectionScore s;
  for (const Constraint& c : decisions) {
    if (c.type != Constraint::Type::kDistance) continue;
    ++s.num_closures;
    const bool rejected = RejectedBySolve(c);
    const bool injected = Attribute(c, kInjectedAttribute, 0.0) > 0.5;
    const auto pa = InterpolateAt(ground_truth, c.t_i_s), pb = InterpolateAt(ground_truth, c.t_j_s);
    const bool false_truth =
        pa && pb && (pa->translation() - pb->translation()).norm() > false_distance_m;
    s.num_rejected += rejected;
    s.num_injected += injected;
    s.injected_rejected += injected && rejected;
    s.num_false_truth += false_truth;
    s.false_truth_rejected += false_truth && rejected;
  }
  auto ratio = [](int a, int b) { return b == 0 ? 1.0 : static_cast<double>(a) / b; };
  s.precision_labels = ratio(s.injected_rejected, s.num_rejected);
  s.recall_labels = ratio(s.injected_rejected, s.num_injected);
  s.precision_truth = ratio(s.false_truth_rejected, s.num_rejected);
  s.recall_truth = ratio(s.false_truth_rejected, s.num_false_truth);
  return s;
}

}  // namespace rs
