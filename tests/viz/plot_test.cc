#include "pipeline/viz/plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "pipeline/io/atomic_file.h"
#include "tests/io/test_util.h"

namespace rs::viz {
namespace {

bool IsPng(const std::string& path) {
  const std::string bytes = ReadFileToString(path);
  return bytes.size() > 100 && bytes.substr(1, 3) == "PNG";
}

TEST(Plot, WritesFigureHeatmapGrayAndMontage) {
  const std::string dir = TestDir();
  Figure fig(640, 480, "model", "similarity", "distance [m]");
  Series s;
  s.label = "mean";
  s.style = Series::Style::kErrorBars;
  for (int i = 0; i < 10; ++i) {
    s.x.push_back(0.05 * i);
    s.y.push_back(20.0 - 2.0 * i);
    s.y_err.push_back(1.0);
  }
  fig.Add(s);
  fig.AddSegments({{0, 0, 0.5, 10}}, Palette(3), 1.0, "walls");
  fig.SavePng(dir + "/fig.png");
  EXPECT_TRUE(IsPng(dir + "/fig.png"));

  Heatmap h;
  h.rows = 20;
  h.cols = 30;
  for (int i = 0; i < 600; ++i) h.values.push_back(i % 7 == 0 ? NAN : -40.0 - i * 0.1);
  SaveHeatmapPng(dir + "/heat.png", h, "AP 1", "dBm", {Eigen::Vector2d(3, 4)});
  EXPECT_TRUE(IsPng(dir + "/heat.png"));

  SaveGrayPng(dir + "/gray.png", 10, 20, std::vector<unsigned char>(200, 128));
  SaveSideBySide(dir + "/both.png", {dir + "/fig.png", dir + "/gray.png"}, {"a", "b"});
  EXPECT_TRUE(IsPng(dir + "/both.png"));
  EXPECT_THROW(SaveGrayPng(dir + "/bad.png", 10, 20, std::vector<unsigned char>(5)),
               std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir + "/bad.png"));
}

}  // namespace
}  // namespace rs::viz
