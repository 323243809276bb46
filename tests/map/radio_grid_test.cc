// The radio heatmaps on the occupancy map's grid (rs-radio-map --map-grid map.yaml): pixel
// (i, j) of heatmap_<k>_<tech>_on_map.pgm and pixel (i, j) of map.pgm are the same world point.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/map_server.h"
#include "pipeline/map/occupancy.h"
#include "pipeline/radio/radio_map.h"
#include "pipeline/radio/radio_plots.h"
#include "tests/io/test_util.h"

namespace rs {
namespace {

struct Pgm {
  int cols = 0, rows = 0;
  std::string pixels;
  int At(int i, int j) const { return static_cast<unsigned char>(pixels[i * cols + j]); }
};

Pgm ReadPgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int max_value = 0;
  Pgm p;
  in >> magic >> p.cols >> p.rows >> max_value;
  in.get();
  p.pixels.assign(std::istreambuf_iterator<char>(in), {});
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(p.pixels.size(), static_cast<size_t>(p.cols) * p.rows) << path;
  return p;
}

std::string Line(const std::string& text, const std::string& key) {
  const size_t at = text.find("\n" + key + ":");
  if (at == std::string::npos) return "";
  return text.substr(at + 1, text.find('\n', at + 1) - at - 1);
}

TEST(RadioGridOnMap, PixelIJIsTheSameWorldPointAsInMapPgm) {
  const std::string dir = TestDir();
  // A 0.1 m map whose origin is no multiple of the 0.5 m heatmap cell; one occupied cell at P.
  OccupancyOptions o;
  o.resolution_m = 0.1;
  o.margin_m = 0.0;
  OccupancyGrid g = MakeGrid(Eigen::Vector2d(-3.33, 1.77), Eigen::Vector2d(9.1, 9.4), o);
  const Eigen::Vector2d p(1.234, 4.567), q(6.8, 7.9);
  int pc = 0, pr = 0;
  ASSERT_TRUE(g.CellOf(p, &pc, &pr));
  g.log_odds[static_cast<size_t>(pr) * g.cols + pc] = 3.0f;
  g.observed[static_cast<size_t>(pr) * g.cols + pc] = 1;
  WriteMapServer(dir + "/map.pgm", dir + "/map.yaml", g, o);

  // Transmitter "a" heard at -50 dBm at P and -80 dBm at Q (7.2 m apart: two separate discs).
  radio::RadioMap map;
  map.transmitters.names = {"a"};
  map.entries = {{1.0, Se2(p.x(), p.y(), 0), {0}, {-50.0}},
                 {2.0, Se2(q.x(), q.y(), 0), {0}, {-80.0}}};
  radio::RadioMapOptions options;
  options.num_heatmaps = 1;
  options.max_range_m = 2.0;
  const MapServerGrid grid = ReadMapServerGrid(dir + "/map.yaml");
  EXPECT_EQ(grid.cols, g.cols);
  EXPECT_EQ(grid.rows, g.rows);
  EXPECT_EQ(grid.image, "map.pgm");
  const auto files = radio::SaveRadioMapPlots(dir + "/plots", map, options, &grid);
  EXPECT_EQ(files.size(),
            6u);  // Heatmap PNG, its grid (PGM, YAML), on the map (PGM, YAML), coverage.

  // Same size, origin and resolution, stated as map.yaml states them.
  const std::string map_yaml = "\n" + ReadFileToString(dir + "/map.yaml");
  const std::string radio_yaml = "\n" + ReadFileToString(dir + "/plots/heatmap_0_wifi_on_map.yaml");
  EXPECT_EQ(Line(radio_yaml, "origin"), Line(map_yaml, "origin"));
  EXPECT_EQ(Line(radio_yaml, "resolution"), Line(map_yaml, "resolution"));
  EXPECT_EQ(Line(radio_yaml, "image"), "image: heatmap_0_wifi_on_map.pgm");
  const Pgm occupancy = ReadPgm(dir + "/map.pgm");
  const Pgm radio = ReadPgm(dir + "/plots/heatmap_0_wifi_on_map.pgm");
  ASSERT_EQ(radio.cols, occupancy.cols);
  ASSERT_EQ(radio.rows, occupancy.rows);
  double lo = 0.0, hi = 0.0;
  ASSERT_EQ(std::sscanf(Line(radio_yaml, "value_min").c_str(), "value_min: %lf", &lo), 1);
  ASSERT_EQ(std::sscanf(Line(radio_yaml, "value_max").c_str(), "value_max: %lf", &hi), 1);
  auto dbm = [&](int i, int j) {
    const int v = radio.At(i, j);
    return v == 0 ? std::nan("") : lo + (v - 1) * (hi - lo) / 254.0;
  };
  // P's pixel: occupied in map.pgm, -50 dBm in the radio grid.
  const int pi = g.rows - 1 - pr, pj = pc;
  EXPECT_EQ(occupancy.At(pi, pj), 0);
  EXPECT_NEAR(dbm(pi, pj), -50.0, 0.2);
  int qc = 0, qr = 0;
  ASSERT_TRUE(g.CellOf(q, &qc, &qr));
  EXPECT_NEAR(dbm(g.rows - 1 - qr, qc), -80.0, 0.2);
  // Each disc of data (cells within max_range_m of its observation) is centred on its point.
  for (const Eigen::Vector2d& centre : {p, q}) {
    double sum_x = 0.0, sum_y = 0.0;
    int n = 0;
    for (int i = 0; i < radio.rows; ++i) {
      for (int j = 0; j < radio.cols; ++j) {
        const Eigen::Vector2d w = g.CellCentre(j, g.rows - 1 - i);  // Pixel (i, j) of map.pgm.
        if (radio.At(i, j) == 0 || (w - centre).norm() > 3.0) continue;
        EXPECT_LT((w - centre).norm(), options.max_range_m + options.cell_m) << w.transpose();
        sum_x += w.x();
        sum_y += w.y();
        ++n;
      }
    }
    ASSERT_GT(n, 1000);  // About pi * 2^2 m^2 of 0.1 m pixels.
    EXPECT_NEAR(sum_x / n, centre.x(), 0.15);
    EXPECT_NEAR(sum_y / n, centre.y(), 0.15);
  }
  EXPECT_EQ(radio.At(0, 0), 0);  // The top-left corner is far from both: no data.
  // A map.yaml whose image is missing is a clear input error.
  WriteTextAtomically(dir + "/bad.yaml", "image: none.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_THROW(ReadMapServerGrid(dir + "/bad.yaml"), InputError);
  WriteTextAtomically(dir + "/rotated.yaml",
                      "image: map.pgm\nresolution: 0.1\norigin: [0, 0, 1]\n");
  EXPECT_THROW(ReadMapServerGrid(dir + "/rotated.yaml"), InputError);
}

}  // namespace
}  // namespace rs
