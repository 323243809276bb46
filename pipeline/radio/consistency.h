// Front-end consistency of radio loop closures (issue 9): a pass after candidate generation
// that drops closures which no other closure corroborates.
//
// Sequence consistency: a true revisit gives a run of matches along both passes, while a false
// closure (a similarity alias, a random pair) stands alone. Closure c' = (i', j') supports
// c = (i, j) when
//   * both ends are near along the odometry path: |s_i' - s_i| <= window_m and
//     |s_j' - s_j| <= window_m (s = travelled distance), with i' != i and j' != j;
//   * the pair is pairwise consistent (the consistency test of pairwise consistency
//     maximisation, Mangelson et al. 2018, for distance closures): with a = p_i' - p_i and
//     b = p_j' - p_j the odometry displacements along each pass (their relative rotation is
//     unknown), the triangle inequality gives | |a| - |b| | <= |p_i - p_j| + |p_i' - p_j'|, so
//     | |a| - |b| | <= d + d' + k sqrt(sigma^2 + sigma'^2) + drift (|s_i' - s_i| + |s_j' - s_j|).
// A supporter's ends lie in the same sessions as c's (segment_starts_s as SessionOf; the
// odometry displacement across a session gap is not measured). A closure is kept with at least
// min_support supporters, or when it has fewer but an end lies within window_m of the start or
// end of its session's path, where the run of a true revisit is cut short (not judged; e.g.
// the closure of a route's last stretch with its first).
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"

namespace rs::radio {

struct ConsistencyOptions {
  std::string method = "none";   // "none" (keep every closure) or "sequence"
  double window_m = 10.0;        // path distance within which a supporter's ends lie (m)
  int min_support = 2;           // supporters needed to keep a closure
  double tolerance_sigma = 2.0;  // k: closures' standard deviations allowed in the test
  double drift_per_m = 0.05;     // odometry displacement error per m of path (m/m)

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct ConsistencyStats {
  long long num_input = 0;
  long long num_rejected = 0;
  long long pairs_tested = 0;  // Pairwise tests evaluated.
};

// Supporters of each closure; -1 for constraints the test cannot place (not a distance
// constraint, or an end outside the odometry span), kNotJudged for those it does not judge
// (fewer than min_support supporters, an end within window_m of its session's path start or
// end); the filter keeps both. segment_starts_s: the odometry's sessions (SessionOf; empty:
// one session).
inline constexpr int kNotJudged = -2;
std::vector<int> CountSupport(const std::vector<Constraint>& closures, const Trajectory& odometry,
                              const ConsistencyOptions& options, ConsistencyStats* stats,
                              const std::vector<double>& segment_starts_s = {});

// Keeps the closures with at least min_support supporters (all of them for method "none"),
// in their input order.
std::vector<Constraint> FilterConsistent(const std::vector<Constraint>& closures,
                                         const Trajectory& odometry,
                                         const ConsistencyOptions& options, ConsistencyStats* stats,
                                         const std::vector<double>& segment_starts_s = {});

// Statistics as a JSON object text.
std::string ConsistencyStatsJson(const ConsistencyStats& stats);

// Merging of redundant closures (issues 9 and 15). A revisit at a low similarity threshold
// gives closures between every fingerprint of one stretch and every fingerprint of the other
// (74,188 on the building world at the paper's 0.7, about 70 per fingerprint): they say nearly
// the same thing, and the pose graph's Cholesky factor fills in with them. Distance closures
// whose ends lie in the same cell_m x cell_m cell of (s_i, s_j) (s = travelled odometry
// distance of the earlier and the later end) become one closure: between the ends of the
// member with the highest similarity (the first on ties; its attributes, plus
// "merged_count"), with the members' combined information, i.e. the best linear unbiased
// estimate of one distance from independent measurements:
//   1 / sigma^2 = sum_k 1 / sigma_k^2,   z = sigma^2 sum_k z_k / sigma_k^2.
// The least-squares problem keeps its total weight per place pair; a robust back-end then
// accepts or rejects the place pair as a whole.
struct MergeOptions {
  double cell_m = 0.0;  // side of a merge cell along both passes (m); 0 = no merging

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct MergeStats {
  long long num_input = 0;
  long long num_output = 0;
};

// Merged closures, in the input order of each cell's first member. Constraints that are not
// distance closures or lie outside the odometry span pass unchanged; cell_m 0 returns the input.
// A cell holds closures of one pair of sessions only (segment_starts_s as SessionOf).
std::vector<Constraint> MergeClosures(const std::vector<Constraint>& closures,
                                      const Trajectory& odometry, const MergeOptions& options,
                                      MergeStats* stats,
                                      const std::vector<double>& segment_starts_s = {});

// Statistics as a JSON object text.
std::string MergeStatsJson(const MergeStats& stats);

}  // namespace rs::radio
