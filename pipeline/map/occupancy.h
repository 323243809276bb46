// Occupancy grid mapping by log-odds ray casting (Bresenham) at given poses, and export in
// ROS map_server conventions (map.pgm + map.yaml).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/se2.h"

namespace rs {

struct OccupancyOptions {
  // Cell size (m).
  double resolution_m = 0.05;
  // Log-odds added to a cell holding a scan end point.
  double hit_log_odds = 0.85;
  // Log-odds added to a cell a ray passes through (negative).
  double miss_log_odds = -0.4;
  // Clamp of the accumulated log-odds.
  double min_log_odds = -2.0;
  double max_log_odds = 3.5;
  // Cells more likely occupied than this are occupied (map.yaml occupied_thresh).
  double occupied_thresh = 0.65;
  // Cells less likely occupied than this are free (map.yaml free_thresh).
  double free_thresh = 0.196;
  // Border around all rays (m).
  double margin_m = 1.0;
  // Largest grid (cells, about 13 bytes each while integrating). A map this size at 0.05 m
  // spans 200 m x 200 m; a larger one comes from a pose or point far off and is an error.
  int max_cells = 16000000;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// A scan to integrate: points in the sensor frame and the sensor's world pose.
struct PosedScan {
  Se2 world_from_sensor;
  std::vector<Eigen::Vector2d> p_in_sensor;
};

struct OccupancyGrid {
  int cols = 0, rows = 0;
  double resolution_m = 0.05;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // Lower-left corner of cell (0, 0).
  std::vector<float> log_odds;                         // [row * cols + col], row 0 = lowest y.
  std::vector<unsigned char> observed;                 // 1 once any ray touched the cell.

  double Probability(int col, int row) const;
  Eigen::Vector2d CellCentre(int col, int row) const {
    return origin_m + resolution_m * Eigen::Vector2d(col + 0.5, row + 0.5);
  }
  // Cell containing a world point; false outside the grid.
  bool CellOf(const Eigen::Vector2d& p_in_world, int* col, int* row) const;
};

// Cells of the grid MakeGrid would build for [lo, hi] (a double: it may not fit an int).
double GridCells(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m,
                 const OccupancyOptions& options);
// An empty grid covering [lo, hi] plus the margin. Throws std::invalid_argument when it would
// exceed options.max_cells (callers check GridCells first, to name the input at fault).
OccupancyGrid MakeGrid(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m,
                       const OccupancyOptions& options);
// Bounding box of every sensor origin and end point.
void ScanBounds(const std::vector<PosedScan>& scans, Eigen::Vector2d* lo_m, Eigen::Vector2d* hi_m);

// Integrates scans: per scan, each end-point cell gets one hit, every other cell crossed by
// a ray (Bresenham) gets one miss; log-odds clamped.
void Integrate(const std::vector<PosedScan>& scans, const OccupancyOptions& options,
               OccupancyGrid* grid);

// MakeGrid over the scans' bounds + Integrate.
OccupancyGrid BuildOccupancyGrid(const std::vector<PosedScan>& scans,
                                 const OccupancyOptions& options);

// map_server trinary image, row 0 = top (highest y): 0 occupied, 254 free, 205 unknown.
std::vector<unsigned char> TrinaryImage(const OccupancyGrid& grid, const OccupancyOptions& options);
// Probability image, row 0 = top: 255 * (1 - p) (white free, black occupied, grey unknown).
std::vector<unsigned char> ProbabilityImage(const OccupancyGrid& grid);

// Writes map.pgm (binary P5) and map.yaml (image = the PGM's file name, resolution, origin of
// the lower-left pixel, negate 0, occupied_thresh, free_thresh), both atomically.
void WriteMapServer(const std::string& pgm_path, const std::string& yaml_path,
                    const OccupancyGrid& grid, const OccupancyOptions& options);

}  // namespace rs
