// Minimal 2D plotting to PNG (OpenCV drawing), for the figures the stages write:
// model curves, trajectory overlays, radio heatmaps, map comparisons.
// OpenCV headers stay inside plot.cc.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <utility>
#include <vector>

namespace rs::viz {

using Color = std::array<unsigned char, 3>;  // R, G, B.

// A qualitative palette (Tableau 10); Palette(i) cycles.
Color Palette(int i);

struct Series {
  enum class Style { kLine, kPoints, kErrorBars };
  std::string label;  // Legend entry; empty = not in the legend.
  Style style = Style::kLine;
  Color color = {31, 119, 180};
  std::vector<double> x, y;
  std::vector<double> y_err;  // kErrorBars: half-height of each bar.
  double width_px = 2.0;      // Line width or point radius.
};

class Figure {
 public:
  Figure(int width_px, int height_px, std::string title, std::string x_label, std::string y_label);
  void Add(Series series);
  // Line segments in data coordinates (e.g. walls, loop closures), drawn under the series.
  void AddSegments(const std::vector<std::array<double, 4>>& x0y0x1y1, Color color,
                   double width_px = 1.0, std::string label = "");
  // Same scale on both axes (maps, trajectories).
  void SetEqualAspect(bool equal) { equal_aspect_ = equal; }
  // Fixes axis ranges; by default they fit the data with a margin.
  void SetXRange(double lo, double hi);
  void SetYRange(double lo, double hi);
  // Renders and writes a PNG atomically.
  void SavePng(const std::string& path) const;

  struct SegmentSet {  // One AddSegments call.
    std::vector<std::array<double, 4>> segments;
    Color color;
    double width_px;
    std::string label;
  };

 private:
  int width_px_, height_px_;
  std::string title_, x_label_, y_label_;
  std::vector<Series> series_;
  std::vector<SegmentSet> segment_sets_;
  bool equal_aspect_ = false;
  bool fixed_x_ = false, fixed_y_ = false;
  double x_lo_ = 0, x_hi_ = 1, y_lo_ = 0, y_hi_ = 1;
};

// A scalar field on a regular grid: values[row * cols + col], NaN = no data.
// Row 0 is at y = origin_y (bottom). Colored with a perceptual map (viridis-like),
// with a color bar and the given title.
struct Heatmap {
  int rows = 0, cols = 0;
  double origin_x_m = 0.0, origin_y_m = 0.0, cell_m = 1.0;
  std::vector<double> values;
};
void SaveHeatmapPng(const std::string& path, const Heatmap& heatmap, const std::string& title,
                    const std::string& unit,
                    const std::vector<Eigen::Vector2d>& overlay_points = {});

// The finite value range of a heatmap (lo, hi), hi > lo; (0, 1) when it has no data.
std::pair<double, double> HeatmapRange(const Heatmap& heatmap);

// `from` resampled onto another grid (`to`'s rows, cols, origin and cell_m; its values are
// ignored): a target cell takes the bilinear interpolation, at its centre, of the values at the
// centres of `from`'s cells (cells without data drop out, the other weights renormalised); it
// has no data where the cell of `from` holding its centre has none, or lies outside `from`.
Heatmap ResampleHeatmap(const Heatmap& from, const Heatmap& to);

// The heatmap as a grid other tools overlay on map.pgm / map.yaml: a binary PGM (row 0 = top;
// 0 = no data, 1..255 = value_min..value_max linearly) and a ROS map_server YAML with the
// same origin convention (lower-left corner, world frame), resolution = cell_m, mode raw and
// the keys value_min / value_max. `yaml_comment` is the first comment line.
void SaveHeatmapGrid(const std::string& pgm_path, const std::string& yaml_path,
                     const Heatmap& heatmap, const std::string& yaml_comment);

// Writes a grayscale image (row 0 = top) as PNG atomically.
void SaveGrayPng(const std::string& path, int rows, int cols,
                 const std::vector<unsigned char>& pixels);

// Places PNG images side by side with a caption above each; writes a PNG atomically.
void SaveSideBySide(const std::string& path, const std::vector<std::string>& pngs,
                    const std::vector<std::string>& captions);

}  // namespace rs::viz
