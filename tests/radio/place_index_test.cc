#include "pipeline/radio/place_index.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "pipeline/core/trajectory.h"
#include "pipeline/radio/loops.h"
#include "pipeline/radio/similarity.h"
#include "synthetic_world.h"

namespace rs::radio {
namespace {

// Fingerprints of a synthetic world with `loops` rounds of the rectangle (1 m apart).
FingerprintSet WorldFingerprints(int loops, unsigned seed, Trajectory* truth) {
  const SyntheticWorld w = MakeSyntheticWorld(loops, 40, 3.0, seed);
  FingerprintOptions o;
  o.merge_window_s = 0.5;
  *truth = w.ground_truth;
  return BuildFingerprints(w.scans, Technology::kWifi, o);
}

RadioModel SimpleModel() {
  RadioModel m;
  m.lookup = {{0.0, 10, 12.0, 9.0, {}}, {1.0, 10, 2.0, 1.0, {}}};
  return m;
}

TEST(PlaceIndex, CandidatesContainEveryAnchorAboveThreshold) {
  Trajectory truth;
  const FingerprintSet set = WorldFingerprints(3, 7, &truth);
  const auto& f = set.fingerprints;
  ASSERT_GT(f.size(), 300u);
  for (double place_similarity : {0.8, 0.95, 0.99}) {
    const PlaceIndex places(f, place_similarity, 5, 0.9);
    EXPECT_GT(places.num_places(), 1);
    EXPECT_LT(places.num_places(), static_cast<int>(f.size()));
    long long above = 0, returned = 0;
    for (int i = 0; i < static_cast<int>(f.size()); i += 7) {
      const std::vector<int> c = places.CandidateAnchors(i);
      EXPECT_TRUE(std::is_sorted(c.begin(), c.end()));
      returned += static_cast<long long>(c.size());
      for (int j = 0; j < static_cast<int>(f.size()); ++j) {
        if (j == i || !places.IsAnchor(j) || !(Similarity(f[i], f[j]) > 0.9)) continue;
        ++above;
        EXPECT_TRUE(std::binary_search(c.begin(), c.end(), j))
            << "i " << i << " j " << j << " place_similarity " << place_similarity;
      }
      for (int j : c) EXPECT_TRUE(places.IsAnchor(j));
    }
    EXPECT_GT(above, 100);
    // The bounds prune: far fewer candidates than anchors times queries.
    EXPECT_LT(returned, static_cast<long long>(places.num_anchors()) * (f.size() / 7) / 2);
  }
}

TEST(PlaceIndex, MembersAreCloseToTheirLeaderAndAnchorsBounded) {
  Trajectory truth;
  const FingerprintSet set = WorldFingerprints(4, 9, &truth);
  const auto& f = set.fingerprints;
  const PlaceIndex places(f, 0.95, 3, 0.9);
  std::map<int, int> anchors, first;
  for (int n = 0; n < static_cast<int>(f.size()); ++n) {
    const int p = places.PlaceOf(n);
    if (!first.count(p)) first[p] = n;  // The leader is the place's first fingerprint.
    EXPECT_GE(Similarity(f[n], f[first[p]]), 0.95 - 1e-12);
    anchors[p] += places.IsAnchor(n);
  }
  EXPECT_EQ(static_cast<int>(first.size()), places.num_places());
  int total = 0;
  for (const auto& [p, a] : anchors) {
    EXPECT_GE(a, 1);
    EXPECT_LE(a, 3);
    total += a;
  }
  EXPECT_EQ(total, places.num_anchors());
  EXPECT_LT(places.num_anchors(), static_cast<int>(f.size()));  // Revisits are not anchors.
}

TEST(PlaceSearch, ExactWhileNoPlaceIsFull) {
  Trajectory truth;
  const FingerprintSet set = WorldFingerprints(3, 42, &truth);
  const RadioModel model = SimpleModel();
  for (int thin : {0, 1}) {
    RadioLoopOptions o;
    o.min_travel_m = 30.0;
    o.thin_cluster_m = thin ? 5.0 : 0.0;
    o.max_per_node = thin ? 3 : 0;
    o.place_similarity = 0.0;
    RadioLoopStats s_off, s_on;
    const auto off = DetectRadioLoops(set, truth, model, o, &s_off);
    o.place_similarity = 0.95;
    o.max_anchors_per_place = 1000000;
    const auto on = DetectRadioLoops(set, truth, model, o, &s_on);
    ASSERT_GT(off.size(), 50u);
    ASSERT_EQ(on.size(), off.size());
    for (size_t k = 0; k < on.size(); ++k) {
      EXPECT_EQ(on[k].t_i_s, off[k].t_i_s);
      EXPECT_EQ(on[k].t_j_s, off[k].t_j_s);
      EXPECT_EQ(on[k].distance_m, off[k].distance_m);
      EXPECT_EQ(on[k].attributes, off[k].attributes);
    }
    EXPECT_EQ(s_on.above_similarity, s_off.above_similarity);
    EXPECT_EQ(s_on.num_anchors, s_on.num_fingerprints - s_on.num_outside_odometry);
    EXPECT_EQ(s_off.num_places, 0);
    EXPECT_GT(s_on.num_places, 0);
    EXPECT_LT(s_on.candidates_examined, s_off.candidates_examined);  // The bounds prune.
  }
}

TEST(PlaceSearch, WorkGrowsLinearlyWithRevisits) {
  // 8 and 32 rounds of the same rectangle (4x the fingerprints): the exhaustive search examines
  // ~16x the pairs; the place search's anchors grow far less than the fingerprints (new places
  // come only from noisy outliers, about 40 per doubling here), so its work grows about half as
  // fast, and its closures still join true neighbours.
  const RadioModel model = SimpleModel();
  RadioLoopOptions o;
  o.min_travel_m = 30.0;
  o.max_anchors_per_place = 3;
  long long examined[2], exhaustive[2];
  int anchors[2];
  size_t closures[2];
  int rounds[2] = {8, 32};
  for (int r = 0; r < 2; ++r) {
    Trajectory truth;
    const FingerprintSet set = WorldFingerprints(rounds[r], 5, &truth);
    RadioLoopStats s;
    o.place_similarity = 0.95;
    const auto loops = DetectRadioLoops(set, truth, model, o, &s);
    examined[r] = s.candidates_examined;
    anchors[r] = s.num_anchors;
    std::printf("%d rounds: %d fingerprints, %d places, %d anchors, %lld examined\n", rounds[r],
                s.num_fingerprints, s.num_places, s.num_anchors, s.candidates_examined);
    closures[r] = loops.size();
    for (const Constraint& l : loops) {
      const double d = (InterpolateAt(truth, l.t_i_s)->translation() -
                        InterpolateAt(truth, l.t_j_s)->translation())
                           .norm();
      EXPECT_LT(d, 15.0);
      EXPECT_LT(l.t_i_s, l.t_j_s);
    }
    o.place_similarity = 0.0;
    RadioLoopStats s_off;
    DetectRadioLoops(set, truth, model, o, &s_off);
    exhaustive[r] = s_off.candidates_examined;
  }
  const double place_growth = static_cast<double>(examined[1]) / examined[0];
  const double exhaustive_growth = static_cast<double>(exhaustive[1]) / exhaustive[0];
  std::printf("8 -> 32 rounds: place search examined %lld -> %lld (x%.1f), exhaustive x%.1f\n",
              examined[0], examined[1], place_growth, exhaustive_growth);
  EXPECT_GT(exhaustive_growth, 12.0);
  EXPECT_LT(place_growth, 0.6 * exhaustive_growth);
  EXPECT_LT(anchors[1], 2 * anchors[0]);
  // Closures grow with the fingerprints (at most max_per_node each), not with the pairs.
  EXPECT_GT(closures[1], 3 * closures[0]);
  EXPECT_LT(closures[1], 6 * closures[0]);
}

TEST(PlaceSearch, ClosuresPerPlacePairBounded) {
  // 16 rounds of the rectangle: without the bound the closures between two places grow with the
  // pass pairs; with max_per_place_pair k each place pair keeps at most k, the most similar ones,
  // a subset of the unbounded closures in the same order.
  Trajectory truth;
  const FingerprintSet set = WorldFingerprints(16, 5, &truth);
  const RadioModel model = SimpleModel();
  RadioLoopOptions o;
  o.min_travel_m = 30.0;
  o.max_anchors_per_place = 3;
  RadioLoopStats s_all, s_bound;
  const auto all = DetectRadioLoops(set, truth, model, o, &s_all);
  o.max_per_place_pair = 4;
  const auto bound = DetectRadioLoops(set, truth, model, o, &s_bound);
  const PlaceIndex places(set.fingerprints, o.place_similarity, o.max_anchors_per_place,
                          o.min_similarity);
  std::map<double, int> index_at;  // Fingerprint time -> index (all inside the odometry here).
  for (int n = 0; n < static_cast<int>(set.fingerprints.size()); ++n) {
    index_at[set.fingerprints[n].t_s] = n;
  }
  const auto place_pair = [&](const Constraint& c) {
    const int a = places.PlaceOf(index_at.at(c.t_i_s)), b = places.PlaceOf(index_at.at(c.t_j_s));
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  std::map<std::pair<int, int>, int> count_all, count_bound;
  for (const Constraint& c : all) ++count_all[place_pair(c)];
  for (const Constraint& c : bound) ++count_bound[place_pair(c)];
  int over = 0;
  for (const auto& [pair, n] : count_all) {
    over += n > 4;
    EXPECT_EQ(count_bound[pair], std::min(n, 4));
  }
  EXPECT_GT(over, 10);  // The bound binds on many pairs.
  EXPECT_EQ(s_bound.place_pair_dropped, static_cast<long long>(all.size() - bound.size()));
  EXPECT_EQ(s_bound.accepted, static_cast<long long>(bound.size()));
  EXPECT_EQ(s_all.place_pair_dropped, 0);
  EXPECT_LT(bound.size(), all.size() / 2);
  size_t k = 0;  // A subsequence of the unbounded closures.
  for (const Constraint& c : all) {
    if (k < bound.size() && c.t_i_s == bound[k].t_i_s && c.t_j_s == bound[k].t_j_s) ++k;
  }
  EXPECT_EQ(k, bound.size());
}

TEST(PlaceSearch, OptionsChecked) {
  RadioLoopOptions o;
  o.place_similarity = 1.0;
  EXPECT_ANY_THROW(o.Check());
  o.place_similarity = -0.1;
  EXPECT_ANY_THROW(o.Check());
  o.place_similarity = 0.0;
  EXPECT_NO_THROW(o.Check());
  o.max_anchors_per_place = 0;
  EXPECT_ANY_THROW(o.Check());
  o.max_anchors_per_place = 1;
  o.max_per_place_pair = -1;
  EXPECT_ANY_THROW(o.Check());
}

}  // namespace
}  // namespace rs::radio
