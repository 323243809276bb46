// The rasterize stage's library entry: occupancy grid maps from scans at trajectory poses,
// map_server export, probability PNG, merged point cloud, side-by-side comparison of maps
// from other trajectories, and map quality against a known floor plan.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/io/provenance.h"
#include "pipeline/lidar/keyframes_io.h"
#include "pipeline/map/map_quality.h"
#include "pipeline/map/occupancy.h"

namespace rs {

struct RasterizeOptions {
  OccupancyOptions grid;  // Group "grid".
  // Use only the keyframe scans (true) or every scan inside the trajectory's time range.
  bool keyframes_only = true;
  // Returns closer / farther than these are not integrated (m).
  double range_min_m = 0.1;
  double range_max_m = 20.0;
  // Sensor mounting [x_m, y_m, theta_rad]; empty = from the scan metadata.
  std::vector<double> robot_from_sensor;
  // Map quality: distance to a true wall within which a cell or wall sample counts (m) ...
  double wall_tolerance_m = 0.10;
  // ... and the sampling step along true walls (m).
  double wall_sample_m = 0.05;
  // Caption of the main map in the comparison image.
  std::string label = "Radio+LiDAR SLAM";

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct NamedTrajectory {
  std::string name;
  Trajectory trajectory;
};

// Scans (keyframes only, or all) posed by interpolating `trajectory` at their times; scans
// outside its time range are skipped (counted in *skipped).
std::vector<PosedScan> PoseScans(const std::vector<ScanPoints>& scans,
                                 const std::vector<Keyframe>& keyframes,
                                 const Trajectory& trajectory, const RasterizeOptions& options,
                                 int* skipped);

struct RasterizeSummary {
  struct Map {
    std::string name;
    int scans_used = 0, scans_skipped = 0;
    bool has_quality = false;
    MapQuality quality;
  };
  std::vector<Map> maps;  // Main map first, then the comparison maps.
};

// Writes into out_dir: map.pgm, map.yaml, map.png, map_cloud.ply; with comparison
// trajectories also map_compare_<k>.png and map_compare.png (comparison maps, then the main
// map, side by side, on a common grid); with walls, map_quality.json for every map.
RasterizeSummary RunRasterize(const std::vector<ScanPoints>& scans,
                              const std::vector<Keyframe>& keyframes, const Trajectory& trajectory,
                              const std::vector<NamedTrajectory>& compare,
                              const std::vector<Segment>& walls, const RasterizeOptions& options,
                              const std::string& out_dir, const Provenance& provenance);

}  // namespace rs
