#include "pipeline/radio/model.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/radio/similarity.h"

namespace rs::radio {

void TrainOptions::Visit(FieldVisitor& v) {
  VisitGroup(v, "fingerprint", "how scans become fingerprints (recorded in the model)",
             &fingerprint);
  v.Field("max_path_separation_m", &max_path_separation_m,
          "training pairs: odometry travelled-distance difference below this (m)");
  v.Field("bin_width", &bin_width, "similarity bin width r");
  v.Field("min_bin_count", &min_bin_count,
          "bins are pooled (from high similarity down) until a pool has this many pairs");
  v.Field("min_sigma_m", &min_sigma_m, "lower bound of the fitted standard deviation (m)");
}

void TrainOptions::Check() const {
  CheckGroup("fingerprint", fingerprint);
  Require(std::isfinite(max_path_separation_m) && max_path_separation_m > 0.0,
          "max_path_separation_m", "must be > 0");
  Require(bin_width >= 0.001 && bin_width <= 0.5, "bin_width", "must be in [0.001, 0.5]");
  Require(min_bin_count >= 1, "min_bin_count", "must be >= 1");
  Require(std::isfinite(min_sigma_m) && min_sigma_m > 0.0, "min_sigma_m", "must be > 0");
}

namespace {

// Running count / mean / sum of squared deviations (Welford; Chan et al. for merging).
struct Moments {
  long long n = 0;
  double mean = 0.0, m2 = 0.0, sum_s = 0.0;
  void Add(double d, double s) {
    ++n;
    const double delta = d - mean;
    mean += delta / n;
    m2 += delta * (d - mean);
    sum_s += s;
  }
  void Merge(const Moments& o) {
    if (o.n == 0) return;
    const long long total = n + o.n;
    const double delta = o.mean - mean;
    m2 += o.m2 + delta * delta * static_cast<double>(n) * o.n / total;
    mean += delta * o.n / total;
    sum_s += o.sum_s;
    n = total;
  }
  double SampleVariance() const { return n >= 2 ? m2 / (n - 1) : 0.0; }
};

double Lookup(const std::vector<ModelKnot>& knots, double s, double ModelKnot::*field) {
  if (knots.empty()) return 0.0;
  if (s <= knots.front().s) return knots.front().*field;
  if (s >= knots.back().s) return knots.back().*field;
  auto it = std::upper_bound(knots.begin(), knots.end(), s,
                             [](double v, const ModelKnot& k) { return v < k.s; });
  const ModelKnot& b = *it;
  const ModelKnot& a = *(it - 1);
  const double alpha = (s - a.s) / (b.s - a.s);
  return a.*field + alpha * (b.*field - a.*field);
}

}  // namespace

double RadioModel::Mean(double s) const { return Lookup(lookup, s, &ModelKnot::mean_d_m); }
double RadioModel::Variance(double s) const { return Lookup(lookup, s, &ModelKnot::var_d_m2); }

std::vector<std::optional<OdometryAtFingerprint>> LocateOnOdometry(
    const std::vector<Fingerprint>& fingerprints, const Trajectory& odometry) {
  const std::vector<double> travelled = CumulativeDistance(odometry);
  std::vector<std::optional<OdometryAtFingerprint>> out(fingerprints.size());
  if (odometry.empty()) return out;
  for (size_t n = 0; n < fingerprints.size(); ++n) {
    const double t = fingerprints[n].t_s;
    if (t < odometry.front().t_s || t > odometry.back().t_s) continue;
    auto it = std::lower_bound(odometry.begin(), odometry.end(), t,
                               [](const StampedPose& p, double v) { return p.t_s < v; });
    const size_t b = static_cast<size_t>(it - odometry.begin());
    OdometryAtFingerprint at;
    if (b == 0 || odometry[b].t_s == t) {
      at.travelled_m = travelled[b];
      at.world_from_robot = odometry[b].world_from_robot;
    } else {
      const size_t a = b - 1;
      const double alpha = (t - odometry[a].t_s) / (odometry[b].t_s - odometry[a].t_s);
      at.travelled_m = travelled[a] + alpha * (travelled[b] - travelled[a]);
      at.world_from_robot =
          Interpolate(odometry[a].world_from_robot, odometry[b].world_from_robot, alpha);
    }
    out[n] = at;
  }
  return out;
}

std::vector<TrainingPair> TrainingPairs(const std::vector<Fingerprint>& fingerprints,
                                        const Trajectory& odometry, double max_path_separation_m,
                                        const std::vector<double>& segment_starts_s) {
  const auto located = LocateOnOdometry(fingerprints, odometry);
  std::vector<int> inside;
  std::vector<long> segment;  // Per inside fingerprint: the segment starts at or before it.
  for (size_t n = 0; n < located.size(); ++n) {
    if (!located[n]) continue;
    inside.push_back(static_cast<int>(n));
    segment.push_back(
        std::upper_bound(segment_starts_s.begin(), segment_starts_s.end(), fingerprints[n].t_s) -
        segment_starts_s.begin());
  }
  std::vector<TrainingPair> pairs;
  for (size_t a = 0; a < inside.size(); ++a) {
    const OdometryAtFingerprint& pa = *located[inside[a]];
    // Travelled distance is non-decreasing in time: stop at the first j beyond the limit.
    for (size_t b = a + 1; b < inside.size(); ++b) {
      const OdometryAtFingerprint& pb = *located[inside[b]];
      if (pb.travelled_m - pa.travelled_m >= max_path_separation_m) break;
      if (segment[b] != segment[a]) break;
      TrainingPair pair;
      pair.i = inside[a];
      pair.j = inside[b];
      pair.similarity = Similarity(fingerprints[pair.i], fingerprints[pair.j]);
      pair.distance_m =
          (pb.world_from_robot.translation() - pa.world_from_robot.translation()).norm();
      pairs.push_back(pair);
    }
  }
  return pairs;
}

RadioModel FitRadioModel(const std::vector<TrainingPair>& pairs, const TrainOptions& options,
                         Technology technology, const std::string& input_name) {
  RadioModel model;
  model.technology = technology;
  model.fingerprint = options.fingerprint;
  model.bin_width = options.bin_width;
  model.max_path_separation_m = options.max_path_separation_m;
  model.min_bin_count = options.min_bin_count;
  model.min_sigma_m = options.min_sigma_m;
  model.num_pairs = static_cast<long long>(pairs.size());

  const int num_bins = static_cast<int>(std::ceil(1.0 / options.bin_width - 1e-9));
  std::vector<Moments> moments(num_bins);
  for (const TrainingPair& p : pairs) {
    const int k =
        std::clamp(static_cast<int>(std::floor(p.similarity / options.bin_width)), 0, num_bins - 1);
    moments[k].Add(p.distance_m, p.similarity);
  }
  for (int k = 0; k < num_bins; ++k) {
    ModelBin bin;
    // Rounded to 1e-12 so the file shows 0.85, not 0.8500000000000001.
    bin.s_lo = std::round(k * options.bin_width * 1e12) / 1e12;
    bin.s_hi = std::min(1.0, std::round((k + 1) * options.bin_width * 1e12) / 1e12);
    bin.count = static_cast<int>(moments[k].n);
    if (bin.count > 0) {
      bin.mean_s = moments[k].sum_s / bin.count;
      bin.mean_d_m = moments[k].mean;
      bin.var_d_m2 = moments[k].SampleVariance();
    }
    model.bins.push_back(bin);
  }
  if (static_cast<long long>(pairs.size()) < options.min_bin_count) {
    throw InputError(input_name, 0,
                     "only " + std::to_string(pairs.size()) +
                         " training pairs (need at least train.min_bin_count = " +
                         std::to_string(options.min_bin_count) +
                         "); is the odometry covering the fingerprints?");
  }

  // 1. Sparse bins: pool adjacent bins from high similarity downwards until a pool holds
  //    min_bin_count pairs (the high-similarity end is what loop closures use, so it gets the
  //    finest pools); a short remainder at the low end joins the last pool.
  std::vector<Moments> pools;
  Moments open;
  for (int k = num_bins - 1; k >= 0; --k) {
    open.Merge(moments[k]);
    if (open.n >= options.min_bin_count) {
      pools.push_back(open);
      open = Moments();
    }
  }
  if (open.n > 0) pools.back().Merge(open);
  std::reverse(pools.begin(), pools.end());  // Increasing similarity.

  // 2. Isotonic regression (pool-adjacent-violators, weights = counts): the fitted mean distance
  //    must not increase with similarity. Blocks of pools are merged while a block's mean is
  //    below its right neighbour's.
  struct Block {
    Moments m;
    int first, last;  // Pool range.
  };
  std::vector<Block> blocks;
  for (int p = 0; p < static_cast<int>(pools.size()); ++p) {
    blocks.push_back({pools[p], p, p});
    while (blocks.size() >= 2 && blocks[blocks.size() - 2].m.mean < blocks.back().m.mean) {
      Block right = blocks.back();
      blocks.pop_back();
      blocks.back().m.Merge(right.m);
      blocks.back().last = right.last;
    }
  }
  // 3. One knot per pool at its mean similarity, with the block's fitted mean and the pool's
  //    variance about that fitted mean (so a pool whose own mean was pulled keeps its spread).
  for (const Block& b : blocks) {
    for (int p = b.first; p <= b.last; ++p) {
      const Moments& m = pools[p];
      ModelKnot knot;
      knot.s = m.sum_s / m.n;
      knot.count = static_cast<int>(m.n);
      knot.mean_d_m = b.m.mean;
      const double shift = m.mean - b.m.mean;
      const double var = m.n >= 2 ? (m.m2 + m.n * shift * shift) / (m.n - 1) : b.m.SampleVariance();
      knot.var_d_m2 = std::max(var, options.min_sigma_m * options.min_sigma_m);
      model.lookup.push_back(knot);
    }
  }
  return model;
}

RadioModel TrainRadioModel(const std::vector<RadioScan>& scans, const Trajectory& odometry,
                           Technology technology, const TrainOptions& options,
                           const std::string& input_name,
                           const std::vector<double>& segment_starts_s) {
  const FingerprintSet set = BuildFingerprints(scans, technology, options.fingerprint);
  if (set.fingerprints.empty()) {
    throw InputError(input_name, 0,
                     std::string("no ") + TechnologyName(technology) + " fingerprints (" +
                         std::to_string(set.num_scans_used) + " scans, " +
                         std::to_string(set.num_dropped) + " dropped by min_transmitters)");
  }
  const std::vector<TrainingPair> pairs =
      TrainingPairs(set.fingerprints, odometry, options.max_path_separation_m, segment_starts_s);
  RadioModel model = FitRadioModel(pairs, options, technology, input_name);
  int inside = 0;
  for (const auto& at : LocateOnOdometry(set.fingerprints, odometry)) inside += at ? 1 : 0;
  model.num_fingerprints = inside;
  return model;
}

}  // namespace rs::radio
