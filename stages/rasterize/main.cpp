// rs-rasterize: occupancy grid map (map_server PGM/YAML, PNG, point cloud), comparisons and
// map quality against a known floor plan.
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/io/campaign.h"
#include "pipeline/io/formats.h"
#include "pipeline/map/rasterize.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-rasterize",
      "Builds a log-odds occupancy grid from the keyframe scans at the poses of --trajectory\n"
      "and writes map.pgm + map.yaml (ROS map_server), map.png and map_cloud.ply into\n"
      "--out-dir. Each --compare NAME=traj.json (repeatable) adds a map from that trajectory\n"
      "to map_compare.png; --walls walls.csv adds map_quality.json for every map.",
      "rasterize",
      {{"scans", "scans.json from rs-parse"},
       {"points", "scans.ply from rs-parse"},
       {"keyframes", "keyframes JSON from rs-lidar-odometry"},
       {"trajectory", "trajectory JSON of the map (e.g. the Radio+LiDAR SLAM result)"},
       {"out-dir", "output directory", true, true},
       {"walls", "true floor plan walls.csv (simulated worlds)", false},
       {"compare", "NAME=trajectory.json to compare with (repeatable)", false, false, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::RasterizeOptions>(spec, args);
    std::vector<std::string> inputs = {args.Get("scans"), args.Get("points"), args.Get("keyframes"),
                                       args.Get("trajectory")};
    const auto scans = rs::ReadScans(args.Get("scans"), args.Get("points"));
    const auto keyframes = rs::ReadKeyframesJson(args.Get("keyframes"), &scans);
    const auto trajectory = rs::ReadTrajectoryJson(args.Get("trajectory"));
    std::vector<rs::NamedTrajectory> compare;
    for (const std::string& c : args.GetAll("compare")) {
      const size_t eq = c.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == c.size()) {
        throw rs::InputError("--compare", 0, "'" + c + "': expected NAME=trajectory.json");
      }
      compare.push_back({c.substr(0, eq), rs::ReadTrajectoryJson(c.substr(eq + 1))});
      inputs.push_back(c.substr(eq + 1));
    }
    std::vector<rs::Segment> walls;
    if (!args.Get("walls").empty()) {
      walls = rs::ReadWallsCsv(args.Get("walls"));
      inputs.push_back(args.Get("walls"));
    }
    const rs::RasterizeSummary summary =
        rs::RunRasterize(scans, keyframes, trajectory, compare, walls, options, args.Get("out-dir"),
                         rs::StageProvenance(spec, args, options, inputs));
    for (const auto& m : summary.maps) {
      std::fprintf(stderr, "rs-rasterize: %s: %d scans", m.name.c_str(), m.scans_used);
      if (m.has_quality) {
        std::fprintf(stderr, ", %.1f%% occupied cells near walls, %.1f%% of walls observed",
                     100 * m.quality.occupied_near_wall_share, 100 * m.quality.observed_wall_share);
      }
      std::fprintf(stderr, "\n");
    }
  });
}
