// Map quality against a known floor plan (simulated worlds).
#pragma once

#include <vector>

#include "pipeline/core/types.h"
#include "pipeline/map/occupancy.h"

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

}  // namespace rs
