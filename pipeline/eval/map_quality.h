// Map quality against a known floor plan (simulated worlds): evaluation, kept apart from the
// mapping library (rs_map) that builds the grids.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/types.h"
#include "pipeline/io/provenance.h"
#include "pipeline/map/occupancy.h"
#include "pipeline/map/rasterize.h"

namespace rs {

struct MapQuality {
  int occupied_cells = 0;
  // Share of occupied cells whose centre lies within tolerance of a true wall.
  double occupied_near_wall_share = 0.0;
  double wall_length_m = 0.0;
  // Share of true wall length observed: walls sampled every sample_step_m, a sample is
  // observed when an occupied cell centre lies within tolerance of it.
  double observed_wall_share = 0.0;
};

// Occupied: probability above occupied_thresh. `walls` in the grid's world frame.
MapQuality EvaluateMapQuality(const OccupancyGrid& grid, const std::vector<Segment>& walls,
                              double occupied_thresh, double tolerance_m = 0.10,
                              double sample_step_m = 0.05);

struct NamedMapQuality {
  std::string name;
  int scans_used = 0, scans_skipped = 0;
  MapQuality quality;
};

// The quality of every map of a rasterize run (the main map on its own bounds, as map.pgm),
// with options.grid.occupied_thresh, wall_tolerance_m and wall_sample_m.
std::vector<NamedMapQuality> EvaluateMaps(const RasterizeResult& result,
                                          const std::vector<Segment>& walls,
                                          const RasterizeOptions& options);

// radioslam.map_quality v1 (docs/formats.md), written atomically.
void WriteMapQualityJson(const std::string& path, const std::vector<NamedMapQuality>& maps,
                         const RasterizeOptions& options, const Provenance& provenance);

}  // namespace rs
