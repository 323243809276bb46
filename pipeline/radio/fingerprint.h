// Radio fingerprints: the raw scans of one technology merged over short time windows into
// sparse vectors over interned transmitter ids (paper Sec. III-A). WiFi and LTE are always
// handled separately: a fingerprint holds one technology only.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"

namespace rs::radio {

// How a reading in dBm becomes a vector component (the "feature") in Eq. 2.
//  - "offset": f = max(dBm + offset_dbm, 0), the paper's choice. Raw RSS values are negative and lie in a
//    narrow band (-30..-100 dBm), so cosine similarity of raw dBm vectors is ~1 for any two
//    fingerprints that share transmitters; shifting by the detection floor makes the strongest
//    transmitters dominate and the similarity spread over [0, 1].
//  - "linear": f = 10^(dBm / 20), the received field amplitude (square root of the power in mW).
//    Power in mW (10^(dBm/10)) would let the single strongest transmitter dominate completely;
//    amplitude is the usual compromise.
enum class FeatureTransform { kOffset, kLinear };
const char* FeatureTransformName(FeatureTransform transform);
bool ParseFeatureTransform(const std::string& name, FeatureTransform* transform);

// Options that define a fingerprint. They must be the same when a model is trained and when it
// is applied, so the model file records them and rs-radio-loops takes them from the model.
struct FingerprintOptions {
  // Scans (of any device) whose times lie within this window of the window's first scan are
  // merged into one fingerprint (s). 0 keeps every scan as its own fingerprint.
  double merge_window_s = 2.5;
  // Combination of a transmitter seen by several scans of a window, in dBm: "mean" (average of
  // the readings that saw it; scans that did not see it do not count) or "max".
  std::string merge_rule = "mean";
  // Feature transform: "offset" or "linear" (see FeatureTransform). "linear" is the default;
  // docs/results.md (`make results`) compares the defaults with the paper's offset settings.
  std::string transform = "linear";
  // Offset added to dBm by the "offset" transform (dB); readings at or below -offset_dbm vanish.
  double offset_dbm = 100.0;
  // The same for LTE RSRP (dB), whose range (-140..-44 dBm) lies lower than WiFi RSSI's.
  double lte_offset_dbm = 140.0;
  // Fingerprints with fewer transmitters (after the transform) are dropped.
  int min_transmitters = 1;

  void Visit(FieldVisitor& v);
  void Check() const;
  FeatureTransform feature_transform() const;
  // Offset of the "offset" transform for a technology.
  double OffsetFor(Technology tech) const {
    return tech == Technology::kLte ? lte_offset_dbm : offset_dbm;
  }
};

// Dense transmitter ids: the sorted list of distinct string ids; id k is names[k].
struct TransmitterTable {
  std::vector<std::string> names;
  // Id of `name`, or -1 when unknown (binary search).
  int Find(const std::string& name) const;
};

// One fingerprint: a sparse vector sorted by transmitter id.
struct Fingerprint {
  double t_s = 0.0;  // Mean time of the merged scans: the pose-graph node time.
  int num_scans = 0;
  std::vector<int> ids;          // Strictly increasing transmitter ids.
  std::vector<double> features;  // Feature of each id (> 0).
  std::vector<double> rss_dbm;   // Merged reading of each id (dBm).
  double norm = 0.0;             // Euclidean norm of `features` over all its transmitters.
};

struct FingerprintSet {
  Technology technology = Technology::kWifi;
  TransmitterTable transmitters;
  std::vector<Fingerprint> fingerprints;  // Sorted by time.
  int num_scans_used = 0;                 // Scans of the technology that were read.
  int num_dropped = 0;                    // Fingerprints dropped by min_transmitters.
};

// Feature of one reading.
double Feature(double rss_dbm, FeatureTransform transform, double offset_dbm);

// Interns the transmitters of `tech` scans (sorted names) and merges scans into fingerprints:
// scans are sorted by (time, device); a window starts at the first unassigned scan and takes
// every scan whose time is at most merge_window_s later.
FingerprintSet BuildFingerprints(const std::vector<RadioScan>& scans, Technology tech,
                                 const FingerprintOptions& options);

}  // namespace rs::radio
