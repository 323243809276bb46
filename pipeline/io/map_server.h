// The grid of a ROS map_server map (map.yaml + its image), read so that other layers can
// write rasters on exactly that grid (e.g. the radio heatmaps of rs-radio-map --map-grid).
#pragma once

#include <string>

namespace rs {

// A map_server grid: `cols` x `rows` cells of `resolution_m`, cell (col, row) from the
// lower-left, whose lower-left corner is (origin_x_m, origin_y_m) in the world frame; image
// row 0 is the top (row = rows - 1). As map.yaml states it (its printed origin, resolution).
struct MapServerGrid {
  double origin_x_m = 0.0, origin_y_m = 0.0;
  double resolution_m = 1.0;
  int cols = 0, rows = 0;
  std::string image;  // The `image` key: the PGM's name relative to the YAML.
};

// Reads `resolution`, `origin` ([x, y, yaw]; yaw must be 0) and `image` of a map_server YAML,
// and the size from the header of that binary PGM (P5). InputError naming the file and key
// for anything missing, malformed or unsupported.
MapServerGrid ReadMapServerGrid(const std::string& yaml_path);

}  // namespace rs
