#include "pipeline/map/rasterize.h"

#include <cstdio>
#include <filesystem>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"
#include "pipeline/viz/plot.h"

namespace rs {

void RasterizeOptions::Visit(FieldVisitor& v) {
  VisitGroup(v, "grid", "occupancy grid", &grid);
  v.Field("keyframes_only", &keyframes_only,
          "integrate only keyframe scans (false: every scan the trajectory covers)");
  v.Field("range_min_m", &range_min_m, "returns closer are not integrated (m)");
  v.Field("range_max_m", &range_max_m, "returns farther are not integrated (m)");
  v.Field("robot_from_sensor", &robot_from_sensor,
          "sensor mounting [x_m, y_m, theta_rad]; empty = from the scan metadata");
  v.Field("wall_tolerance_m", &wall_tolerance_m,
          "map quality: cells / wall samples within this of a true wall count (m)");
  v.Field("wall_sample_m", &wall_sample_m, "map quality: sampling step along true walls (m)");
  v.Field("label", &label, "caption of the main map in map_compare.png");
}

void RasterizeOptions::Check() const {
  CheckGroup("grid", grid);
  Require(range_min_m >= 0.0, "range_min_m", "must be >= 0");
  Require(range_max_m > range_min_m, "range_max_m", "must be > range_min_m");
  Require(robot_from_sensor.empty() || robot_from_sensor.size() == 3, "robot_from_sensor",
          "must be empty or [x_m, y_m, theta_rad]");
  Require(wall_tolerance_m > 0.0, "wall_tolerance_m", "must be > 0");
  Require(wall_sample_m > 0.0, "wall_sample_m", "must be > 0");
}

std::vector<PosedScan> PoseScans(const std::vector<ScanPoints>& scans,
                                 const std::vector<Keyframe>& keyframes,
                                 const Trajectory& trajectory, const RasterizeOptions& o,
                                 int* skipped) {
  std::vector<int> use;
  if (o.keyframes_only) {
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
    const std::optional<Se2> world_from_robot = InterpolateAt(trajectory, s.t_s);
    if (!world_from_robot) {
      ++*skipped;
      continue;
    }
    const Se2 mount =
        o.robot_from_sensor.size() == 3
            ? Se2(o.robot_from_sensor[0], o.robot_from_sensor[1], o.robot_from_sensor[2])
            : s.robot_from_sensor;
    PosedScan p;
    p.world_from_sensor = *world_from_robot * mount;
    for (const auto& q : s.p_in_sensor) {
      const Eigen::Vector2d d = q.cast<double>();
      const double r = d.norm();
      if (std::isfinite(r) && r >= o.range_min_m && r <= o.range_max_m) p.p_in_sensor.push_back(d);
    }
    out.push_back(std::move(p));
  }
  return out;
}

namespace {

Json QualityJson(const RasterizeSummary::Map& m) {
  return {{"name", m.name},
          {"scans_used", m.scans_used},
          {"scans_skipped", m.scans_skipped},
          {"occupied_cells", m.quality.occupied_cells},
          {"occupied_near_wall_share", m.quality.occupied_near_wall_share},
          {"wall_length_m", m.quality.wall_length_m},
          {"observed_wall_share", m.quality.observed_wall_share}};
}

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

RasterizeSummary RunRasterize(const std::vector<ScanPoints>& scans,
                              const std::vector<Keyframe>& keyframes, const Trajectory& trajectory,
                              const std::vector<NamedTrajectory>& compare,
                              const std::vector<Segment>& walls, const RasterizeOptions& options,
                              const std::string& out_dir, const Provenance& provenance) {
  std::filesystem::create_directories(out_dir);
  RasterizeSummary summary;
  std::vector<NamedTrajectory> all = {{options.label, trajectory}};
  all.insert(all.end(), compare.begin(), compare.end());
  std::vector<std::vector<PosedScan>> posed(all.size());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = Eigen::Vector2d::Constant(-1e300);
  for (size_t m = 0; m < all.size(); ++m) {
    RasterizeSummary::Map entry;
    entry.name = all[m].name;
    posed[m] = PoseScans(scans, keyframes, all[m].trajectory, options, &entry.scans_skipped);
    entry.scans_used = static_cast<int>(posed[m].size());
    Eigen::Vector2d l, h;
    ScanBounds(posed[m], &l, &h);
    CheckMapSize(l, h, options.grid, m == 0 ? "--trajectory" : "--compare " + all[m].name);
    if (!posed[m].empty()) {
      lo = lo.cwiseMin(l);
      hi = hi.cwiseMax(h);
    }
    summary.maps.push_back(entry);
  }
  if (!(lo.x() <= hi.x())) lo = hi = Eigen::Vector2d::Zero();
  if (!compare.empty()) CheckMapSize(lo, hi, options.grid, "--trajectory and --compare");

  // Main map on its own bounds (map_server files), comparison maps on common bounds.
  const OccupancyGrid main_grid = BuildOccupancyGrid(posed[0], options.grid);
  WriteMapServer(out_dir + "/map.pgm", out_dir + "/map.yaml", main_grid, options.grid);
  viz::SaveGrayPng(out_dir + "/map.png", main_grid.rows, main_grid.cols,
                   ProbabilityImage(main_grid));
  std::vector<Eigen::Vector2f> cloud;
  for (const PosedScan& s : posed[0]) {
    for (const auto& p : s.p_in_sensor) cloud.push_back((s.world_from_sensor * p).cast<float>());
  }
  WritePointCloudPly(out_dir + "/map_cloud.ply", cloud);

  std::vector<OccupancyGrid> grids(all.size());
  for (size_t m = 0; m < all.size(); ++m) {
    if (compare.empty() && m == 0) {
      grids[m] = main_grid;
      continue;
    }
    grids[m] = MakeGrid(lo, hi, options.grid);
    Integrate(posed[m], options.grid, &grids[m]);
  }
  if (!compare.empty()) {
    std::vector<std::string> pngs, captions;
    for (size_t m = 1; m < all.size(); ++m) {
      const std::string png = out_dir + "/map_compare_" + std::to_string(m - 1) + ".png";
      viz::SaveGrayPng(png, grids[m].rows, grids[m].cols, ProbabilityImage(grids[m]));
      pngs.push_back(png);
      captions.push_back(all[m].name);
    }
    const std::string main_png = out_dir + "/map_compare_main.png";
    viz::SaveGrayPng(main_png, grids[0].rows, grids[0].cols, ProbabilityImage(grids[0]));
    pngs.push_back(main_png);
    captions.push_back(all[0].name);
    viz::SaveSideBySide(out_dir + "/map_compare.png", pngs, captions);
  }
  if (!walls.empty()) {
    Json maps = Json::array();
    for (size_t m = 0; m < all.size(); ++m) {
      summary.maps[m].has_quality = true;
      summary.maps[m].quality =
          EvaluateMapQuality(m == 0 ? main_grid : grids[m], walls, options.grid.occupied_thresh,
                             options.wall_tolerance_m, options.wall_sample_m);
      maps.push_back(QualityJson(summary.maps[m]));
    }
    Json doc = NewDocument("radioslam.map_quality", 1, provenance);
    doc["tolerance_m"] = options.wall_tolerance_m;
    doc["sample_step_m"] = options.wall_sample_m;
    doc["resolution_m"] = options.grid.resolution_m;
    doc["maps"] = std::move(maps);
    WriteJsonFile(out_dir + "/map_quality.json", doc, true);
  }
  return summary;
}

}  // namespace rs
