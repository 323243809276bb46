#include "pipeline/radio/loops.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pipeline/core/error.h"
#include "pipeline/core/progress.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/radio/place_index.h"
#include "pipeline/radio/similarity.h"

namespace rs::radio {

void RadioLoopOptions::Visit(FieldVisitor& v) {
  v.Field("min_travel_m", &min_travel_m,
          "candidates must be more than this far apart along the odometry path (m)");
  v.Field("min_travel_scope", &min_travel_scope,
          "session: min_travel_m only within a session (pairs across sessions always are "
          "candidates); campaign: for every pair");
  v.Field("session_end_snap_s", &session_end_snap_s,
          "a fingerprint this close (s) to a session's end, in the gap, is placed at that end");
  v.Field("min_similarity", &min_similarity, "candidates must have similarity above this");
  v.Field("thin_cluster_m", &thin_cluster_m,
          "keep the best partner per cluster of partners closer than this along the path (m); "
          "0 = off");
  v.Field("max_per_node", &max_per_node, "at most this many closures per fingerprint; 0 = off");
  v.Field("max_model_sigma_m", &max_model_sigma_m,
          "closures only where the model's sd(d|s) is at most this (m); 0 = off");
  v.Field("likelihood", &likelihood,
          "closure likelihood: gaussian (about mu(d|s)) | within (at most a quantile apart)");
  v.Field("within_quantile", &within_quantile,
          "quantile level of d|s bounding a within closure, in (0, 1)");
  v.Field("place_similarity", &place_similarity,
          "place search: members of a place have at least this similarity to its first "
          "fingerprint; 0 = off (every pair sharing a transmitter is examined)");
  v.Field("max_anchors_per_place", &max_anchors_per_place,
          "place search: the first this many fingerprints of a place are anchors; every pair "
          "examined has an anchor");
  v.Field("max_per_place_pair", &max_per_place_pair,
          "place search: at most this many closures between the same two places (the most "
          "similar); 0 = off");
  VisitGroup(v, "consistency", "consistency pass over the accepted closures", &consistency);
  VisitGroup(v, "merge", "closures between the same two stretches merged into one", &merge);
}

void RadioLoopOptions::Check() const {
  Require(std::isfinite(min_travel_m) && min_travel_m >= 0.0, "min_travel_m", "must be >= 0");
  Require(min_travel_scope == "session" || min_travel_scope == "campaign", "min_travel_scope",
          "must be session or campaign");
  Require(std::isfinite(session_end_snap_s) && session_end_snap_s >= 0.0, "session_end_snap_s",
          "must be >= 0");
  Require(min_similarity >= 0.0 && min_similarity < 1.0, "min_similarity", "must be in [0, 1)");
  Require(std::isfinite(thin_cluster_m) && thin_cluster_m >= 0.0, "thin_cluster_m", "must be >= 0");
  Require(max_per_node >= 0, "max_per_node", "must be >= 0");
  Require(std::isfinite(max_model_sigma_m) && max_model_sigma_m >= 0.0, "max_model_sigma_m",
          "must be >= 0");
  DistanceForm form;
  Require(ParseDistanceForm(likelihood, &form), "likelihood", "must be gaussian or within");
  Require(within_quantile > 0.0 && within_quantile < 1.0, "within_quantile", "must be in (0, 1)");
  Require(place_similarity >= 0.0 && place_similarity < 1.0, "place_similarity",
          "must be in [0, 1)");
  Require(max_anchors_per_place >= 1, "max_anchors_per_place", "must be >= 1");
  Require(max_per_place_pair >= 0, "max_per_place_pair", "must be >= 0");
  Require(max_per_place_pair == 0 || place_similarity > 0.0, "max_per_place_pair",
          "needs the place search (place_similarity > 0)");
  CheckGroup("consistency", consistency);
  CheckGroup("merge", merge);
}

Constraint MakeRadioClosure(double t_i_s, double t_j_s, double similarity, int num_common,
                            double travel_separation_m, const RadioModel& model,
                            const RadioLoopOptions& options) {
  Constraint c;
  c.type = Constraint::Type::kDistance;
  c.t_i_s = t_i_s;
  c.t_j_s = t_j_s;
  const double mean_m = model.Mean(similarity);
  c.sigma_m = std::sqrt(model.Variance(similarity));
  c.distance_m = mean_m;
  c.source = TechnologyName(model.technology);
  c.attributes = {{"similarity", similarity},
                  {"model_mean_m", mean_m},
                  {"model_std_m", c.sigma_m},
                  {"num_common", static_cast<double>(num_common)},
                  {"travel_separation_m", travel_separation_m}};
  // The bound of the within likelihood, recorded whenever the model has quantiles (a v2
  // model), so that a later graph may take a gaussian closure as a within one (rs-optimize
  // optimize_fused.within_sources: the LTE closures of the fused WiFi+LTE graph).
  if (!model.quantile_levels.empty()) {
    c.attributes.emplace_back("model_quantile_m",
                              model.Quantile(similarity, options.within_quantile));
  }
  if (options.likelihood == "within") {
    c.form = DistanceForm::kWithin;
    c.distance_m = model.Quantile(similarity, options.within_quantile);
  }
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

// The partners of fingerprint i found by the place search, sorted by j: anchors j (j > i when i
// is an anchor itself, either side otherwise) beyond min_travel_m with similarity above
// min_similarity. Each pair with an anchor is examined once, by the query of its non-anchor or,
// for two anchors, of the earlier one.
std::vector<SimilarPair> PlacePartners(const std::vector<Fingerprint>& fps,
                                       const std::vector<double>& travel_m,
                                       const PlaceIndex& places, int i,
                                       const RadioLoopOptions& options, long long* examined) {
  std::vector<SimilarPair> out;
  const bool anchor = places.IsAnchor(i);
  for (int j : places.CandidateAnchors(i)) {
    if (anchor && j < i) continue;
    const int lo = std::min(i, j), hi = std::max(i, j);
    if (!(travel_m[hi] > travel_m[lo] + options.min_travel_m)) continue;
    ++*examined;
    SimilarPair pair{i, j, 0.0, 0};
    pair.similarity = Similarity(fps[i], fps[j], &pair.num_common);
    if (pair.similarity > options.min_similarity) out.push_back(pair);
  }
  return out;
}

// Keeps at most max_per_pair closures per unordered pair of places (place[k] is the pair of
// closure k's ends): the most similar, the earlier closure on ties; the order of `closures` is
// kept. Returns the number dropped.
long long BoundPerPlacePair(std::vector<Constraint>* closures,
                            const std::vector<std::pair<int, int>>& places,
                            const std::vector<double>& similarity, int max_per_pair) {
  std::vector<size_t> order(closures->size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return places[a] != places[b] ? places[a] < places[b] : similarity[a] > similarity[b];
  });
  std::vector<bool> keep(order.size(), false);
  int run = 0;
  for (size_t r = 0; r < order.size(); ++r) {
    run = r > 0 && places[order[r]] == places[order[r - 1]] ? run + 1 : 0;
    keep[order[r]] = run < max_per_pair;
  }
  std::vector<Constraint> kept;
  for (size_t k = 0; k < closures->size(); ++k) {
    if (keep[k]) kept.push_back(std::move((*closures)[k]));
  }
  const long long dropped = static_cast<long long>(closures->size() - kept.size());
  *closures = std::move(kept);
  return dropped;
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
  const auto located =
      LocateOnOdometry(set.fingerprints, odometry, segment_starts_s, options.session_end_snap_s);
  std::vector<Fingerprint> fps;
  std::vector<double> travel_m;
  for (size_t n = 0; n < located.size(); ++n) {
    if (!located[n]) {
      ++local.num_outside_odometry;
      continue;
    }
    fps.push_back(set.fingerprints[n]);
    fps.back().t_s = located[n]->t_s;  // Moved onto a session's end pose when snapped.
    travel_m.push_back(located[n]->travelled_m);
  }
  // The search coordinate: travelled distance, plus (min_travel_scope "session") a jump larger
  // than min_travel_m and thin_cluster_m at every session start, so min_travel_m applies only
  // within a session (pairs in different sessions are always candidates) and thinning never
  // clusters across sessions. Closures record the true travelled separation.
  const double session_jump_m = options.min_travel_scope == "session"
                                    ? options.min_travel_m + options.thin_cluster_m + 1.0
                                    : 0.0;
  std::vector<double> search_m(travel_m);
  for (size_t n = 0; n < fps.size(); ++n) {
    search_m[n] += session_jump_m * SessionOf(segment_starts_s, fps[n].t_s);
  }
  std::vector<Constraint> out;
  // Per closure in out: its ends' places (smaller first; place search only) and similarity.
  std::vector<std::pair<int, int>> out_places;
  std::vector<double> out_similarity;
  const PlaceIndex* place_index = nullptr;
  // Thins the partners of one fingerprint and appends their closures (earlier node first).
  auto emit = [&](std::vector<SimilarPair> pairs) {
    local.above_similarity += static_cast<long long>(pairs.size());
    for (const SimilarPair& p : Thin(std::move(pairs), search_m, options)) {
      const int lo = std::min(p.i, p.j), hi = std::max(p.i, p.j);
      Constraint c = MakeRadioClosure(fps[lo].t_s, fps[hi].t_s, p.similarity, p.num_common,
                                      travel_m[hi] - travel_m[lo], model, options);
      if (options.max_model_sigma_m > 0.0 && c.sigma_m > options.max_model_sigma_m) {
        ++local.too_broad;
        continue;
      }
      out.push_back(std::move(c));
      if (place_index != nullptr) {
        const int a = place_index->PlaceOf(lo), b = place_index->PlaceOf(hi);
        out_places.emplace_back(std::min(a, b), std::max(a, b));
        out_similarity.push_back(p.similarity);
      }
    }
  };
  Progress progress("radio loops", fps.size());
  if (options.place_similarity > 0.0) {
    const PlaceIndex places(fps, options.place_similarity, options.max_anchors_per_place,
                            options.min_similarity);
    local.num_places = places.num_places();
    local.num_anchors = places.num_anchors();
    place_index = &places;
    for (int i = 0; i < static_cast<int>(fps.size()); ++i) {
      emit(PlacePartners(fps, search_m, places, i, options, &local.candidates_examined));
      progress.Update(i + 1);
    }
    place_index = nullptr;
    if (options.max_per_place_pair > 0) {
      local.place_pair_dropped =
          BoundPerPlacePair(&out, out_places, out_similarity, options.max_per_place_pair);
    }
  } else {
    const InvertedIndex index(fps);
    std::vector<double> scratch(fps.size(), 0.0);
    for (int i = 0; i < static_cast<int>(fps.size()); ++i) {
      // The search coordinate is non-decreasing: partners start at the first j beyond
      // min_travel_m (the first fingerprint of a later session at the latest).
      const int j_begin = static_cast<int>(std::upper_bound(search_m.begin() + i, search_m.end(),
                                                            search_m[i] + options.min_travel_m) -
                                           search_m.begin());
      if (j_begin < static_cast<int>(fps.size())) {
        emit(SimilarTo(fps, index, i, j_begin, options.min_similarity, &scratch,
                       &local.candidates_examined));
      }
      progress.Update(i + 1);
    }
  }
  progress.Done();
  local.accepted = static_cast<long long>(out.size());
  if (stats != nullptr) *stats = local;
  return out;
}

std::string RadioLoopStatsJson(const RadioLoopStats& s) {
  std::ostringstream o;
  o << "{\"stats\":{\"num_fingerprints\":" << s.num_fingerprints
    << ",\"num_outside_odometry\":" << s.num_outside_odometry << ",\"num_places\":" << s.num_places
    << ",\"num_anchors\":" << s.num_anchors << ",\"candidates_examined\":" << s.candidates_examined
    << ",\"above_similarity\":" << s.above_similarity << ",\"too_broad\":" << s.too_broad
    << ",\"accepted\":" << s.accepted << ",\"place_pair_dropped\":" << s.place_pair_dropped << "}}";
  return o.str();
}

}  // namespace rs::radio
