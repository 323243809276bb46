// Radio loop closures (paper Sec. III-C): pairs of fingerprints far apart along the odometry
// path but similar enough become distance constraints z_ij = mu(d|s), sigma_ij^2 = var(d|s)
// (the paper's Gaussian), or "within" constraints ||p_i - p_j|| <= z_ij = a high quantile of
// d|s (radio_loops.likelihood).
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
  // A fingerprint in the gap between two sessions, at most this long (s) after the earlier
  // session's last odometry pose or before the later one's first, is placed at that pose (the
  // phone's scan outlasts or precedes its trace); farther into the gap it is left out, never
  // interpolated across the gap (LocateOnOdometry).
  double session_end_snap_s = 2.0;
  // Candidates must have an Eq. 2 similarity above this. The paper uses 0.7 (configs/paper.yaml);
  // on the sample worlds 0.7 admits tens of thousands of closures between places 20+ m apart
  // and WiFi SLAM ends worse than odometry, while 0.9 with thinning and the linear transform
  // beats odometry (docs/results.md, `make results`: the defaults beside the paper's settings).
  double min_similarity = 0.9;
  // Thinning 1 (0 = off): for each fingerprint i, its accepted partners j (j > i) are split into
  // clusters of consecutive fingerprints whose travelled distances differ by less than this (m);
  // only the most similar pair of each cluster is kept (neighbouring j carry nearly the same
  // information about the same place).
  double thin_cluster_m = 5.0;
  // Thinning 2 (0 = off): at most this many closures per fingerprint i (the most similar).
  int max_per_node = 3;
  // A closure is made only where the model's spread sd(d|s) is at most this (m; 0 = off),
  // checked after thinning: a similarity whose distance is this uncertain does not locate a
  // place, so the acceptance threshold of each technology comes from its own model. LTE cells
  // are few and broad: on CARMEN aces most accepted LTE closures join places more than 15 m
  // apart (docs/results.md), and they are the ones of the model's broad bins.
  double max_model_sigma_m = 5.0;
  // Likelihood of a closure (DistanceForm, core/types.h). "gaussian": the paper's Eq. 5,
  // z = mu(d|s) with sigma = sd(d|s). "within": the poses are at most z = the
  // within_quantile quantile of d|s apart, no cost inside, quadratic beyond with sigma =
  // sd(d|s); it never pushes two close poses apart, only pulls far ones in. The default
  // stays gaussian: within ends worse on the simulated worlds and the b14test1 robot run and
  // only a little better on the oracle-anchored ILC floor, where both hurt (docs/results.md,
  // "Radio closure likelihood").
  std::string likelihood = "gaussian";
  // Quantile level of d|s that bounds a "within" closure (in (0, 1); needs a v2 model).
  double within_quantile = 0.9;
  // Place search (place_index.h; 0 = off: every pair sharing a transmitter is examined, which is
  // O(N^2) on revisited space). Fingerprints are clustered into places whose members have at
  // least this similarity to the place's first fingerprint.
  double place_similarity = 0.95;
  // With the place search, only the first this many fingerprints of each place (in time order)
  // are anchors; every pair examined has at least one anchor, so a query's cost is bounded by
  // the area covered, not by the number of revisits. While no place has more members, the
  // search is exact (the same closures as place_similarity 0): on the building and small worlds
  // (one pass of the route) 32 is exact and 16 is not (largest place 17..32 members).
  int max_anchors_per_place = 32;
  // With the place search, at most this many closures between the same two places (unordered;
  // the most similar, earlier emitted first on ties; 0 = off). Revisits add closures between
  // the same places without bound, and each pass pair's closures carry nearly the same
  // information; bounding them keeps the pose graph's closure count proportional to the area
  // covered, so the solve does not grow with the time spent (docs/scale.md).
  int max_per_place_pair = 0;
  // Consistency pass over the accepted closures (consistency.h), run by rs-radio-loops.
  ConsistencyOptions consistency;
  // Merging of the consistent closures per pair of route stretches (consistency.h).
  MergeOptions merge;

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct RadioLoopStats {
  int num_fingerprints = 0;      // Fingerprints built from the scans.
  int num_outside_odometry = 0;  // Of those, outside the odometry span or between sessions.
  int num_places = 0;            // Places of the place search (0 when it is off).
  int num_anchors = 0;           // Anchors of the place search (0 when it is off).
  // Pairs beyond min_travel_m (or in different sessions) examined: sharing a transmitter (place
  // search off) or within the triangle-inequality bounds of the place search.
  long long candidates_examined = 0;
  long long above_similarity = 0;  // Of those, with similarity > min_similarity.
  long long too_broad = 0;         // After thinning, dropped: sd(d|s) > max_model_sigma_m.
  long long accepted = 0;          // Closures after thinning and the spread gate.
  // Closures dropped by max_per_place_pair (already left out of accepted).
  long long place_pair_dropped = 0;
};

// Finds closures with the place search, or with the inverted index when it is off (never an
// N x N matrix). Without the place search, pairs (i < j) are thinned per i over partners j > i;
// with it, per anchor i over anchors j > i and per non-anchor i over anchors on either side.
// `segment_starts_s`: the odometry's session boundaries (ReadTrajectoryJson); min_travel_m
// applies within a session, pairs in different sessions are always candidates.
std::vector<Constraint> DetectRadioLoops(const FingerprintSet& set, const Trajectory& odometry,
                                         const RadioModel& model, const RadioLoopOptions& options,
                                         RadioLoopStats* stats,
                                         const std::vector<double>& segment_starts_s = {});

// The closure for one pair: kDistance with the model's mean and standard deviation at s
// (likelihood "gaussian"), or form kWithin with z = the within_quantile quantile of d|s and
// the standard deviation at s ("within"; attribute model_quantile_m).
Constraint MakeRadioClosure(double t_i_s, double t_j_s, double similarity, int num_common,
                            double travel_separation_m, const RadioModel& model,
                            const RadioLoopOptions& options);

// Statistics as a JSON object text (for the constraints file's top level).
std::string RadioLoopStatsJson(const RadioLoopStats& stats);

}  // namespace rs::radio
