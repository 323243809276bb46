#include "pipeline/radio/model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

// A knot value, piecewise linear in s between knots and constant beyond the ends.
template <typename Value>
double Lookup(const std::vector<ModelKnot>& knots, double s, Value value) {
  if (knots.empty()) return 0.0;
  if (s <= knots.front().s) return value(knots.front());
  if (s >= knots.back().s) return value(knots.back());
  auto it = std::upper_bound(knots.begin(), knots.end(), s,
                             [](double v, const ModelKnot& k) { return v < k.s; });
  const ModelKnot& b = *it;
  const ModelKnot& a = *(it - 1);
  const double alpha = (s - a.s) / (b.s - a.s);
  return value(a) + alpha * (value(b) - value(a));
}

// The quantile at `level` from quantiles q at increasing `levels`: linear in between, the
// end values beyond.
double AtLevel(const std::vector<double>& levels, const std::vector<double>& q, double level) {
  if (level <= levels.front()) return q.front();
  if (level >= levels.back()) return q.back();
  const size_t b = std::upper_bound(levels.begin(), levels.end(), level) - levels.begin();
  const double alpha = (level - levels[b - 1]) / (levels[b] - levels[b - 1]);
  return q[b - 1] + alpha * (q[b] - q[b - 1]);
}

// Quantiles of `values` at `levels` (Hyndman and Fan 1996, type 7: linear interpolation
// between order statistics); empty for no values.
std::vector<double> Quantiles(std::vector<double> values, const std::vector<double>& levels) {
  std::vector<double> out;
  if (values.empty()) return out;
  std::sort(values.begin(), values.end());
  for (double level : levels) {
    const double h = level * static_cast<double>(values.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(h));
    const size_t hi = std::min(lo + 1, values.size() - 1);
    out.push_back(values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]));
  }
  return out;
}

}  // namespace

const std::vector<double>& ModelQuantileLevels() {
  static const std::vector<double> levels = {0.05, 0.1, 0.25, 0.5, 0.75, 0.9, 0.95};
  return levels;
}

double RadioModel::Mean(double s) const {
  return Lookup(lookup, s, [](const ModelKnot& k) { return k.mean_d_m; });
}
double RadioModel::Variance(double s) const {
  return Lookup(lookup, s, [](const ModelKnot& k) { return k.var_d_m2; });
}
double RadioModel::Quantile(double s, double level) const {
  if (quantile_levels.empty()) {
    throw std::logic_error("the radio model has no distance quantiles (a v1 model file)");
  }
  return Lookup(lookup, s, [&](const ModelKnot& k) {
    return AtLevel(quantile_levels, k.d_quantiles_m, level);
  });
}

std::vector<std::optional<OdometryAtFingerprint>> LocateOnOdometry(
    const std::vector<Fingerprint>& fingerprints, const Trajectory& odometry,
    const std::vector<double>& segment_starts_s, double session_end_snap_s) {
  const std::vector<double> travelled = CumulativeDistance(odometry);
  std::vector<std::optional<OdometryAtFingerprint>> out(fingerprints.size());
  for (size_t n = 0; n < fingerprints.size(); ++n) {
    std::optional<TrajectoryPoint> point =
        LocateInSessions(odometry, fingerprints[n].t_s, segment_starts_s, session_end_snap_s, 0.0);
    if (!point) continue;
    if (point->alpha == 1.0) point->a = point->b, point->alpha = 0.0;  // At a pose: the pose.
    OdometryAtFingerprint at;
    at.t_s = point->t_s;
    at.travelled_m =
        travelled[point->a] + point->alpha * (travelled[point->b] - travelled[point->a]);
    at.world_from_robot = PoseAt(odometry, *point);
    out[n] = at;
  }
  return out;
}

std::vector<TrainingPair> TrainingPairs(const std::vector<Fingerprint>& fingerprints,
                                        const Trajectory& odometry, double max_path_separation_m,
                                        const std::vector<double>& segment_starts_s) {
  const auto located = LocateOnOdometry(fingerprints, odometry, segment_starts_s);
  std::vector<int> inside;
  std::vector<long> segment;  // Per inside fingerprint: the segment starts at or before it.
  for (size_t n = 0; n < located.size(); ++n) {
    if (!located[n]) continue;
    inside.push_back(static_cast<int>(n));
    segment.push_back(SessionOf(segment_starts_s, fingerprints[n].t_s));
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

namespace {

// The training pairs sorted into similarity bins of width r: moments and distances per bin.
struct BinnedPairs {
  std::vector<Moments> moments;
  std::vector<std::vector<double>> distances_m;
};

BinnedPairs BinPairs(const std::vector<TrainingPair>& pairs, double bin_width) {
  const int num_bins = static_cast<int>(std::ceil(1.0 / bin_width - 1e-9));
  BinnedPairs out;
  out.moments.resize(num_bins);
  out.distances_m.resize(num_bins);
  for (const TrainingPair& p : pairs) {
    const int k =
        std::clamp(static_cast<int>(std::floor(p.similarity / bin_width)), 0, num_bins - 1);
    out.moments[k].Add(p.distance_m, p.similarity);
    out.distances_m[k].push_back(p.distance_m);
  }
  return out;
}

std::vector<ModelBin> MakeBins(const BinnedPairs& binned, double bin_width) {
  std::vector<ModelBin> bins;
  for (size_t k = 0; k < binned.moments.size(); ++k) {
    const Moments& m = binned.moments[k];
    ModelBin bin;
    // Rounded to 1e-12 so the file shows 0.85, not 0.8500000000000001.
    bin.s_lo = std::round(k * bin_width * 1e12) / 1e12;
    bin.s_hi = std::min(1.0, std::round((k + 1) * bin_width * 1e12) / 1e12);
    bin.count = static_cast<int>(m.n);
    if (bin.count > 0) {
      bin.mean_s = m.sum_s / bin.count;
      bin.mean_d_m = m.mean;
      bin.var_d_m2 = m.SampleVariance();
      bin.d_quantiles_m = Quantiles(binned.distances_m[k], ModelQuantileLevels());
    }
    bins.push_back(bin);
  }
  return bins;
}

// Adjacent bins [first_bin, last_bin] pooled into one knot.
struct Pool {
  Moments m;
  int first_bin = -1, last_bin = -1;
};

// Sparse bins: adjacent bins are pooled from high similarity downwards until a pool holds
// min_count pairs (the high-similarity end is what loop closures use, so it gets the finest
// pools); a short remainder at the low end joins the last pool. Increasing similarity.
std::vector<Pool> PoolBins(const std::vector<Moments>& moments, int min_count) {
  std::vector<Pool> pools;
  Pool open;
  for (int k = static_cast<int>(moments.size()) - 1; k >= 0; --k) {
    if (open.last_bin < 0) open.last_bin = k;
    open.first_bin = k;
    open.m.Merge(moments[k]);
    if (open.m.n >= min_count) {
      pools.push_back(open);
      open = Pool();
    }
  }
  if (open.m.n > 0) {
    pools.back().m.Merge(open.m);
    pools.back().first_bin = open.first_bin;
  }
  std::reverse(pools.begin(), pools.end());
  return pools;
}

// A run of pools [first, last] sharing one fitted mean.
struct Block {
  Moments m;
  int first, last;
};

// Isotonic regression (pool-adjacent-violators, weights = counts): the fitted mean distance
// must not increase with similarity. Blocks of pools are merged while a block's mean is below
// its right neighbour's.
std::vector<Block> IsotonicBlocks(const std::vector<Pool>& pools) {
  std::vector<Block> blocks;
  for (int p = 0; p < static_cast<int>(pools.size()); ++p) {
    blocks.push_back({pools[p].m, p, p});
    while (blocks.size() >= 2 && blocks[blocks.size() - 2].m.mean < blocks.back().m.mean) {
      Block right = blocks.back();
      blocks.pop_back();
      blocks.back().m.Merge(right.m);
      blocks.back().last = right.last;
    }
  }
  return blocks;
}

// One knot per pool at its mean similarity, with the block's fitted mean, the pool's variance
// about that fitted mean (so a pool whose own mean was pulled keeps its spread) and the pool's
// distance quantiles.
std::vector<ModelKnot> MakeKnots(const std::vector<Pool>& pools, const std::vector<Block>& blocks,
                                 const BinnedPairs& binned, double min_sigma_m) {
  std::vector<ModelKnot> knots;
  for (const Block& b : blocks) {
    for (int p = b.first; p <= b.last; ++p) {
      const Moments& m = pools[p].m;
      ModelKnot knot;
      knot.s = m.sum_s / m.n;
      knot.count = static_cast<int>(m.n);
      knot.mean_d_m = b.m.mean;
      const double shift = m.mean - b.m.mean;
      const double var = m.n >= 2 ? (m.m2 + m.n * shift * shift) / (m.n - 1) : b.m.SampleVariance();
      knot.var_d_m2 = std::max(var, min_sigma_m * min_sigma_m);
      std::vector<double> d;
      for (int k = pools[p].first_bin; k <= pools[p].last_bin; ++k) {
        d.insert(d.end(), binned.distances_m[k].begin(), binned.distances_m[k].end());
      }
      knot.d_quantiles_m = Quantiles(std::move(d), ModelQuantileLevels());
      knots.push_back(knot);
    }
  }
  // Upper envelope from high similarity down: a quantile never grows with similarity.
  for (int k = static_cast<int>(knots.size()) - 2; k >= 0; --k) {
    for (size_t l = 0; l < knots[k].d_quantiles_m.size(); ++l) {
      knots[k].d_quantiles_m[l] =
          std::max(knots[k].d_quantiles_m[l], knots[k + 1].d_quantiles_m[l]);
    }
  }
  return knots;
}

}  // namespace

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
  model.quantile_levels = ModelQuantileLevels();
  const BinnedPairs binned = BinPairs(pairs, options.bin_width);
  model.bins = MakeBins(binned, options.bin_width);
  if (static_cast<long long>(pairs.size()) < options.min_bin_count) {
    throw InputError(input_name, 0,
                     "only " + std::to_string(pairs.size()) +
                         " training pairs (need at least train.min_bin_count = " +
                         std::to_string(options.min_bin_count) +
                         "); is the odometry covering the fingerprints?");
  }
  const std::vector<Pool> pools = PoolBins(binned.moments, options.min_bin_count);
  model.lookup = MakeKnots(pools, IsotonicBlocks(pools), binned, options.min_sigma_m);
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
  for (const auto& at : LocateOnOdometry(set.fingerprints, odometry, segment_starts_s)) {
    inside += at ? 1 : 0;
  }
  model.num_fingerprints = inside;
  return model;
}

}  // namespace rs::radio
