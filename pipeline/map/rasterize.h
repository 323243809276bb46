// The rasterize stage's library entry: occupancy grid maps from scans at trajectory poses, and
// the files of a map (map_server export, probability PNG, merged point cloud, side-by-side
// comparison of maps from other trajectories). Map quality against a floor plan is
// evaluation: pipeline/eval/map_quality.h.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/lidar/keyframes_io.h"
#include "pipeline/lidar/scan_prep.h"
#include "pipeline/map/occupancy.h"

namespace rs {

struct RasterizeOptions {
  OccupancyOptions grid;  // Group "grid".
  // Use only the keyframe scans (true) or every scan inside the trajectory's time range.
  bool keyframes_only = true;
  // Map quality (rs-rasterize --walls, pipeline/eval/map_quality.h): distance to a true wall
  // within which a cell or wall sample counts (m) ...
  double wall_tolerance_m = 0.10;
  // ... and the sampling step along true walls (m).
  double wall_sample_m = 0.05;
  // Caption of the main map in the comparison image.
  std::string label = "Radio+LiDAR SLAM";

  void Visit(FieldVisitor& v);
  void Check() const;
};

// Scans (keyframes only, or all) posed by interpolating `trajectory` at their times, never
// across a gap between its sessions (`segment_starts_s`, PoseInSessions with no snap: a scan
// in a gap was taken while the motion was not measured); scans outside its time range or in a
// gap are skipped (counted in *skipped). Range limits and the mounting
// come from `scan_prep` (the keyframes' preparation, lidar_odometry.scan_prep): a return is
// integrated when range_min_m <= r <= range_max_m; the mounting is scan_prep's, or the scan's.
std::vector<PosedScan> PoseScans(const std::vector<ScanPoints>& scans,
                                 const std::vector<Keyframe>& keyframes,
                                 const Trajectory& trajectory, const ScanPrepOptions& scan_prep,
                                 bool keyframes_only, int* skipped,
                                 const std::vector<double>& segment_starts_s = {});

struct RasterizedMap {
  std::string name;
  int scans_used = 0, scans_skipped = 0;
  // The map on the common bounds of every map (the main map alone: on its own bounds).
  OccupancyGrid grid;
};

struct RasterizeResult {
  OccupancyGrid main_grid;  // The main map on its own bounds (the map_server files).
  std::vector<Eigen::Vector2f> cloud_in_world;  // The main map's integrated points.
  std::vector<RasterizedMap> maps;              // Main map first, then the comparison maps.
};

// The main map from `trajectory` (sessions `segment_starts_s`) and one map per comparison
// trajectory (each with its own sessions). InputError when a map would exceed grid.max_cells
// (naming --trajectory or --compare NAME).
RasterizeResult RunRasterize(const std::vector<ScanPoints>& scans,
                             const std::vector<Keyframe>& keyframes,
                             const ScanPrepOptions& scan_prep, const Trajectory& trajectory,
                             const std::vector<NamedTrajectory>& compare,
                             const RasterizeOptions& options,
                             const std::vector<double>& segment_starts_s = {});

// Writes into out_dir: map.pgm, map.yaml, map.png, map_cloud.ply; with comparison maps also
// map_compare_<k>.png, map_compare_main.png and map_compare.png (comparison maps, then the
// main map, side by side, on a common grid).
void WriteRasterizeOutputs(const std::string& out_dir, const RasterizeResult& result,
                           const OccupancyOptions& grid);

}  // namespace rs
