#include "pipeline/lidar/lidar_loops.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/progress.h"
#include "pipeline/core/trajectory.h"

namespace rs {

void LidarLoopsOptions::Visit(FieldVisitor& v) {
  v.Field("max_candidate_distance_m", &max_candidate_distance_m,
          "candidates: radio trajectory places the pair at most this far apart (m)");
  v.Field("min_route_separation_m", &min_route_separation_m,
          "candidates: at least this far apart along the route (m)");
  v.Field("max_candidates_per_keyframe", &max_candidates_per_keyframe,
          "nearest earlier keyframes tried per keyframe");
  v.Field("keyframe_stride", &keyframe_stride, "try every n-th keyframe as the later end");
  v.Field("window_growth_per_m", &window_growth_per_m,
          "candidate distance and search window grow by this per metre of route separation");
  v.Field("max_window_growth_m", &max_window_growth_m, "... by at most this (m)");
  VisitGroup(v, "search", "correlative coarse search around the radio guess", &search);
  v.Field("global_stride", &global_stride,
          "global branch-and-bound search from every n-th keyframe (0 = off)");
  v.Field("global_stride_without_radio", &global_stride_without_radio,
          "global_stride when the seed is the ICP chain, not a radio trajectory (RADIO=0)");
  v.Field("chain_seed", &chain_seed,
          "with radio, also search around the ICP chain (--chain-trajectory), as without radio");
  v.Field("global_max_candidates", &global_max_candidates, "submaps searched per keyframe");
  v.Field("global_submap_keyframes", &global_submap_keyframes,
          "a submap: the keyframes this many either side of its centre");
  v.Field("global_growth_per_m", &global_growth_per_m,
          "global window grows by this per metre of route separation (m/m)");
  v.Field("global_max_growth_m", &global_max_growth_m, "... by at most this (m)");
  VisitGroup(v, "global_search", "branch-and-bound search over a submap", &global_search);
  VisitGroup(v, "icp", "fine ICP from each coarse result", &icp);
  v.Field("max_fitness_m2", &max_fitness_m2, "accept: fitness below this (m^2) (paper: 0.1)");
  v.Field("min_matched_ratio", &min_matched_ratio,
          "accept: matched above this share of the average point count (paper: 0.5)");
  v.Field("max_translation_sigma_m", &max_translation_sigma_m,
          "drop closures whose fit leaves a larger translation std in some direction (m); 0 = off");
  v.Field("cluster_route_m", &cluster_route_m,
          "closures are neighbours when both ends are this close along the route (m)");
  v.Field("consistency_translation_m", &consistency_translation_m,
          "neighbours agree within this translation (m) ...");
  v.Field("consistency_per_m", &consistency_per_m, "... plus this per metre of odometry (m/m)");
  v.Field("consistency_rotation_rad", &consistency_rotation_rad,
          "neighbours agree within this rotation (rad) ...");
  v.Field("consistency_rad_per_m", &consistency_rad_per_m,
          "... plus this per metre of odometry (rad/m)");
  v.Field("min_consistent_share", &min_consistent_share,
          "... and at least this share of its neighbours consistent");
  v.Field("min_consistent_neighbours", &min_consistent_neighbours,
          "keep a closure with at least this many consistent neighbours (0 = no check)");
}

void LidarLoopsOptions::Check() const {
  CheckGroup("search", search);
  CheckGroup("icp", icp);
  CheckGroup("global_search", global_search);
  Require(global_stride >= 0, "global_stride", "must be >= 0");
  Require(global_stride_without_radio >= 0, "global_stride_without_radio", "must be >= 0");
  Require(global_max_candidates >= 1, "global_max_candidates", "must be >= 1");
  Require(global_submap_keyframes >= 0, "global_submap_keyframes", "must be >= 0");
  Require(global_growth_per_m >= 0.0, "global_growth_per_m", "must be >= 0");
  Require(global_max_growth_m >= 0.0, "global_max_growth_m", "must be >= 0");
  Require(max_candidate_distance_m > 0.0, "max_candidate_distance_m", "must be > 0");
  Require(min_route_separation_m >= 0.0, "min_route_separation_m", "must be >= 0");
  Require(max_candidates_per_keyframe >= 1, "max_candidates_per_keyframe", "must be >= 1");
  Require(keyframe_stride >= 1, "keyframe_stride", "must be >= 1");
  Require(window_growth_per_m >= 0.0, "window_growth_per_m", "must be >= 0");
  Require(max_window_growth_m >= 0.0, "max_window_growth_m", "must be >= 0");
  Require(max_fitness_m2 > 0.0, "max_fitness_m2", "must be > 0");
  Require(min_matched_ratio >= 0.0 && min_matched_ratio <= 1.0, "min_matched_ratio",
          "must be in [0, 1]");
  Require(max_translation_sigma_m >= 0.0, "max_translation_sigma_m", "must be >= 0");
  Require(cluster_route_m > 0.0, "cluster_route_m", "must be > 0");
  Require(consistency_translation_m > 0.0, "consistency_translation_m", "must be > 0");
  Require(consistency_per_m >= 0.0, "consistency_per_m", "must be >= 0");
  Require(consistency_rotation_rad > 0.0, "consistency_rotation_rad", "must be > 0");
  Require(consistency_rad_per_m >= 0.0, "consistency_rad_per_m", "must be >= 0");
  Require(min_consistent_neighbours >= 0, "min_consistent_neighbours", "must be >= 0");
  Require(min_consistent_share >= 0.0 && min_consistent_share <= 1.0, "min_consistent_share",
          "must be in [0, 1]");
}

double WindowGrowth(double route_separation_m, const LidarLoopsOptions& options) {
  return std::min(options.max_window_growth_m,
                  options.window_growth_per_m * std::max(0.0, route_separation_m));
}

namespace {

// For every stride-th j, the earlier keyframes i nearest to it on the seed trajectory within
// max_m(route separation), at least min_route_separation_m after each other along the route
// and from j, at most max_count of them.
template <typename MaxDistance>
std::vector<std::pair<int, int>> NearestEarlier(const std::vector<std::optional<Se2>>& radio,
                                                const std::vector<double>& route_m, int stride,
                                                int max_count, double min_separation_m,
                                                const MaxDistance& max_m) {
  std::vector<std::pair<int, int>> out;
  const int n = static_cast<int>(radio.size());
  std::vector<std::pair<double, int>> near;
  for (int j = 0; j < n; j += stride) {
    if (!radio[j]) continue;
    near.clear();
    for (int i = 0; i < j; ++i) {
      if (!radio[i] || route_m[j] - route_m[i] < min_separation_m) continue;
      const double d_sq = (radio[i]->translation() - radio[j]->translation()).squaredNorm();
      const double limit_m = max_m(route_m[j] - route_m[i]);
      if (d_sq <= limit_m * limit_m) near.emplace_back(d_sq, i);
    }
    std::sort(near.begin(), near.end());
    std::vector<int> picked;
    for (const auto& [d_sq, i] : near) {
      bool separated = true;
      for (int p : picked) {
        if (std::abs(route_m[p] - route_m[i]) < min_separation_m) separated = false;
      }
      if (!separated) continue;
      picked.push_back(i);
      out.emplace_back(i, j);
      if (static_cast<int>(picked.size()) >= max_count) break;
    }
  }
  return out;
}

}  // namespace

std::vector<std::pair<int, int>> FindLoopCandidates(const std::vector<std::optional<Se2>>& radio,
                                                    const std::vector<double>& route_m,
                                                    const LidarLoopsOptions& options) {
  return NearestEarlier(radio, route_m, options.keyframe_stride,
                        options.max_candidates_per_keyframe, options.min_route_separation_m,
                        [&](double sep_m) {
                          return options.max_candidate_distance_m + WindowGrowth(sep_m, options);
                        });
}

double GlobalWindowGrowth(double route_separation_m, const LidarLoopsOptions& options) {
  return std::min(options.global_max_growth_m,
                  options.global_growth_per_m * std::max(0.0, route_separation_m));
}

std::vector<std::pair<int, int>> FindGlobalCandidates(const std::vector<std::optional<Se2>>& radio,
                                                      const std::vector<double>& route_m,
                                                      const LidarLoopsOptions& options) {
  if (options.global_stride <= 0) return {};
  return NearestEarlier(radio, route_m, options.global_stride, options.global_max_candidates,
                        options.min_route_separation_m, [&](double sep_m) {
                          return options.global_search.linear_window_m +
                                 GlobalWindowGrowth(sep_m, options);
                        });
}

namespace {

// Translation standard deviation and the well-constrained verdict of a matched closure.
void SetConstrained(const LidarLoopsOptions& options, LoopClosure* l) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(l->icp.covariance.topLeftCorner<2, 2>());
  l->max_translation_sigma_m = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  l->well_constrained = options.max_translation_sigma_m <= 0.0 ||
                        l->max_translation_sigma_m <= options.max_translation_sigma_m;
}

}  // namespace

LoopClosure MatchLoop(const std::vector<Eigen::Vector2d>& scan_i,
                      const std::vector<Eigen::Vector2d>& scan_j, const Se2& guess,
                      const LidarLoopsOptions& options) {
  LoopClosure best;
  best.i_from_j = guess;
  best.icp.fitness_m2 = std::numeric_limits<double>::infinity();
  best.avg_points = 0.5 * static_cast<double>(scan_i.size() + scan_j.size());
  if (scan_i.size() < 3 || scan_j.size() < 3) return best;
  const IcpTarget target(scan_i, options.icp);
  bool have = false;
  for (const CorrelativeMatch& seed : CorrelativeSearch(scan_i, scan_j, guess, options.search)) {
    const IcpResult icp = target.Align(scan_j, seed.target_from_source);
    const bool passes = AcceptMatch(icp, scan_i.size(), scan_j.size(), options.max_fitness_m2,
                                    options.min_matched_ratio);
    const bool better = !have || (passes && !best.passes_rule) ||
                        (passes == best.passes_rule && icp.fitness_m2 < best.icp.fitness_m2);
    if (better) {
      have = true;
      best.icp = icp;
      best.i_from_j = icp.target_from_source;
      best.passes_rule = passes;
      best.search_score = seed.score;
    }
  }
  best.guess_correction_m = (best.i_from_j.translation() - guess.translation()).norm();
  SetConstrained(options, &best);
  return best;
}

LoopClosure MatchGlobal(const LoopSubmap& submap, const std::vector<Eigen::Vector2d>& scan_j,
                        const Se2& guess, double window_growth_m,
                        const LidarLoopsOptions& options) {
  LoopClosure l;
  l.global = true;
  l.i_from_j = guess;
  l.icp.fitness_m2 = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> points;
  for (size_t m = 0; m < submap.scans.size(); ++m) {
    for (const auto& p : *submap.scans[m]) points.push_back(submap.centre_from_member[m] * p);
  }
  if (scan_j.size() < 3 || points.empty()) return l;
  BranchBoundOptions bnb = options.global_search;
  bnb.linear_window_m += window_growth_m;
  const std::optional<BranchBoundMatch> seed = BranchBoundSubmap(points, bnb).Match(scan_j, guess);
  if (!seed) return l;
  // Verified keyframe to keyframe, against the member the pose found lies nearest to.
  double best_sq = std::numeric_limits<double>::infinity();
  for (size_t m = 0; m < submap.scans.size(); ++m) {
    const double d_sq =
        (submap.centre_from_member[m].translation() - seed->target_from_source.translation())
            .squaredNorm();
    if (d_sq < best_sq && submap.scans[m]->size() >= 3) {
      best_sq = d_sq;
      l.i = static_cast<int>(m);
    }
  }
  if (!std::isfinite(best_sq)) return l;  // No member has the points to match against.
  const std::vector<Eigen::Vector2d>& scan_i = *submap.scans[l.i];
  const Se2 member_from_centre = submap.centre_from_member[l.i].Inverse();
  l.search_score = seed->score;
  l.avg_points = 0.5 * static_cast<double>(scan_i.size() + scan_j.size());
  l.icp =
      IcpTarget(scan_i, options.icp).Align(scan_j, member_from_centre * seed->target_from_source);
  l.i_from_j = l.icp.target_from_source;
  l.passes_rule = AcceptMatch(l.icp, scan_i.size(), scan_j.size(), options.max_fitness_m2,
                              options.min_matched_ratio);
  l.guess_correction_m =
      (l.i_from_j.translation() - (member_from_centre * guess).translation()).norm();
  SetConstrained(options, &l);
  return l;
}

void CheckLoopConsistency(const std::vector<Se2>& odom, const std::vector<double>& route_m,
                          const LidarLoopsOptions& o, std::vector<LoopClosure>* closures) {
  std::vector<LoopClosure>& c = *closures;
  const int n = static_cast<int>(c.size());
  auto eligible = [&](int a) { return c[a].passes_rule && c[a].well_constrained; };
  // Neighbour lists with the pairwise verdict (true = consistent).
  std::vector<std::vector<std::pair<int, bool>>> neighbours(n);
  for (int a = 0; a < n; ++a) {
    c[a].consistent = c[a].inconsistent = 0;
    c[a].accepted = false;
    if (!eligible(a)) continue;
    for (int b = 0; b < n; ++b) {
      // Closures sharing a keyframe are not independent evidence (one scan matched twice).
      if (a == b || !eligible(b) || c[a].i == c[b].i || c[a].j == c[b].j) continue;
      const double di = std::abs(route_m[c[a].i] - route_m[c[b].i]);
      const double dj = std::abs(route_m[c[a].j] - route_m[c[b].j]);
      if (di > o.cluster_route_m || dj > o.cluster_route_m) continue;
      // Cycle i_a -> i_b (odometry) -> j_b (closure b) -> j_a (odometry) vs closure a.
      const Se2 predicted =
          Between(odom[c[a].i], odom[c[b].i]) * c[b].i_from_j * Between(odom[c[b].j], odom[c[a].j]);
      const Se2 error = Between(c[a].i_from_j, predicted);
      const double used_m = di + dj;
      const bool ok =
          error.translation().norm() <=
              o.consistency_translation_m + o.consistency_per_m * used_m &&
          std::abs(error.theta()) <= o.consistency_rotation_rad + o.consistency_rad_per_m * used_m;
      neighbours[a].emplace_back(b, ok);
      (ok ? c[a].consistent : c[a].inconsistent) += 1;
    }
  }
  std::vector<bool> alive(n);
  for (int a = 0; a < n; ++a) alive[a] = eligible(a);
  if (o.min_consistent_neighbours > 0) {
    auto share = [&](int a) {
      const int total = c[a].consistent + c[a].inconsistent;
      return total > 0 ? static_cast<double>(c[a].consistent) / total : 0.0;
    };
    auto fails = [&](int a) {
      return c[a].consistent < o.min_consistent_neighbours || share(a) < o.min_consistent_share;
    };
    // Greedy consensus: drop the failing closure with the lowest consistent share (ties: more
    // inconsistent neighbours, then the earlier one), update its neighbours, repeat.
    while (true) {
      int worst = -1;
      for (int a = 0; a < n; ++a) {
        if (!alive[a] || !fails(a)) continue;
        if (worst < 0 || share(a) < share(worst) ||
            (share(a) == share(worst) && c[a].inconsistent > c[worst].inconsistent)) {
          worst = a;
        }
      }
      if (worst < 0) break;
      alive[worst] = false;
      for (int a = 0; a < n; ++a) {
        if (!alive[a]) continue;
        for (const auto& [b, ok] : neighbours[a]) {
          if (b == worst) (ok ? c[a].consistent : c[a].inconsistent) -= 1;
        }
      }
    }
  }
  for (int a = 0; a < n; ++a) c[a].accepted = alive[a];
}

namespace {

// Keyframes centre - k .. centre + k with a seed pose, placed by it in the centre's frame;
// `members` receives their keyframe indices.
LoopSubmap MakeSubmap(const std::vector<PreparedScan>& prepared,
                      const std::vector<std::optional<Se2>>& seed, int centre, int k,
                      std::vector<int>* members) {
  LoopSubmap out;
  members->clear();
  const int n = static_cast<int>(prepared.size());
  for (int m = std::max(0, centre - k); m <= std::min(n - 1, centre + k); ++m) {
    if (!seed[m]) continue;
    out.scans.push_back(&prepared[m].p_in_robot);
    out.centre_from_member.push_back(Between(*seed[centre], *seed[m]));
    members->push_back(m);
  }
  return out;
}

// A global match can land on a pair (i, j) that a seeded candidate or another submap already
// matched: of the closures of one pair that pass the rule, only the best fitting one keeps
// passing, so that a pair never counts twice in the graph or confirms itself in the
// consistency check. Returns how many were demoted.
int KeepBestOfEachPair(std::vector<LoopClosure>* tried) {
  std::map<std::pair<int, int>, size_t> best;
  int demoted = 0;
  for (size_t k = 0; k < tried->size(); ++k) {
    LoopClosure& l = (*tried)[k];
    if (!l.passes_rule) continue;
    const auto [it, inserted] = best.emplace(std::make_pair(l.i, l.j), k);
    if (inserted) continue;
    LoopClosure& other = (*tried)[it->second];
    LoopClosure& loser = l.icp.fitness_m2 < other.icp.fitness_m2 ? other : l;
    if (&loser == &other) it->second = k;
    loser.passes_rule = false;
    ++demoted;
  }
  return demoted;
}

}  // namespace

LoopSeed ParseLoopSeed(const std::string& radio) {
  if (radio == "used") return LoopSeed::kRadio;
  if (radio == "none") return LoopSeed::kNoRadio;
  throw InputError("--radio", 0, "'" + radio + "': expected used or none");
}

int EffectiveGlobalStride(const LidarLoopsOptions& options, LoopSeed seed) {
  return seed == LoopSeed::kNoRadio ? options.global_stride_without_radio : options.global_stride;
}

namespace {

// What the loop search knows at each keyframe.
struct KeyframeData {
  std::vector<PreparedScan> prepared;
  std::vector<Se2> odom;
  std::vector<double> route_m;  // Travelled odometry distance.
};

KeyframeData PrepareKeyframes(const std::vector<ScanPoints>& scans,
                              const std::vector<Keyframe>& keyframes,
                              const ScanPrepOptions& scan_prep, const Trajectory& odometry) {
  const size_t n = keyframes.size();
  KeyframeData d;
  d.prepared.resize(n);
  d.odom.resize(n);
  d.route_m.assign(n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    if (keyframes[k].scan_index < 0 || keyframes[k].scan_index >= static_cast<int>(scans.size())) {
      throw InputError("keyframes", 0, "keyframe " + std::to_string(k) + ": no such scan");
    }
    d.prepared[k] = PrepareScan(scans[keyframes[k].scan_index], scan_prep);
    const std::optional<Se2> o = InterpolateAt(odometry, keyframes[k].t_s);
    if (!o) {
      throw InputError("odometry", 0,
                       "keyframe at t_s=" + std::to_string(keyframes[k].t_s) +
                           " is outside the odometry time range");
    }
    d.odom[k] = *o;
    if (k > 0) {
      d.route_m[k] =
          d.route_m[k - 1] + (d.odom[k].translation() - d.odom[k - 1].translation()).norm();
    }
  }
  return d;
}

// The seed pose at each keyframe (nullopt outside the seed's time range).
std::vector<std::optional<Se2>> SeedPoses(const Trajectory& seed,
                                          const std::vector<Keyframe>& keyframes) {
  std::vector<std::optional<Se2>> out(keyframes.size());
  for (size_t k = 0; k < keyframes.size(); ++k) out[k] = InterpolateAt(seed, keyframes[k].t_s);
  return out;
}

// Appends a matched closure of keyframes (i, j) to result.tried with its statistics.
void Record(const KeyframeData& d, const std::vector<std::optional<Se2>>& seed,
            const LidarLoopsOptions& options, LoopClosure l, int i, int j,
            LidarLoopsResult* result) {
  l.i = i;
  l.j = j;
  l.radio_distance_m = (seed[i]->translation() - seed[j]->translation()).norm();
  l.route_separation_m = d.route_m[j] - d.route_m[i];
  result->num_pass_rule += l.passes_rule ? 1 : 0;
  result->num_fail_fitness += l.icp.fitness_m2 < options.max_fitness_m2 ? 0 : 1;
  result->num_degenerate += l.passes_rule && !l.well_constrained ? 1 : 0;
  result->tried.push_back(std::move(l));
}

// The global search from keyframe j over the submap centred on keyframe `centre`.
LoopClosure MatchGlobalPair(const KeyframeData& d, const std::vector<std::optional<Se2>>& seed,
                            const LidarLoopsOptions& options, int centre, int j, int* i) {
  std::vector<int> members;
  const LoopSubmap submap =
      MakeSubmap(d.prepared, seed, centre, options.global_submap_keyframes, &members);
  LoopClosure l =
      MatchGlobal(submap, d.prepared[j].p_in_robot, Between(*seed[centre], *seed[j]),
                  GlobalWindowGrowth(d.route_m[j] - d.route_m[centre], options), options);
  const bool found = l.search_score > 0.0;
  *i = found ? members[l.i] : centre;
  // The nearest member may be too close to j along the route to count as a loop.
  if (found && (*i >= j || d.route_m[j] - d.route_m[*i] < options.min_route_separation_m)) {
    l.passes_rule = false;
  }
  return l;
}

// The pairs (i, j) already tried by each search, over the seeds. Kept apart: the global
// search over the submap centred on i is not the window search's pair match (eleven scans
// and a wider window), so a pair the window search tried still gets its global search. On
// CARMEN aces without radio the window's nearest keyframe by seed is the wrong one after
// metres of chain drift, and only the submap around it reaches the right one (the LiDAR-only
// line of docs/results.md; LidarLoopsTest.GlobalSearchRunsWhereTheWindowSearchTriedThePair).
struct TriedPairs {
  std::set<std::pair<int, int>> window, global;
};

// Matches the candidates of one seed: the window around it (growing along the route), then
// the global search (EffectiveGlobalStride). Pairs in `done` that an earlier seed proposed to
// the same search are not tried again; the new ones are added to it.
void SearchFromSeed(const KeyframeData& d, const std::vector<std::optional<Se2>>& seed,
                    const LidarLoopsOptions& options, LoopSeed kind, TriedPairs* done,
                    LidarLoopsResult* result) {
  LidarLoopsOptions o = options;
  o.global_stride = EffectiveGlobalStride(options, kind);
  const size_t first_new = result->tried.size();
  std::vector<std::pair<int, int>> candidates, global;
  for (const auto& pair : FindLoopCandidates(seed, d.route_m, o)) {
    if (done->window.insert(pair).second) candidates.push_back(pair);
  }
  for (const auto& pair : FindGlobalCandidates(seed, d.route_m, o)) {
    if (done->global.insert(pair).second) global.push_back(pair);
  }
  result->num_candidates += static_cast<int>(candidates.size());
  result->num_global += static_cast<int>(global.size());
  Progress progress("rs-lidar-loops: matching", candidates.size() + global.size());
  size_t matched = 0;
  for (const auto& [i, j] : candidates) {
    LidarLoopsOptions pair_options = o;
    pair_options.search.linear_window_m += WindowGrowth(d.route_m[j] - d.route_m[i], o);
    Record(d, seed, o,
           MatchLoop(d.prepared[i].p_in_robot, d.prepared[j].p_in_robot,
                     Between(*seed[i], *seed[j]), pair_options),
           i, j, result);
    progress.Update(++matched);
  }
  for (const auto& [centre, j] : global) {
    int i = centre;
    LoopClosure l = MatchGlobalPair(d, seed, o, centre, j, &i);
    result->num_global_found += l.search_score > 0.0 ? 1 : 0;
    Record(d, seed, o, std::move(l), i, j, result);
    progress.Update(++matched);
  }
  progress.Done();
  for (size_t k = first_new; k < result->tried.size(); ++k) {
    result->tried[k].chain_seeded = kind == LoopSeed::kNoRadio;
  }
}

// Drops (passes_rule = false, radio_vetoed) the chain-seeded closures passing the rule whose
// length differs from the radio trajectory's distance between their ends by more than the
// radio-seeded candidates' gate (LidarLoopsOptions::chain_seed). Returns how many.
int VetoByRadio(const KeyframeData& d, const std::vector<std::optional<Se2>>& radio,
                const LidarLoopsOptions& options, std::vector<LoopClosure>* tried) {
  int vetoed = 0;
  for (LoopClosure& l : *tried) {
    // Degenerate closures are dropped anyway (and counted as such).
    if (!l.chain_seeded || !l.passes_rule || !l.well_constrained || !radio[l.i] || !radio[l.j]) {
      continue;
    }
    const double radio_m = (radio[l.i]->translation() - radio[l.j]->translation()).norm();
    const double gate_m =
        options.max_candidate_distance_m + WindowGrowth(d.route_m[l.j] - d.route_m[l.i], options);
    if (std::abs(radio_m - l.i_from_j.translation().norm()) <= gate_m) continue;
    l.passes_rule = false;
    l.radio_vetoed = true;
    ++vetoed;
  }
  return vetoed;
}

Constraint ClosureConstraint(const LoopClosure& l, const std::vector<Keyframe>& keyframes) {
  Constraint c;
  c.type = Constraint::Type::kSe2;
  c.source = "lidar-loop";
  c.t_i_s = keyframes[l.i].t_s;
  c.t_j_s = keyframes[l.j].t_s;
  c.i_from_j = l.i_from_j;
  c.information = l.icp.information;
  c.attributes = {{"fitness", l.icp.fitness_m2},
                  {"inliers", l.icp.num_matched},
                  {"avg_points", l.avg_points},
                  {"search_score", l.search_score},
                  {"radio_distance_m", l.radio_distance_m},
                  {"route_separation_m", l.route_separation_m},
                  {"guess_correction_m", l.guess_correction_m},
                  {"max_translation_sigma_m", l.max_translation_sigma_m},
                  {"global", l.global ? 1 : 0},
                  {"chain_seeded", l.chain_seeded ? 1 : 0},
                  {"consistent", l.consistent},
                  {"inconsistent", l.inconsistent}};
  return c;
}

}  // namespace

LidarLoopsResult RunLidarLoops(const std::vector<ScanPoints>& scans,
                               const std::vector<Keyframe>& keyframes,
                               const ScanPrepOptions& scan_prep,
                               const std::vector<LoopSeedTrajectory>& seeds,
                               const Trajectory& odometry, const LidarLoopsOptions& options) {
  LidarLoopsResult result;
  const KeyframeData d = PrepareKeyframes(scans, keyframes, scan_prep, odometry);
  TriedPairs done;
  for (const LoopSeedTrajectory& seed : seeds) {
    SearchFromSeed(d, SeedPoses(*seed.trajectory, keyframes), options, seed.kind, &done, &result);
  }
  if (!seeds.empty() && seeds.front().kind == LoopSeed::kRadio) {
    result.num_radio_vetoed =
        VetoByRadio(d, SeedPoses(*seeds.front().trajectory, keyframes), options, &result.tried);
    result.num_pass_rule -= result.num_radio_vetoed;
  }
  result.num_pass_rule -= KeepBestOfEachPair(&result.tried);
  CheckLoopConsistency(d.odom, d.route_m, options, &result.tried);
  for (const LoopClosure& l : result.tried) {
    if (!l.accepted) continue;
    result.num_global_accepted += l.global ? 1 : 0;
    result.constraints.push_back(ClosureConstraint(l, keyframes));
    ++result.num_accepted;
  }
  return result;
}

std::vector<LoopSeedTrajectory> LoopSeeds(const Trajectory& seed, LoopSeed kind,
                                          const Trajectory* chain,
                                          const LidarLoopsOptions& options) {
  std::vector<LoopSeedTrajectory> seeds = {{&seed, kind}};
  if (chain != nullptr && kind == LoopSeed::kRadio && options.chain_seed) {
    seeds.push_back({chain, LoopSeed::kNoRadio});
  }
  return seeds;
}

LidarLoopsResult RunLidarLoops(const std::vector<ScanPoints>& scans,
                               const std::vector<Keyframe>& keyframes,
                               const ScanPrepOptions& scan_prep, const Trajectory& seed_trajectory,
                               const Trajectory& odometry, const LidarLoopsOptions& options,
                               LoopSeed seed) {
  return RunLidarLoops(scans, keyframes, scan_prep, {{&seed_trajectory, seed}}, odometry, options);
}

std::string LidarLoopsStatsJson(const LidarLoopsResult& r) {
  std::ostringstream out;
  out << "{\"statistics\": {\"num_candidates\": " << r.num_candidates
      << ", \"num_pass_rule\": " << r.num_pass_rule
      << ", \"num_fail_fitness\": " << r.num_fail_fitness
      << ", \"num_degenerate\": " << r.num_degenerate << ", \"num_accepted\": " << r.num_accepted
      << ", \"num_rejected_by_consistency\": "
      << (r.num_pass_rule - r.num_degenerate - r.num_accepted)
      << ", \"num_global\": " << r.num_global << ", \"num_global_found\": " << r.num_global_found
      << ", \"num_global_accepted\": " << r.num_global_accepted
      << ", \"num_radio_vetoed\": " << r.num_radio_vetoed << "}}";
  return out.str();
}

}  // namespace rs
