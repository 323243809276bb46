// Radio loop closures (paper Sec. III-C): pairs of fingerprints far apart along the odometry
// path but similar enough become distance constraints z_ij = mu(d|s), sigma_ij^2 = var(d|s).
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/radio/consistency.h"
#include "pipeline/radio/model.h"

namespace rs::radio {

// Options of rs-radio-loops (config section "radio_loops"). The fingerprint options come from
// the model file, so they always match the training.
struct RadioLoopOptions {
  // Candidates in the same session must be more than this far apart in travelled odometry
  // distance (m); pairs in different sessions (the odometry's segment starts) always are.
  double min_travel_m = 100.0;
  // "session": min_travel_m applies within a session only; "campaign": to every pair, as
  // along one odometry (the rule before sessions).
  std::string min_travel_scope = "session";
  // Candidates must have an Eq. 2 similarity above this. The paper uses 0.7 (configs/paper.yaml);
  // on the sample worlds 0.7 admits tens of thousands of closures between places 20+ m apart
  // and WiFi SLAM ends worse than odometry, while 0.9 with thinning and the linear transform
  // gives 3.0 m against odometry's 12.4 m (docs/results.md).
  double min_similarity = 0.9;
  // Thinning 1 (0 = off): for each fingerprint i, its accepted partners j (j > i) are split into
  // clusters of consecutive fingerprints whose travelled distances differ by less than this (m);
  // only the most similar pair of each cluster is kept (neighbouring j carry nearly the same
  // information about the same place).
  double thin_cluster_m = 5.0;
  // Thinning 2 (0 = off): at most this many closures per fingerprint i (the most similar).
  int max_per_node = 3;
  // Consistency pass over the accepted closures (consistency.h), run by rs-radio-loops.
  ConsistencyOptions consistency;

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct RadioLoopStats {
  int num_fingerprints = 0;           // Fingerprints built from the scans.
  int num_outside_odometry = 0;       // Of those, outside the odometry time span (unused).
  long long candidates_examined = 0;  // Pairs beyond min_travel_m (or in different sessions)
                                      // sharing a transmitter.
  long long above_similarity = 0;     // Of those, with similarity > min_similarity.
  long long accepted = 0;             // Closures after thinning (before consistency).
};

// Finds closures with the inverted index (never an N x N matrix). `segment_starts_s`: the
// odometry's session boundaries (ReadTrajectoryJson); min_travel_m applies within a session.
std::vector<Constraint> DetectRadioLoops(const FingerprintSet& set, const Trajectory& odometry,
                                         const RadioModel& model, const RadioLoopOptions& options,
                                         RadioLoopStats* stats,
                                         const std::vector<double>& segment_starts_s = {});

// The closure for one pair: kDistance with the model's mean and standard deviation at s.
Constraint MakeRadioClosure(double t_i_s, double t_j_s, double similarity, int num_common,
                            double travel_separation_m, const RadioModel& model);

// Statistics as a JSON object text (for the constraints file's top level).
std::string RadioLoopStatsJson(const RadioLoopStats& stats);

}  // namespace rs::radio
