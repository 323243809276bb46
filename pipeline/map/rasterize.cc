#include "pipeline/map/rasterize.h"

#include <cstdio>
#include <filesystem>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/io/formats.h"
#include "pipeline/viz/plot.h"

namespace rs {

void RasterizeOptions::Visit(FieldVisitor& v) {
  VisitGroup(v, "grid", "occupancy grid", &grid);
  v.Field("keyframes_only", &keyframes_only,
          "integrate only keyframe scans (false: every scan the trajectory covers)");
  v.Field("wall_tolerance_m", &wall_tolerance_m,
          "map quality: cells / wall samples within this of a true wall count (m)");
  v.Field("wall_sample_m", &wall_sample_m, "map quality: sampling step along true walls (m)");
  v.Field("label", &label, "caption of the main map in map_compare.png");
}

void RasterizeOptions::Check() const {
  CheckGroup("grid", grid);
  Require(wall_tolerance_m > 0.0, "wall_tolerance_m", "must be > 0");
  Require(wall_sample_m > 0.0, "wall_sample_m", "must be > 0");
}

std::vector<PosedScan> PoseScans(const std::vector<ScanPoints>& scans,
                                 const std::vector<Keyframe>& keyframes,
                                 const Trajectory& trajectory, const ScanPrepOptions& prep,
                                 bool keyframes_only, int* skipped,
                                 const std::vector<double>& segment_starts_s) {
  std::vector<int> use;
  if (keyframes_only) {
    for (const Keyframe& k : keyframes) {
      if (k.scan_index >= 0 && k.scan_index < static_cast<int>(scans.size())) {
        use.push_back(k.scan_index);
      }
    }
  } else {
    for (int k = 0; k < static_cast<int>(scans.size()); ++k) use.push_back(k);
  }
  std::vector<PosedScan> out;
  *skipped = 0;
  for (int k : use) {
    const ScanPoints& s = scans[k];
    const std::optional<Se2> world_from_robot = PoseInSessions(trajectory, s.t_s, segment_starts_s);
    if (!world_from_robot) {
      ++*skipped;
      continue;
    }
    const Se2 mount =
        prep.robot_from_sensor.size() == 3
            ? Se2(prep.robot_from_sensor[0], prep.robot_from_sensor[1], prep.robot_from_sensor[2])
            : s.robot_from_sensor;
    PosedScan p;
    p.world_from_sensor = *world_from_robot * mount;
    for (const auto& q : s.p_in_sensor) {
      const Eigen::Vector2d d = q.cast<double>();
      const double r = d.norm();
      if (std::isfinite(r) && r >= prep.range_min_m && r <= prep.range_max_m) {
        p.p_in_sensor.push_back(d);
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

namespace {

// Rejects a map larger than grid.max_cells; `input` names the trajectory it comes from.
void CheckMapSize(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m,
                  const OccupancyOptions& grid, const std::string& input) {
  const double cells = GridCells(lo_m, hi_m, grid);
  if (cells <= grid.max_cells) return;
  char what[256];
  std::snprintf(what, sizeof(what),
                "the scans span x %.4g..%.4g m, y %.4g..%.4g m: %.3g cells, more than "
                "rasterize.grid.max_cells %d (a pose or point far off?)",
                lo_m.x(), hi_m.x(), lo_m.y(), hi_m.y(), cells, grid.max_cells);
  throw InputError(input, 0, what);
}

}  // namespace

RasterizeResult RunRasterize(const std::vector<ScanPoints>& scans,
                             const std::vector<Keyframe>& keyframes,
                             const ScanPrepOptions& scan_prep, const Trajectory& trajectory,
                             const std::vector<NamedTrajectory>& compare,
                             const RasterizeOptions& options,
                             const std::vector<double>& segment_starts_s) {
  RasterizeResult result;
  std::vector<NamedTrajectory> all = {{options.label, trajectory, segment_starts_s}};
  all.insert(all.end(), compare.begin(), compare.end());
  std::vector<std::vector<PosedScan>> posed(all.size());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = Eigen::Vector2d::Constant(-1e300);
  for (size_t m = 0; m < all.size(); ++m) {
    RasterizedMap entry;
    entry.name = all[m].name;
    posed[m] = PoseScans(scans, keyframes, all[m].trajectory, scan_prep, options.keyframes_only,
                         &entry.scans_skipped, all[m].segment_starts_s);
    entry.scans_used = static_cast<int>(posed[m].size());
    Eigen::Vector2d l, h;
    ScanBounds(posed[m], &l, &h);
    CheckMapSize(l, h, options.grid, m == 0 ? "--trajectory" : "--compare " + all[m].name);
    if (!posed[m].empty()) {
      lo = lo.cwiseMin(l);
      hi = hi.cwiseMax(h);
    }
    result.maps.push_back(std::move(entry));
  }
  if (!(lo.x() <= hi.x())) lo = hi = Eigen::Vector2d::Zero();
  if (!compare.empty()) CheckMapSize(lo, hi, options.grid, "--trajectory and --compare");

  // Main map on its own bounds (map_server files), comparison maps on common bounds.
  result.main_grid = BuildOccupancyGrid(posed[0], options.grid);
  for (const PosedScan& s : posed[0]) {
    for (const auto& p : s.p_in_sensor) {
      result.cloud_in_world.push_back((s.world_from_sensor * p).cast<float>());
    }
  }
  for (size_t m = 0; m < all.size(); ++m) {
    if (compare.empty()) {
      result.maps[m].grid = result.main_grid;
      continue;
    }
    result.maps[m].grid = MakeGrid(lo, hi, options.grid);
    Integrate(posed[m], options.grid, &result.maps[m].grid);
  }
  return result;
}

void WriteRasterizeOutputs(const std::string& out_dir, const RasterizeResult& result,
                           const OccupancyOptions& grid) {
  std::filesystem::create_directories(out_dir);
  const OccupancyGrid& main = result.main_grid;
  WriteMapServer(out_dir + "/map.pgm", out_dir + "/map.yaml", main, grid);
  viz::SaveGrayPng(out_dir + "/map.png", main.rows, main.cols, ProbabilityImage(main));
  WritePointCloudPly(out_dir + "/map_cloud.ply", result.cloud_in_world);
  if (result.maps.size() < 2) return;
  std::vector<std::string> pngs, captions;
  auto save = [&](const RasterizedMap& m, const std::string& png) {
    viz::SaveGrayPng(png, m.grid.rows, m.grid.cols, ProbabilityImage(m.grid));
    pngs.push_back(png);
    captions.push_back(m.name);
  };
  for (size_t m = 1; m < result.maps.size(); ++m) {
    save(result.maps[m], out_dir + "/map_compare_" + std::to_string(m - 1) + ".png");
  }
  save(result.maps[0], out_dir + "/map_compare_main.png");
  viz::SaveSideBySide(out_dir + "/map_compare.png", pngs, captions);
}

}  // namespace rs
