#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pipeline/radio/fingerprint.h"
#include "pipeline/radio/model.h"
#include "pipeline/radio/similarity.h"

namespace rs::radio {
namespace {

RadioScan Scan(double t_s, const std::string& device, std::vector<RssReading> readings,
               Technology tech = Technology::kWifi) {
  RadioScan s;
  s.t_s = t_s;
  s.device = device;
  s.technology = tech;
  s.readings = std::move(readings);
  return s;
}

FingerprintOptions NoMerge() {
  FingerprintOptions o;
  o.transform = "offset";  // The paper's transform, as the expected values assume.
  o.merge_window_s = 0.0;
  return o;
}

TEST(Similarity, HandComputedEq2) {
  // a: A -50, B -60, C -70 -> features 50, 40, 30. b: B -60, C -80, D -40 -> 40, 20, 60.
  const auto set = BuildFingerprints({Scan(0, "p", {{"A", -50}, {"B", -60}, {"C", -70}}),
                                      Scan(10, "p", {{"B", -60}, {"C", -80}, {"D", -40}})},
                                     Technology::kWifi, NoMerge());
  ASSERT_EQ(set.fingerprints.size(), 2u);
  const Fingerprint& a = set.fingerprints[0];
  const Fingerprint& b = set.fingerprints[1];
  int common = -1;
  const double s = Similarity(a, b, &common);
  EXPECT_EQ(common, 2);
  // Numerator over common B, C; norms over all transmitters of each fingerprint.
  const double expected = (40.0 * 40.0 + 30.0 * 20.0) / std::sqrt(5000.0 * 5600.0);
  EXPECT_NEAR(s, expected, 1e-12);
  EXPECT_NEAR(s, 0.415761, 1e-6);
  // Norms over the common transmitters only would give a larger value; make sure we did not.
  const double common_only = 2200.0 / std::sqrt((1600.0 + 900.0) * (1600.0 + 400.0));
  EXPECT_GT(common_only - s, 0.4);
  EXPECT_DOUBLE_EQ(Similarity(b, a), s);
  EXPECT_NEAR(Similarity(a, a), 1.0, 1e-12);
}

TEST(Similarity, DisjointIsZeroIdenticalIsOne) {
  const auto set = BuildFingerprints(
      {Scan(0, "p", {{"A", -50}, {"B", -70}}), Scan(5, "p", {{"C", -50}, {"D", -70}}),
       Scan(9, "p", {{"A", -50}, {"B", -70}})},
      Technology::kWifi, NoMerge());
  ASSERT_EQ(set.fingerprints.size(), 3u);
  int common = -1;
  EXPECT_EQ(Similarity(set.fingerprints[0], set.fingerprints[1], &common), 0.0);
  EXPECT_EQ(common, 0);
  EXPECT_NEAR(Similarity(set.fingerprints[0], set.fingerprints[2]), 1.0, 1e-12);
}

TEST(Similarity, Transforms) {
  EXPECT_DOUBLE_EQ(Feature(-30.0, FeatureTransform::kOffset, 100.0), 70.0);
  EXPECT_DOUBLE_EQ(Feature(-105.0, FeatureTransform::kOffset, 100.0), 0.0);
  EXPECT_NEAR(Feature(-40.0, FeatureTransform::kLinear, 100.0), 0.01, 1e-15);
  // Readings at or below the offset floor vanish from the fingerprint.
  const auto set = BuildFingerprints({Scan(0, "p", {{"A", -50}, {"B", -100}, {"C", -120}})},
                                     Technology::kWifi, NoMerge());
  ASSERT_EQ(set.fingerprints.size(), 1u);
  EXPECT_EQ(set.fingerprints[0].ids.size(), 1u);
  FingerprintOptions linear = NoMerge();
  linear.transform = "linear";
  const auto lin =
      BuildFingerprints({Scan(0, "p", {{"A", -40}, {"B", -60}})}, Technology::kWifi, linear);
  EXPECT_NEAR(lin.fingerprints[0].norm, std::sqrt(1e-4 + 1e-6), 1e-15);
}

TEST(Fingerprints, InterningIsSortedAndOrderIndependent) {
  std::vector<RadioScan> scans = {Scan(0, "p", {{"zz", -50}, {"aa", -60}}),
                                  Scan(3, "q", {{"mm", -55}, {"aa", -65}}),
                                  Scan(6, "p", {{"bb", -70}})};
  std::vector<RadioScan> shuffled = {scans[2], scans[0], scans[1]};
  const auto a = BuildFingerprints(scans, Technology::kWifi, NoMerge());
  const auto b = BuildFingerprints(shuffled, Technology::kWifi, NoMerge());
  EXPECT_EQ(a.transmitters.names, (std::vector<std::string>{"aa", "bb", "mm", "zz"}));
  EXPECT_EQ(a.transmitters.names, b.transmitters.names);
  EXPECT_EQ(a.transmitters.Find("mm"), 2);
  EXPECT_EQ(a.transmitters.Find("nope"), -1);
  ASSERT_EQ(a.fingerprints.size(), b.fingerprints.size());
  for (size_t k = 0; k < a.fingerprints.size(); ++k) {
    EXPECT_EQ(a.fingerprints[k].t_s, b.fingerprints[k].t_s);
    EXPECT_EQ(a.fingerprints[k].ids, b.fingerprints[k].ids);
    EXPECT_EQ(a.fingerprints[k].features, b.fingerprints[k].features);
    EXPECT_TRUE(std::is_sorted(a.fingerprints[k].ids.begin(), a.fingerprints[k].ids.end()));
  }
  EXPECT_EQ(a.fingerprints[0].ids, (std::vector<int>{0, 3}));
}

TEST(Fingerprints, MergeWindowAcrossDevicesPerTechnology) {
  const std::vector<RadioScan> scans = {
      Scan(0.0, "a", {{"X", -50}, {"Y", -70}}),
      Scan(1.0, "b", {{"X", -60}}),
      Scan(1.5, "b", {{"cell", -90}}, Technology::kLte),
      Scan(2.0, "a", {{"Z", -80}}),
      Scan(3.0, "b", {{"X", -40}}),
  };
  FingerprintOptions o;
  o.transform = "offset";  // The paper's transform, as the expected values assume.
  o.merge_window_s = 2.5;
  const auto mean = BuildFingerprints(scans, Technology::kWifi, o);
  ASSERT_EQ(mean.fingerprints.size(), 2u);  // {0, 1, 2} and {3}.
  EXPECT_EQ(mean.num_scans_used, 4);
  const Fingerprint& f0 = mean.fingerprints[0];
  EXPECT_EQ(f0.num_scans, 3);
  EXPECT_DOUBLE_EQ(f0.t_s, 1.0);  // Mean of 0, 1, 2.
  EXPECT_DOUBLE_EQ(mean.fingerprints[1].t_s, 3.0);
  ASSERT_EQ(f0.ids.size(), 3u);  // X, Y, Z; the LTE cell is not mixed in.
  EXPECT_DOUBLE_EQ(f0.rss_dbm[0], -55.0);
  EXPECT_DOUBLE_EQ(f0.features[0], 45.0);
  o.merge_rule = "max";
  const auto max = BuildFingerprints(scans, Technology::kWifi, o);
  EXPECT_DOUBLE_EQ(max.fingerprints[0].rss_dbm[0], -50.0);
  o.merge_window_s = 0.0;
  EXPECT_EQ(BuildFingerprints(scans, Technology::kWifi, o).fingerprints.size(), 4u);
  const auto lte = BuildFingerprints(scans, Technology::kLte, o);
  ASSERT_EQ(lte.fingerprints.size(), 1u);
  EXPECT_EQ(lte.transmitters.names, (std::vector<std::string>{"cell"}));
  o.min_transmitters = 2;
  const auto strict = BuildFingerprints(scans, Technology::kWifi, o);
  EXPECT_EQ(strict.fingerprints.size(), 1u);
  EXPECT_EQ(strict.num_dropped, 3);
}

TEST(Fingerprints, OptionsCheckNamesNestedKey) {
  TrainOptions o;
  o.fingerprint.transform = "offset";
  o.max_path_separation_m = 15.0;
  o.fingerprint.merge_rule = "median";
  try {
    o.Check();
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.key(), "fingerprint.merge_rule");
  }
  o = TrainOptions();
  o.bin_width = 0.0;
  EXPECT_THROW(o.Check(), OptionError);
  EXPECT_NO_THROW(TrainOptions().Check());
}

}  // namespace
}  // namespace rs::radio
