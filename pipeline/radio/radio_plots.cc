#include "pipeline/radio/radio_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "pipeline/viz/plot.h"

namespace rs::radio {
namespace {
viz::Series MakeSeries(const char* label, viz::Series::Style style, int color) {
  viz::Series s;
  s.label = label;
  s.style = style;
  s.color = viz::Palette(color);
  return s;
}
}  // namespace

void SaveModelPlot(const std::string& path, const RadioModel& model) {
  viz::Figure figure(800, 500,
                     std::string("distance model (") + TechnologyName(model.technology) + ")",
                     "similarity s", "distance d (m)");
  viz::Series bins = MakeSeries("bins: mean +- std", viz::Series::Style::kErrorBars, 0);
  for (const ModelBin& b : model.bins) {
    if (b.count == 0) continue;
    bins.x.push_back(b.mean_s);
    bins.y.push_back(b.mean_d_m);
    bins.y_err.push_back(std::sqrt(b.var_d_m2));
  }
  viz::Series mean = MakeSeries("fitted mu(s)", viz::Series::Style::kLine, 1);
  viz::Series upper = MakeSeries("mu +- sigma", viz::Series::Style::kLine, 2);
  viz::Series lower = MakeSeries("", viz::Series::Style::kLine, 2);
  upper.width_px = lower.width_px = 1.0;
  for (const ModelKnot& k : model.lookup) {
    const double sigma = std::sqrt(k.var_d_m2);
    mean.x.push_back(k.s);
    mean.y.push_back(k.mean_d_m);
    upper.x.push_back(k.s);
    upper.y.push_back(k.mean_d_m + sigma);
    lower.x.push_back(k.s);
    lower.y.push_back(std::max(0.0, k.mean_d_m - sigma));
  }
  figure.SetXRange(0.0, 1.0);
  figure.Add(std::move(bins));
  figure.Add(std::move(upper));
  figure.Add(std::move(lower));
  figure.Add(std::move(mean));
  figure.SavePng(path);
}

namespace {

struct Grid {
  viz::Heatmap heatmap;
  std::vector<Eigen::Vector2d> points;  // Entry locations.
};

// A grid covering the entry locations plus margin; the cell grows if the grid would exceed
// max_cells along its longer side (keeps plots readable and bounded).
Grid MakeGrid(const RadioMap& map, double cell_m, double margin_m, int max_cells) {
  Grid g;
  Eigen::Vector2d lo(std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (const RadioMapEntry& e : map.entries) {
    const Eigen::Vector2d p = e.world_from_robot.translation();
    g.points.push_back(p);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= margin_m;
  hi.array() += margin_m;
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  cell_m = std::max(cell_m, extent / max_cells);
  viz::Heatmap& h = g.heatmap;
  h.origin_x_m = lo.x();
  h.origin_y_m = lo.y();
  h.cell_m = cell_m;
  h.cols = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / cell_m)));
  h.rows = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / cell_m)));
  h.values.assign(static_cast<size_t>(h.rows) * h.cols, std::numeric_limits<double>::quiet_NaN());
  return g;
}

// Nadaraya-Watson (Gaussian kernel) regression of one transmitter's dBm over the grid, from the
// entries that saw it; cells with no observation within max_range_m stay NaN.
void FillTransmitter(const RadioMap& map, int id, const RadioMapOptions& options, Grid* g) {
  std::vector<Eigen::Vector2d> where;
  std::vector<double> dbm;
  for (const RadioMapEntry& e : map.entries) {
    auto it = std::lower_bound(e.ids.begin(), e.ids.end(), id);
    if (it == e.ids.end() || *it != id) continue;
    where.push_back(e.world_from_robot.translation());
    dbm.push_back(e.rss_dbm[it - e.ids.begin()]);
  }
  viz::Heatmap& h = g->heatmap;
  const double inv_two_var = 1.0 / (2.0 * options.kernel_sigma_m * options.kernel_sigma_m);
  const double range2 = options.max_range_m * options.max_range_m;
  const int reach = static_cast<int>(std::ceil(options.max_range_m / h.cell_m)) + 1;
  // Scatter each observation into the cells within max_range_m (cost ~ observations x reach^2).
  std::vector<double> sum_w(h.values.size(), 0.0), sum_wv(h.values.size(), 0.0);
  for (size_t k = 0; k < where.size(); ++k) {
    const int c0 = static_cast<int>(std::floor((where[k].x() - h.origin_x_m) / h.cell_m));
    const int r0 = static_cast<int>(std::floor((where[k].y() - h.origin_y_m) / h.cell_m));
    for (int r = std::max(0, r0 - reach); r <= std::min(h.rows - 1, r0 + reach); ++r) {
      for (int c = std::max(0, c0 - reach); c <= std::min(h.cols - 1, c0 + reach); ++c) {
        const Eigen::Vector2d cell(h.origin_x_m + (c + 0.5) * h.cell_m,
                                   h.origin_y_m + (r + 0.5) * h.cell_m);
        const double d2 = (where[k] - cell).squaredNorm();
        if (d2 > range2) continue;
        const double w = std::exp(-d2 * inv_two_var);
        const size_t cell_index = static_cast<size_t>(r) * h.cols + c;
        sum_w[cell_index] += w;
        sum_wv[cell_index] += w * dbm[k];
      }
    }
  }
  for (size_t n = 0; n < h.values.size(); ++n) {
    if (sum_w[n] > 0.0) h.values[n] = sum_wv[n] / sum_w[n];
  }
}

// `heatmap` resampled onto the occupancy map's grid (ResampleHeatmap), written as
// <stem>.pgm + <stem>.yaml with map.yaml's origin and resolution; the paths go to *written.
void SaveOnMapGrid(const std::string& stem, const viz::Heatmap& heatmap, const MapServerGrid& grid,
                   const std::string& what, std::vector<std::string>* written) {
  viz::Heatmap target;
  target.origin_x_m = grid.origin_x_m;
  target.origin_y_m = grid.origin_y_m;
  target.cell_m = grid.resolution_m;
  target.cols = grid.cols;
  target.rows = grid.rows;
  const viz::Heatmap on_map = viz::ResampleHeatmap(heatmap, target);
  viz::SaveHeatmapGrid(
      stem + ".pgm", stem + ".yaml", on_map,
      what + " (dBm) on the grid of " + grid.image + ": pixel (i, j) is pixel (i, j) of the map");
  written->push_back(stem + ".pgm");
  written->push_back(stem + ".yaml");
}

}  // namespace

std::vector<std::string> SaveRadioMapPlots(const std::string& dir, const RadioMap& map,
                                           const RadioMapOptions& options,
                                           const MapServerGrid* map_grid) {
  std::vector<std::string> written;
  if (map.entries.empty()) return written;
  std::filesystem::create_directories(dir);
  const std::string tech = TechnologyName(map.technology);
  constexpr int kMaxCells = 700;
  const std::vector<int> ranked = RankTransmitters(map, options.num_heatmaps);
  for (size_t k = 0; k < ranked.size(); ++k) {
    Grid g = MakeGrid(map, options.cell_m, options.margin_m, kMaxCells);
    FillTransmitter(map, ranked[k], options, &g);
    const std::string path = dir + "/heatmap_" + std::to_string(k) + "_" + tech + ".png";
    const std::string name = map.transmitters.names[ranked[k]];
    const std::string which = k == 0 ? "the most seen" : "#" + std::to_string(k + 1) + " most seen";
    viz::SaveHeatmapPng(path, g.heatmap, tech + " RSS (dBm) of " + name + ", " + which, "dBm",
                        g.points);
    written.push_back(path);
    const std::string stem = dir + "/heatmap_" + std::to_string(k) + "_" + tech;
    viz::SaveHeatmapGrid(stem + ".pgm", stem + ".yaml", g.heatmap,
                         tech + " RSS of " + name + " (dBm), world frame as map/map.yaml");
    written.push_back(stem + ".pgm");
    written.push_back(stem + ".yaml");
    if (map_grid != nullptr) {
      SaveOnMapGrid(stem + "_on_map", g.heatmap, *map_grid, tech + " RSS of " + name, &written);
    }
  }
  // Coverage: number of fingerprints per cell (empty cells NaN).
  Grid g = MakeGrid(map, options.coverage_cell_m, options.margin_m, kMaxCells);
  viz::Heatmap& h = g.heatmap;
  for (const Eigen::Vector2d& p : g.points) {
    const int c = std::clamp(static_cast<int>((p.x() - h.origin_x_m) / h.cell_m), 0, h.cols - 1);
    const int r = std::clamp(static_cast<int>((p.y() - h.origin_y_m) / h.cell_m), 0, h.rows - 1);
    double& v = h.values[static_cast<size_t>(r) * h.cols + c];
    v = std::isnan(v) ? 1.0 : v + 1.0;
  }
  const std::string path = dir + "/coverage_" + tech + ".png";
  char title[128];
  std::snprintf(title, sizeof(title), "%s fingerprints per %.1f m cell (%zu fingerprints)",
                tech.c_str(), h.cell_m, map.entries.size());
  viz::SaveHeatmapPng(path, h, title, "count", g.points);
  written.push_back(path);
  return written;
}

}  // namespace rs::radio
