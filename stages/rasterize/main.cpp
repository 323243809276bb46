// rs-rasterize: occupancy grid map (map_server PGM/YAML, PNG, point cloud), comparisons and
// map quality against a known floor plan.
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/eval/map_quality.h"
#include "pipeline/io/campaign.h"
#include "pipeline/io/formats.h"
#include "pipeline/map/rasterize.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-rasterize",
      "Builds a log-odds occupancy grid from the keyframe scans at the poses of --trajectory\n"
      "(range limits and mounting of the keyframes' scan_prep) and writes map.pgm + map.yaml\n"
      "(ROS map_server), map.png and map_cloud.ply into --out-dir. Each --compare\n"
      "NAME=traj.json (repeatable) adds a map from that trajectory to map_compare.png;\n"
      "--walls walls.csv adds map_quality.json for every map.",
      "rasterize",
      {{"scans", "scans.json from rs-parse"},
       {"points", "scans.ply from rs-parse"},
       {"keyframes", "keyframes JSON from rs-lidar-odometry"},
       {"trajectory", "trajectory JSON of the map (e.g. the Radio+LiDAR SLAM result)"},
       {"out-dir", "output directory", true, true},
       {"compare", "NAME=trajectory.json to compare with (repeatable)", false, false, true},
       {"walls", "true floor plan walls.csv (simulated worlds)", false}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::RasterizeOptions>(spec, args);
    const auto scans = rs::ReadScans(args.Get("scans"), args.Get("points"));
    rs::ScanPrepOptions scan_prep;  // As rs-lidar-odometry prepared the keyframes.
    const auto keyframes = rs::ReadKeyframesJson(args.Get("keyframes"), &scans, &scan_prep);
    std::vector<rs::NamedTrajectory> compare;
    for (const auto& [name, path] : rs::GetNamedPaths(spec, args, "compare")) {
      compare.push_back({name, {}, {}});
      compare.back().trajectory = rs::ReadTrajectoryJson(path, &compare.back().segment_starts_s);
    }
    std::vector<double> segment_starts_s;  // No scan is posed across a session gap.
    const rs::Trajectory trajectory =
        rs::ReadTrajectoryJson(args.Get("trajectory"), &segment_starts_s);
    const rs::RasterizeResult result = rs::RunRasterize(scans, keyframes, scan_prep, trajectory,
                                                        compare, options, segment_starts_s);
    std::vector<rs::NamedMapQuality> quality;
    if (!args.Get("walls").empty()) {
      quality = rs::EvaluateMaps(result, rs::ReadWallsCsv(args.Get("walls")), options);
    }
    const rs::Provenance provenance =
        rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args));
    rs::WriteRasterizeOutputs(args.Get("out-dir"), result, options.grid);
    if (!quality.empty()) {
      rs::WriteMapQualityJson(args.Get("out-dir") + "/map_quality.json", quality, options,
                              provenance);
    }
    for (size_t m = 0; m < result.maps.size(); ++m) {
      std::fprintf(stderr, "rs-rasterize: %s: %d scans", result.maps[m].name.c_str(),
                   result.maps[m].scans_used);
      if (!quality.empty()) {
        std::fprintf(stderr, ", %.1f%% occupied cells near walls, %.1f%% of walls observed",
                     100 * quality[m].quality.occupied_near_wall_share,
                     100 * quality[m].quality.observed_wall_share);
      }
      std::fprintf(stderr, "\n");
    }
  });
}
