// rs-lidar-odometry: keyframes + ICP odometry chain (Radio+LiDAR SLAM front end).
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/io/formats.h"
#include "pipeline/lidar/lidar_odometry.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-lidar-odometry",
      "Prepares the LiDAR scans, selects keyframes by travelled distance / rotation / time,\n"
      "and registers consecutive keyframes with point-to-line ICP seeded by odometry. Writes\n"
      "one SE2 constraint per keyframe pair (source 'icp', or 'odometry-fallback' when the\n"
      "match is poor even against a submap of recent keyframes), skip edges to keyframe n - h for "
      "each h in skip_hops ('icp-skip'), and\n"
      "the keyframe list (radioslam.keyframes) for the later LiDAR stages.",
      "lidar_odometry",
      {{"scans", "scans.json from rs-parse"},
       {"points", "scans.ply from rs-parse"},
       {"odometry", "odometry.bin (or .json) from rs-parse"},
       {"out-constraints", "ICP chain constraints JSON", true, true},
       {"out-keyframes", "keyframes JSON", true, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::LidarOdometryOptions>(spec, args);
    const auto scans = rs::ReadScans(args.Get("scans"), args.Get("points"));
    if (scans.empty()) {
      throw rs::InputError(args.Get("scans"), 0,
                           "scans: empty list (a campaign without LiDAR runs with LIDAR=0)");
    }
    std::vector<double> session_starts_s;
    const auto odometry = rs::ReadTrajectory(args.Get("odometry"), &session_starts_s);
    const rs::LidarOdometryResult result =
        rs::RunLidarOdometry(scans, odometry, options, session_starts_s);
    const rs::Provenance provenance =
        rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args));
    rs::WriteConstraintsJson(args.Get("out-constraints"), result.constraints, provenance,
                             rs::LidarOdometryStatsJson(result));
    rs::WriteKeyframesJson(args.Get("out-keyframes"), result.keyframes, options.scan_prep,
                           provenance);
    std::fprintf(stderr,
                 "rs-lidar-odometry: %zu scans, %zu keyframes, %d ICP (%d against the local "
                 "map, %d rescued by the submap, %d by its correlative search), %d odometry "
                 "fallbacks, %d pair "
                 "matches failing fitness < %g, mean fitness %.4f m^2; %d skip edges (%d "
                 "rejected)\n",
                 scans.size(), result.keyframes.size(), result.num_icp, result.num_local_map,
                 result.num_submap, result.num_correlative, result.num_fallback,
                 result.num_rejected_fitness, options.max_fitness_m2, result.mean_fitness_m2,
                 result.num_skip, result.num_skip_rejected);
  });
}
