#include "pipeline/io/map_server.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "pipeline/core/error.h"
#include "pipeline/io/strict_yaml.h"

namespace rs {
namespace {

// The next whitespace-separated token of a PGM header, skipping '#' comments to line end.
std::string HeaderToken(std::istream& in) {
  std::string token;
  int c = in.get();
  while (c != EOF) {
    if (c == '#') {
      while (c != EOF && c != '\n') c = in.get();
    } else if (std::isspace(c)) {
      if (!token.empty()) return token;
    } else {
      token.push_back(static_cast<char>(c));
    }
    c = in.get();
  }
  return token;
}

int HeaderInt(std::istream& in, const std::string& pgm, const char* what) {
  const std::string token = HeaderToken(in);
  size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(token, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != token.size() || value <= 0) {
    throw InputError(pgm, 0, std::string(what) + ": not a positive integer ('" + token + "')");
  }
  return value;
}

}  // namespace

MapServerGrid ReadMapServerGrid(const std::string& yaml_path) {
  StrictMap map(LoadStrictYamlFile(yaml_path), yaml_path, "");
  MapServerGrid g;
  g.image = map.String("image", "");
  if (g.image.empty()) map.Fail("image", "missing (the map's PGM)");
  g.resolution_m = map.Positive("resolution", 0.0);
  if (!map.Has("origin")) map.Fail("origin", "missing ([x, y, yaw])");
  const std::vector<double> origin = ToNumbers(map.Child("origin"), yaml_path, "origin", 3);
  if (origin[2] != 0.0) map.Fail("origin", "a rotated map (yaw != 0) is not supported");
  g.origin_x_m = origin[0];
  g.origin_y_m = origin[1];
  // The other map_server keys (negate, thresholds, mode) do not move the grid.
  const std::filesystem::path pgm =
      std::filesystem::path(yaml_path).parent_path() / std::filesystem::path(g.image);
  std::ifstream in(pgm, std::ios::binary);
  if (!in) throw InputError(yaml_path, 0, "image: cannot read '" + pgm.string() + "'");
  if (HeaderToken(in) != "P5") {
    throw InputError(pgm.string(), 0, "not a binary PGM (P5), the image rs-rasterize writes");
  }
  g.cols = HeaderInt(in, pgm.string(), "width");
  g.rows = HeaderInt(in, pgm.string(), "height");
  // A sanity bound far above rs-rasterize's default grid.max_cells (1.6e7): a larger header is
  // corrupt.
  constexpr double kMaxCells = 1e8;
  if (static_cast<double>(g.cols) * static_cast<double>(g.rows) > kMaxCells) {
    throw InputError(pgm.string(), 0,
                     "width x height = " + std::to_string(g.cols) + " x " + std::to_string(g.rows) +
                         " is over 1e8 cells: not a map rs-rasterize writes");
  }
  return g;
}

}  // namespace rs
