// LiDAR loop closures seeded by the Radio SLAM trajectory (the paper's Radio+LiDAR SLAM):
// keyframe pairs that the radio trajectory places close together but that lie far apart
// along the route are matched coarse-to-fine (correlative search, then ICP), accepted by the
// paper's rule (fitness < 0.1 and matched > half the average point count) and then by a
// geometric consistency check against the odometry chain, so no single wrong match passes.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/lidar/branch_bound.h"
#include "pipeline/lidar/correlative.h"
#include "pipeline/lidar/icp.h"
#include "pipeline/lidar/keyframes_io.h"
#include "pipeline/lidar/scan_prep.h"

namespace rs {

struct LidarLoopsOptions {
  // Candidate pairs: the radio trajectory places them at most this far apart (m) ...
  double max_candidate_distance_m = 4.0;
  // ... and at least this far apart along the route (odometry travelled distance) (m).
  double min_route_separation_m = 10.0;
  // Per keyframe j, the nearest (by radio distance) earlier keyframes tried, taken at least
  // min_route_separation_m apart from each other along the route.
  int max_candidates_per_keyframe = 1;
  // Only every n-th keyframe is tried as the later end j of a loop.
  int keyframe_stride = 1;
  // Growing window: a seed trajectory without radio (the ICP chain of RADIO=0) drifts with
  // the route between the two ends, so the candidate distance and the correlative search's
  // translation window each grow by this per metre of route separation (m/m) ...
  double window_growth_per_m = 0.01;
  // ... by at most this (m).
  double max_window_growth_m = 3.0;
  CorrelativeOptions search;  // Group "search": coarse search around the radio guess.
  // Global search (Cartographer's branch and bound, branch_bound.h), beside the candidates
  // above, for a seed that drifted metres (the ICP chain without radio) or poor radio: every
  // global_stride-th keyframe j is searched against submaps centred on earlier keyframes i
  // (nearest first by seed distance, taken min_route_separation_m apart along the route) whose
  // seed position lies within global_search.linear_window_m plus global_growth_per_m per metre
  // of route separation (at most global_max_growth_m) of j's; the window of the search grows
  // likewise. The best pose seeds ICP against keyframe i and is judged by the same rule and
  // consistency check. 0 disables. Off by default: on the building world it accepts a wrong
  // closure (tests/stages/regression_test.cc); on CARMEN aces without radio it closes loops
  // that nothing else finds.
  int global_stride = 0;
  // The global_stride used instead when the campaign has no radio (rs-lidar-loops --radio
  // none, which `make run RADIO=0` passes to both passes): the seed is then the ICP chain or a
  // trajectory optimized from it, and nothing else finds loops after metres of drift. On CARMEN
  // aces without radio it is what closes the loops (docs/results.md, carmen-aces-lidar-only).
  int global_stride_without_radio = 1;
  // With radio, also search around the ICP chain (rs-lidar-loops --chain-trajectory, which
  // `make run` passes to both passes), as without radio (window growing along the route, and
  // the global search of global_stride_without_radio), and join its candidates with the radio
  // seeded ones: radio then only adds candidates (the radio-seeded search alone finds fewer
  // and worse closures on CARMEN aces and intel than the LiDAR-only one; docs/results.md).
  // Off by default: measured by hand, it lowered the CARMEN errors (aces, intel) and kept the
  // small world, but raised the building world's (every added closure true within 0.1 m).
  // Radio keeps its say: a chain-seeded closure passing the rule is dropped when the radio
  // trajectory's distance between its ends and the closure's differ by more than
  // max_candidate_distance_m plus the window growth (the radio-seeded candidates' own gate);
  // the global search otherwise closes aliased places (8 m apart on the small world).
  bool chain_seed = false;
  int global_max_candidates = 2;  // Submaps searched per keyframe j.
  // A submap: keyframes i - global_submap_keyframes .. i + global_submap_keyframes, placed in
  // keyframe i's frame by the seed trajectory.
  int global_submap_keyframes = 5;
  double global_growth_per_m = 0.05;  // (m/m)
  double global_max_growth_m = 8.0;   // (m)
  BranchBoundOptions global_search;   // Group "global_search".
  IcpOptions icp;                     // Group "icp": fine alignment from each coarse result.
  // Paper's acceptance rule: fitness below this (m^2) ...
  double max_fitness_m2 = 0.1;
  // ... and matched points above this share of the two scans' average point count.
  double min_matched_ratio = 0.5;
  // A closure whose fit leaves a translation standard deviation above this in some direction
  // (corridors: the match cannot tell where along it) is not used (m); 0 disables.
  double max_translation_sigma_m = 0.03;
  // Two closures are neighbours when both their ends are this close along the route (m)
  // and they share neither keyframe.
  double cluster_route_m = 8.0;
  // Neighbours are consistent when the loop closure -> odometry -> closure^-1 -> odometry
  // closes within this translation (m) plus consistency_per_m per metre of odometry used ...
  double consistency_translation_m = 0.3;
  double consistency_per_m = 0.05;
  // ... and this rotation (rad) plus consistency_rad_per_m per metre of odometry used.
  double consistency_rotation_rad = 0.1;
  double consistency_rad_per_m = 0.01;
  // A closure is kept with at least this many consistent neighbours and at least
  // min_consistent_share of its neighbours consistent; failing closures are dropped one at a
  // time, lowest share first, and the survivors' counts updated (greedy consensus). Wrong
  // matches in aliased corridors agree with each other but not with the correct ones.
  // min_consistent_neighbours 0 disables the check (every closure passing the rule is kept).
  int min_consistent_neighbours = 1;
  double min_consistent_share = 0.75;

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct LoopClosure {
  int i = 0, j = 0;  // Keyframe indices, i < j.
  Se2 i_from_j;
  IcpResult icp;
  double avg_points = 0.0;
  double search_score = 0.0;      // Correlative score of the seed that won.
  double radio_distance_m = 0.0;  // ||p_i - p_j|| on the radio trajectory.
  double route_separation_m = 0.0;
  double guess_correction_m = 0.0;  // Translation between radio guess and result.
  bool global = false;              // Found by the global branch-and-bound search.
  bool chain_seeded = false;        // Proposed by the ICP chain seed, not by radio.
  bool radio_vetoed = false;        // Chain seeded, and the radio trajectory disagrees.
  bool passes_rule = false;
  bool well_constrained = true;  // Largest translation std of the fit <= the option.
  double max_translation_sigma_m = 0.0;
  int consistent = 0, inconsistent = 0;
  bool accepted = false;
};

// Growth of the candidate distance and search window for ends route_separation_m apart (m).
double WindowGrowth(double route_separation_m, const LidarLoopsOptions& options);

// Candidate keyframe pairs (i < j). `radio` holds the radio pose at each keyframe (nullopt
// when unknown); `route_m` the travelled distance at each keyframe.
std::vector<std::pair<int, int>> FindLoopCandidates(const std::vector<std::optional<Se2>>& radio,
                                                    const std::vector<double>& route_m,
                                                    const LidarLoopsOptions& options);

// Growth of the global search's window for ends route_separation_m apart (m).
double GlobalWindowGrowth(double route_separation_m, const LidarLoopsOptions& options);

// Global candidate pairs (i < j, submap centre i): empty when global_stride is 0.
std::vector<std::pair<int, int>> FindGlobalCandidates(const std::vector<std::optional<Se2>>& radio,
                                                      const std::vector<double>& route_m,
                                                      const LidarLoopsOptions& options);

// A submap for the global search: member scans (points in their own frames) and their poses
// in the frame of the submap's centre.
struct LoopSubmap {
  std::vector<const std::vector<Eigen::Vector2d>*> scans;
  std::vector<Se2> centre_from_member;
};

// Matches scan_j globally: branch and bound over the submap within the window around `guess`
// (centre_from_j) grown by window_growth_m, then ICP against the member nearest to the pose
// found, judged as MatchLoop judges (global = true; i = that member's index in the submap,
// i_from_j relative to it).
LoopClosure MatchGlobal(const LoopSubmap& submap, const std::vector<Eigen::Vector2d>& scan_j,
                        const Se2& guess, double window_growth_m, const LidarLoopsOptions& options);

// Matches one candidate pair: correlative search around `guess` (i_from_j), ICP from each
// seed, keeps the best passing seed (or the lowest-fitness one).
LoopClosure MatchLoop(const std::vector<Eigen::Vector2d>& scan_i,
                      const std::vector<Eigen::Vector2d>& scan_j, const Se2& guess,
                      const LidarLoopsOptions& options);

// Sets accepted (and the consistent / inconsistent neighbour counts among the accepted) of
// closures that pass the rule and are well constrained, using odometry poses `odom` and travelled
// distance `route_m` at each keyframe.
void CheckLoopConsistency(const std::vector<Se2>& odom, const std::vector<double>& route_m,
                          const LidarLoopsOptions& options, std::vector<LoopClosure>* closures);

struct LidarLoopsResult {
  std::vector<LoopClosure> tried;       // Every candidate, in candidate order.
  std::vector<Constraint> constraints;  // Accepted closures (source "lidar-loop").
  int num_candidates = 0, num_pass_rule = 0, num_degenerate = 0, num_accepted = 0;
  int num_fail_fitness = 0;     // Candidates whose best match fails fitness < max_fitness_m2.
  int num_global = 0;           // Global searches run ...
  int num_global_found = 0;     // ... returning a pose above global_search.min_score ...
  int num_global_accepted = 0;  // ... and accepted closures among them.
  int num_radio_vetoed = 0;     // Chain-seeded closures passing the rule that radio vetoed.
};

// Where the seed trajectory of RunLidarLoops comes from (rs-lidar-loops --radio).
enum class LoopSeed {
  kRadio,    // A Radio SLAM trajectory, or one optimised from its closures (the paper).
  kNoRadio,  // The campaign has no radio: the ICP chain, or a trajectory optimised from it.
};

// The --radio flag value: "used" -> kRadio, "none" -> kNoRadio; anything else is an InputError
// naming --radio.
LoopSeed ParseLoopSeed(const std::string& radio);

// The global search stride RunLidarLoops applies: global_stride with radio,
// global_stride_without_radio without (nothing else finds loops after metres of drift).
int EffectiveGlobalStride(const LidarLoopsOptions& options, LoopSeed seed);

// One trajectory the candidate pairs are searched around, and what it is.
struct LoopSeedTrajectory {
  const Trajectory* trajectory = nullptr;
  LoopSeed kind = LoopSeed::kRadio;
};

// The union of the searches around several seeds (say, the WiFi SLAM trajectory and the ICP
// chain, so that radio only adds candidates): each seed's window and global candidates, a pair
// tried once by each search (window, global; from the first seed that proposes it to that
// search), then one consistency check over all.
LidarLoopsResult RunLidarLoops(const std::vector<ScanPoints>& scans,
                               const std::vector<Keyframe>& keyframes,
                               const ScanPrepOptions& scan_prep,
                               const std::vector<LoopSeedTrajectory>& seeds,
                               const Trajectory& odometry, const LidarLoopsOptions& options);

// The seeds RunLidarLoops searches: `seed` (of kind `kind`), then the ICP chain `chain` when
// given, seed is a radio one and options.chain_seed is set.
std::vector<LoopSeedTrajectory> LoopSeeds(const Trajectory& seed, LoopSeed kind,
                                          const Trajectory* chain,
                                          const LidarLoopsOptions& options);

// `scan_prep` is the preparation the keyframes were selected with (from keyframes.json);
// `seed_trajectory` places the keyframes for the candidate search (see LoopSeed).
LidarLoopsResult RunLidarLoops(const std::vector<ScanPoints>& scans,
                               const std::vector<Keyframe>& keyframes,
                               const ScanPrepOptions& scan_prep, const Trajectory& seed_trajectory,
                               const Trajectory& odometry, const LidarLoopsOptions& options,
                               LoopSeed seed = LoopSeed::kRadio);

std::string LidarLoopsStatsJson(const LidarLoopsResult& result);

}  // namespace rs
