#include "pipeline/radio/loops.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pipeline/core/error.h"
#include "pipeline/core/progress.h"
#include "pipeline/radio/similarity.h"

namespace rs::radio {

void RadioLoopOptions::Visit(FieldVisitor& v) {
  v.Field("min_travel_m", &min_travel_m,
          "candidates must be more than this far apart along the odometry path (m)");
  v.Field("min_travel_scope", &min_travel_scope,
          "session: min_travel_m only within a session (pairs across sessions always are "
          "candidates); campaign: for every pair");
  v.Field("min_similarity", &min_similarity, "candidates must have similarity above this");
  v.Field("thin_cluster_m", &thin_cluster_m,
          "keep the best partner per cluster of partners closer than this along the path (m); "
          "0 = off");
  v.Field("max_per_node", &max_per_node, "at most this many closures per fingerprint; 0 = off");
  VisitGroup(v, "consistency", "consistency pass over the accepted closures", &consistency);
}

void RadioLoopOptions::Check() const {
  Require(std::isfinite(min_travel_m) && min_travel_m >= 0.0, "min_travel_m", "must be >= 0");
  Require(min_travel_scope == "session" || min_travel_scope == "campaign", "min_travel_scope",
          "must be session or campaign");
  Require(min_similarity >= 0.0 && min_similarity < 1.0, "min_similarity", "must be in [0, 1)");
  Require(std::isfinite(thin_cluster_m) && thin_cluster_m >= 0.0, "thin_cluster_m", "must be >= 0");
  Require(max_per_node >= 0, "max_per_node", "must be >= 0");
  CheckGroup("consistency", consistency);
}

Constraint MakeRadioClosure(double t_i_s, double t_j_s, double similarity, int num_common,
                            double travel_separation_m, const RadioModel& model) {
  Constraint c;
  c.type = Constraint::Type::kDistance;
  c.t_i_s = t_i_s;
  c.t_j_s = t_j_s;
  c.distance_m = model.Mean(similarity);
  c.sigma_m = std::sqrt(model.Variance(similarity));
  c.source = TechnologyName(model.technology);
  c.attributes = {{"similarity", similarity},
                  {"model_mean_m", c.distance_m},
                  {"model_std_m", c.sigma_m},
                  {"num_common", static_cast<double>(num_common)},
                  {"travel_separation_m", travel_separation_m}};
  return c;
}

namespace {

// Applies both thinning rules to the pairs of one fingerprint i (sorted by j).
std::vector<SimilarPair> Thin(std::vector<SimilarPair> pairs, const std::vector<double>& travel_m,
                              const RadioLoopOptions& options) {
  if (options.thin_cluster_m > 0.0 && !pairs.empty()) {
    std::vector<SimilarPair> best;
    size_t start = 0;
    for (size_t k = 1; k <= pairs.size(); ++k) {
      if (k == pairs.size() ||
          travel_m[pairs[k].j] - travel_m[pairs[k - 1].j] >= options.thin_cluster_m) {
        auto it = std::max_element(pairs.begin() + start, pairs.begin() + k,
                                   [](const SimilarPair& a, const SimilarPair& b) {
                                     return a.similarity < b.similarity;  // First max wins.
                                   });
        best.push_back(*it);
        start = k;
      }
    }
    pairs = std::move(best);
  }
  if (options.max_per_node > 0 && static_cast<int>(pairs.size()) > options.max_per_node) {
    std::stable_sort(pairs.begin(), pairs.end(), [](const SimilarPair& a, const SimilarPair& b) {
      return a.similarity > b.similarity;
    });
    pairs.resize(options.max_per_node);
    std::sort(pairs.begin(), pairs.end(),
              [](const SimilarPair& a, const SimilarPair& b) { return a.j < b.j; });
  }
  return pairs;
}

}  // namespace

std::vector<Constraint> DetectRadioLoops(const FingerprintSet& set, const Trajectory& odometry,
                                         const RadioModel& model, const RadioLoopOptions& options,
                                         RadioLoopStats* stats,
                                         const std::vector<double>& segment_starts_s) {
  if (set.technology != model.technology) {
    throw std::invalid_argument("DetectRadioLoops: fingerprints and model differ in technology");
  }
  RadioLoopStats local;
  local.num_fingerprints = static_cast<int>(set.fingerprints.size());
  // Keep the fingerprints inside the odometry span, with their travelled distance.
  const auto located = LocateOnOdometry(set.fingerprints, odometry);
  std::vector<Fingerprint> fps;
  std::vector<double> travel_m;
  for (size_t n = 0; n < located.size(); ++n) {
    if (!located[n]) {
      ++local.num_outside_odometry;
      continue;
    }
    fps.push_back(set.fingerprints[n]);
    travel_m.push_back(located[n]->travelled_m);
  }
  // First fingerprint index of the session after fingerprint i's (fps are time-sorted).
  const auto next_session_begin = [&](int i) {
    const auto start =
        std::upper_bound(segment_starts_s.begin(), segment_starts_s.end(), fps[i].t_s);
    if (start == segment_starts_s.end() || options.min_travel_scope == "campaign") {
      return static_cast<int>(fps.size());
    }
    return static_cast<int>(
        std::lower_bound(fps.begin(), fps.end(), *start,
                         [](const Fingerprint& f, double t) { return f.t_s < t; }) -
        fps.begin());
  };
  const InvertedIndex index(fps);
  std::vector<double> scratch(fps.size(), 0.0);
  std::vector<Constraint> out;
  Progress progress("radio loops", fps.size());
  for (int i = 0; i < static_cast<int>(fps.size()); ++i) {
    // Travelled distance is non-decreasing: partners start at the first j beyond min_travel_m,
    // or at the first fingerprint of a later session if that comes first.
    const int far = static_cast<int>(
        std::upper_bound(travel_m.begin() + i, travel_m.end(), travel_m[i] + options.min_travel_m) -
        travel_m.begin());
    const int j_begin = std::min(far, next_session_begin(i));
    if (j_begin < static_cast<int>(fps.size())) {
      std::vector<SimilarPair> pairs = SimilarTo(fps, index, i, j_begin, options.min_similarity,
                                                 &scratch, &local.candidates_examined);
      local.above_similarity += static_cast<long long>(pairs.size());
      for (const SimilarPair& p : Thin(std::move(pairs), travel_m, options)) {
        out.push_back(MakeRadioClosure(fps[p.i].t_s, fps[p.j].t_s, p.similarity, p.num_common,
                                       travel_m[p.j] - travel_m[p.i], model));
      }
    }
    progress.Update(i + 1);
  }
  progress.Done();
  local.accepted = static_cast<long long>(out.size());
  if (stats != nullptr) *stats = local;
  return out;
}

std::string RadioLoopStatsJson(const RadioLoopStats& s) {
  std::ostringstream o;
  o << "{\"stats\":{\"num_fingerprints\":" << s.num_fingerprints
    << ",\"num_outside_odometry\":" << s.num_outside_odometry
    << ",\"candidates_examined\":" << s.candidates_examined
    << ",\"above_similarity\":" << s.above_similarity << ",\"accepted\":" << s.accepted << "}}";
  return o.str();
}

}  // namespace rs::radio
