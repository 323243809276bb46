// rs-lidar-loops: LiDAR loop closures seeded by the Radio SLAM trajectory.
#include <cstdio>
#include <string>
#include <vector>

#include "pipeline/app/stage.h"
#include "pipeline/io/formats.h"
#include "pipeline/lidar/lidar_loops.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-lidar-loops",
      "Finds keyframe pairs that the Radio SLAM trajectory places close together but that are\n"
      "far apart along the route, matches them coarse-to-fine (correlative search, then ICP)\n"
      "from the radio guess, accepts a match when fitness < 0.1 and matched points > half the\n"
      "average point count (paper) and when neighbouring closures agree with it through the\n"
      "odometry chain. Writes the accepted closures (source 'lidar-loop').",
      "lidar_loops",
      {{"scans", "scans.json from rs-parse"},
       {"points", "scans.ply from rs-parse"},
       {"keyframes", "keyframes JSON from rs-lidar-odometry"},
       {"trajectory", "Radio SLAM trajectory JSON (e.g. traj_wifi.json)"},
       {"odometry", "odometry.bin (or .json) from rs-parse"},
       {"chain-trajectory",
        "optional: the ICP chain's trajectory (traj_icp.json); with radio and "
        "lidar_loops.chain_seed, its candidates are searched too, as without radio",
        false},
       rs::ValueFlag("radio", "USED",
                     "used (default): --trajectory comes from Radio SLAM; none: the campaign "
                     "has no radio, --trajectory from the ICP chain alone "
                     "(lidar_loops.global_stride_without_radio applies)"),
       {"out", "loop closure constraints JSON", true, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::LidarLoopsOptions>(spec, args);
    const rs::LoopSeed seed = rs::ParseLoopSeed(args.Has("radio") ? args.Get("radio") : "used");
    const auto scans = rs::ReadScans(args.Get("scans"), args.Get("points"));
    rs::ScanPrepOptions scan_prep;  // As rs-lidar-odometry prepared the keyframes.
    const auto keyframes = rs::ReadKeyframesJson(args.Get("keyframes"), &scans, &scan_prep);
    const auto radio = rs::ReadTrajectoryJson(args.Get("trajectory"));
    const auto odometry = rs::ReadTrajectory(args.Get("odometry"));
    // The chain is read only when lidar_loops.chain_seed uses it.
    const bool has_chain = args.Has("chain-trajectory") && options.chain_seed;
    const rs::Trajectory chain =
        has_chain ? rs::ReadTrajectoryJson(args.Get("chain-trajectory")) : rs::Trajectory();
    const rs::LidarLoopsResult result = rs::RunLidarLoops(
        scans, keyframes, scan_prep,
        rs::LoopSeeds(radio, seed, has_chain ? &chain : nullptr, options), odometry, options);
    rs::WriteConstraintsJson(
        args.Get("out"), result.constraints,
        rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args)),
        rs::LidarLoopsStatsJson(result));
    std::fprintf(stderr,
                 "rs-lidar-loops: %d candidates, %d pass fitness/inlier rule (%d fail "
                 "fitness < %g), %d of them degenerate, %d accepted after the consistency "
                 "check (global search: %d submaps searched, %d poses found, %d accepted; %d "
                 "ICP-chain seeded closures vetoed by radio)\n",
                 result.num_candidates + result.num_global, result.num_pass_rule,
                 result.num_fail_fitness, options.max_fitness_m2, result.num_degenerate,
                 result.num_accepted, result.num_global, result.num_global_found,
                 result.num_global_accepted, result.num_radio_vetoed);
  });
}
