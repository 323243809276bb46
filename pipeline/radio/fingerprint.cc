#include "pipeline/radio/fingerprint.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace rs::radio {

const char* FeatureTransformName(FeatureTransform transform) {
  return transform == FeatureTransform::kOffset ? "offset" : "linear";
}

bool ParseFeatureTransform(const std::string& name, FeatureTransform* transform) {
  if (name == "offset") {
    *transform = FeatureTransform::kOffset;
  } else if (name == "linear") {
    *transform = FeatureTransform::kLinear;
  } else {
    return false;
  }
  return true;
}

void FingerprintOptions::Visit(FieldVisitor& v) {
  v.Field("merge_window_s", &merge_window_s,
          "scans within this window (s) of the window's first scan form one fingerprint");
  v.Field("merge_rule", &merge_rule, "transmitter seen twice in a window: mean | max (of dBm)");
  v.Field("transform", &transform,
          "RSS to feature: offset (max(dBm+offset_dbm,0)) | linear "
          "(10^(dBm/20))");
  v.Field("offset_dbm", &offset_dbm, "offset of the 'offset' transform for WiFi (dB)");
  v.Field("lte_offset_dbm", &lte_offset_dbm, "offset of the 'offset' transform for LTE (dB)");
  v.Field("min_transmitters", &min_transmitters,
          "drop fingerprints with fewer transmitters than this");
}

void FingerprintOptions::Check() const {
  Require(std::isfinite(merge_window_s) && merge_window_s >= 0.0 && merge_window_s <= 60.0,
          "merge_window_s", "must be in [0, 60]");
  Require(merge_rule == "mean" || merge_rule == "max", "merge_rule", "must be 'mean' or 'max'");
  FeatureTransform t;
  Require(ParseFeatureTransform(transform, &t), "transform", "must be 'offset' or 'linear'");
  Require(std::isfinite(offset_dbm) && offset_dbm > 0.0 && offset_dbm <= 200.0, "offset_dbm",
          "must be in (0, 200]");
  Require(std::isfinite(lte_offset_dbm) && lte_offset_dbm > 0.0 && lte_offset_dbm <= 200.0,
          "lte_offset_dbm", "must be in (0, 200]");
  Require(min_transmitters >= 1, "min_transmitters", "must be >= 1");
}

FeatureTransform FingerprintOptions::feature_transform() const {
  FeatureTransform t = FeatureTransform::kOffset;
  ParseFeatureTransform(transform, &t);
  return t;
}

int TransmitterTable::Find(const std::string& name) const {
  auto it = std::lower_bound(names.begin(), names.end(), name);
  return it != names.end() && *it == name ? static_cast<int>(it - names.begin()) : -1;
}

double Feature(double rss_dbm, FeatureTransform transform, double offset_dbm) {
  if (transform == FeatureTransform::kOffset) return std::max(rss_dbm + offset_dbm, 0.0);
  return std::pow(10.0, rss_dbm / 20.0);
}

FingerprintSet BuildFingerprints(const std::vector<RadioScan>& scans, Technology tech,
                                 const FingerprintOptions& options) {
  FingerprintSet out;
  out.technology = tech;
  std::vector<const RadioScan*> selected;
  for (const RadioScan& s : scans) {
    if (s.technology == tech) selected.push_back(&s);
  }
  // Deterministic order whatever the input order: time, then device.
  std::stable_sort(selected.begin(), selected.end(), [](const RadioScan* a, const RadioScan* b) {
    return a->t_s != b->t_s ? a->t_s < b->t_s : a->device < b->device;
  });
  out.num_scans_used = static_cast<int>(selected.size());

  // Interning: sorted distinct names, so ids do not depend on scan order.
  std::vector<std::string>& names = out.transmitters.names;
  for (const RadioScan* s : selected) {
    for (const RssReading& r : s->readings) names.push_back(r.transmitter_id);
  }
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());

  const FeatureTransform transform = options.feature_transform();
  const bool use_max = options.merge_rule == "max";
  size_t begin = 0;
  while (begin < selected.size()) {
    const double t0 = selected[begin]->t_s;
    size_t end = begin;
    while (end < selected.size() && selected[end]->t_s - t0 <= options.merge_window_s) ++end;

    // id -> (sum or max of dBm, number of readings).
    std::map<int, std::pair<double, int>> merged;
    double t_sum = 0.0;
    for (size_t k = begin; k < end; ++k) {
      t_sum += selected[k]->t_s;
      for (const RssReading& r : selected[k]->readings) {
        const int id = out.transmitters.Find(r.transmitter_id);
        auto [it, inserted] = merged.emplace(id, std::make_pair(r.rss_dbm, 1));
        if (inserted) continue;
        if (use_max) {
          it->second.first = std::max(it->second.first, r.rss_dbm);
        } else {
          it->second.first += r.rss_dbm;
        }
        it->second.second += 1;
      }
    }
    Fingerprint fp;
    fp.num_scans = static_cast<int>(end - begin);
    fp.t_s = t_sum / fp.num_scans;
    double norm2 = 0.0;
    for (const auto& [id, acc] : merged) {
      const double dbm = use_max ? acc.first : acc.first / acc.second;
      const double f = Feature(dbm, transform, options.OffsetFor(tech));
      if (!(f > 0.0)) continue;
      fp.ids.push_back(id);
      fp.features.push_back(f);
      fp.rss_dbm.push_back(dbm);
      norm2 += f * f;
    }
    fp.norm = std::sqrt(norm2);
    if (static_cast<int>(fp.ids.size()) >= options.min_transmitters) {
      out.fingerprints.push_back(std::move(fp));
    } else {
      ++out.num_dropped;
    }
    begin = end;
  }
  return out;
}

}  // namespace rs::radio
