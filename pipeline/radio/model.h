// The self-trained distance model (paper Sec. III-B): distance between two poses as a function
// of the similarity of their fingerprints, mu(d|s) and var(d|s), learned from pairs that
// odometry alone can measure (short travel between them). Beyond the paper, the model keeps
// quantiles of d per bin and per knot: on real data d|s is broad and skewed, and the "within"
// likelihood of the radio closures (loops.h) bounds d by a high quantile instead of
// centring a Gaussian on the mean.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/io/provenance.h"
#include "pipeline/radio/fingerprint.h"

namespace rs::radio {

// Options of rs-train (config section "train").
struct TrainOptions {
  // How scans become fingerprints; recorded in the model and reused by rs-radio-loops.
  FingerprintOptions fingerprint;
  // Only pairs whose odometry path separation (difference of travelled distance) is below this
  // are labelled with their odometry distance; odometry drift is small over short travel (m).
  // 25 m lets the model reach the distances that a 0.9 similarity still admits.
  double max_path_separation_m = 25.0;
  // Width r of the similarity bins (the paper uses 0.05).
  double bin_width = 0.05;
  // Adjacent bins are pooled, from high similarity downwards, until a pool holds this many
  // pairs; pools are the knots of the fitted lookup.
  int min_bin_count = 20;
  // Lower bound of the fitted standard deviation (m), so no closure gets a near-zero sigma.
  double min_sigma_m = 0.5;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// Quantile levels of d|s the model keeps (increasing, in (0, 1)); radioslam.radio_model v2.
const std::vector<double>& ModelQuantileLevels();

// One similarity bin of the raw training statistics.
struct ModelBin {
  double s_lo = 0.0, s_hi = 0.0;  // Bin covers [s_lo, s_hi) (the last also includes 1).
  int count = 0;
  double mean_s = 0.0;    // Mean similarity of the bin's pairs.
  double mean_d_m = 0.0;  // Mean odometry distance d of the bin's pairs (the paper's "d^2" is d).
  double var_d_m2 = 0.0;  // Sample variance of d (0 when count < 2).
  // Quantiles of d (m) at RadioModel::quantile_levels (linear interpolation between order
  // statistics); empty when count == 0.
  std::vector<double> d_quantiles_m;
};

// A knot of the fitted lookup: piecewise linear in s between knots, constant beyond the ends.
struct ModelKnot {
  double s = 0.0;
  int count = 0;
  double mean_d_m = 0.0;
  double var_d_m2 = 0.0;
  // Quantiles of d (m) of the knot's pool at RadioModel::quantile_levels, each made
  // non-increasing in s (an upper envelope over the knots of higher similarity).
  std::vector<double> d_quantiles_m;
};

struct RadioModel {
  Technology technology = Technology::kWifi;
  FingerprintOptions fingerprint;
  double bin_width = 0.05;
  double max_path_separation_m = 0.0;
  int min_bin_count = 0;
  double min_sigma_m = 0.0;
  int num_fingerprints = 0;  // Fingerprints inside the odometry time span.
  long long num_pairs = 0;   // Training pairs.
  // Levels of the bins' and knots' d_quantiles_m; empty for a v1 model file (no quantiles).
  std::vector<double> quantile_levels;
  std::vector<ModelBin> bins;
  std::vector<ModelKnot> lookup;  // Strictly increasing s, non-increasing mean_d_m.

  // mu(d|s) (m) and var(d|s) (m^2), interpolated between knots.
  double Mean(double s) const;
  double Variance(double s) const;
  // The level-quantile of d|s (m): linear in level between the stored levels (clamped to
  // their range), then linear in s between knots. Throws std::logic_error when the model has
  // no quantiles (a v1 file).
  double Quantile(double s, double level) const;
};

// Per fingerprint: the odometry time it is placed at, the travelled distance along odometry
// there (m) and its odometry pose, by the trajectory lookup LocateInSessions
// (pipeline/core/trajectory.h, tolerance 0): a time between two sessions (`segment_starts_s`)
// is never interpolated across the gap: within session_end_snap_s of the earlier session's
// last pose or the later one's first, it is placed at that pose (t_s moved there); farther,
// and outside the odometry, nullopt. rs-train locates with no snap (a training label is
// measured motion only), rs-radio-loops with radio_loops.session_end_snap_s.
struct OdometryAtFingerprint {
  double t_s = 0.0;
  double travelled_m = 0.0;
  Se2 world_from_robot;
};
std::vector<std::optional<OdometryAtFingerprint>> LocateOnOdometry(
    const std::vector<Fingerprint>& fingerprints, const Trajectory& odometry,
    const std::vector<double>& segment_starts_s = {}, double session_end_snap_s = 0.0);

// A labelled training pair.
struct TrainingPair {
  int i = 0, j = 0;
  double similarity = 0.0;
  double distance_m = 0.0;
};

// Every pair (i < j) of fingerprints inside the odometry span whose travelled-distance
// difference is below max_path_separation_m, labelled with the odometry Euclidean distance.
// Fingerprints are time sorted, so travelled distance is non-decreasing and the pairs form a
// band: a sliding window, not N x N. Pairs on either side of an odometry segment start
// (`segment_starts_s`, motion not measured) are skipped: their odometry distance is no label.
std::vector<TrainingPair> TrainingPairs(const std::vector<Fingerprint>& fingerprints,
                                        const Trajectory& odometry, double max_path_separation_m,
                                        const std::vector<double>& segment_starts_s = {});

// Bins the pairs and fits the lookup. `input_name` names the input in errors (too few pairs).
RadioModel FitRadioModel(const std::vector<TrainingPair>& pairs, const TrainOptions& options,
                         Technology technology, const std::string& input_name);

// The whole training: fingerprints from scans, pairs, fit.
RadioModel TrainRadioModel(const std::vector<RadioScan>& scans, const Trajectory& odometry,
                           Technology technology, const TrainOptions& options,
                           const std::string& input_name,
                           const std::vector<double>& segment_starts_s = {});

// radioslam.radio_model v2 (JSON; v1, without quantiles, is still read). The reader
// validates everything and throws InputError.
void WriteRadioModelJson(const std::string& path, const RadioModel& model,
                         const Provenance& provenance);
RadioModel ReadRadioModelJson(const std::string& path);
// The same, for a stage that works on one technology (its --technology): a model of another
// technology is an InputError naming the file and its field "technology".
RadioModel ReadRadioModelJson(const std::string& path, Technology technology);

// Its plot: SaveModelPlot in pipeline/radio/radio_plots.h (rs_radio_plots).

}  // namespace rs::radio
