#include "pipeline/eval/map_quality.h"

#include <algorithm>
#include <cmath>

#include "pipeline/io/json_util.h"

namespace rs {
namespace {

double PointSegmentDistance(const Eigen::Vector2d& p, const Segment& s) {
  const Eigen::Vector2d d = s.b - s.a;
  const double len_sq = d.squaredNorm();
  const double t = len_sq > 0 ? std::clamp((p - s.a).dot(d) / len_sq, 0.0, 1.0) : 0.0;
  return (s.a + t * d - p).norm();
}

}  // namespace

MapQuality EvaluateMapQuality(const OccupancyGrid& g, const std::vector<Segment>& walls,
                              double occupied_thresh, double tolerance_m, double sample_step_m) {
  MapQuality q;
  std::vector<unsigned char> occupied(g.log_odds.size(), 0);
  int near = 0;
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      if (!(g.Probability(c, r) > occupied_thresh)) continue;
      occupied[static_cast<size_t>(r) * g.cols + c] = 1;
      ++q.occupied_cells;
      const Eigen::Vector2d centre = g.CellCentre(c, r);
      for (const Segment& w : walls) {
        if (PointSegmentDistance(centre, w) <= tolerance_m) {
          ++near;
          break;
        }
      }
    }
  }
  q.occupied_near_wall_share = q.occupied_cells > 0 ? double(near) / q.occupied_cells : 0.0;
  const int reach = static_cast<int>(std::ceil(tolerance_m / g.resolution_m)) + 1;
  int samples = 0, seen = 0;
  for (const Segment& w : walls) {
    const double len = (w.b - w.a).norm();
    q.wall_length_m += len;
    const int n = std::max(1, static_cast<int>(std::ceil(len / sample_step_m)));
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d p = w.a + (w.b - w.a) * (static_cast<double>(k) / n);
      ++samples;
      const int pc = static_cast<int>(std::floor((p.x() - g.origin_m.x()) / g.resolution_m));
      const int pr = static_cast<int>(std::floor((p.y() - g.origin_m.y()) / g.resolution_m));
      bool found = false;
      for (int r = std::max(0, pr - reach); r <= std::min(g.rows - 1, pr + reach) && !found; ++r) {
        for (int c = std::max(0, pc - reach); c <= std::min(g.cols - 1, pc + reach); ++c) {
          if (occupied[static_cast<size_t>(r) * g.cols + c] &&
              (g.CellCentre(c, r) - p).norm() <= tolerance_m) {
            found = true;
            break;
          }
        }
      }
      seen += found ? 1 : 0;
    }
  }
  q.observed_wall_share = samples > 0 ? double(seen) / samples : 0.0;
  return q;
}

std::vector<NamedMapQuality> EvaluateMaps(const RasterizeResult& result,
                                          const std::vector<Segment>& walls,
                                          const RasterizeOptions& options) {
  std::vector<NamedMapQuality> out;
  for (size_t m = 0; m < result.maps.size(); ++m) {
    const RasterizedMap& map = result.maps[m];
    out.push_back({map.name, map.scans_used, map.scans_skipped,
                   EvaluateMapQuality(m == 0 ? result.main_grid : map.grid, walls,
                                      options.grid.occupied_thresh, options.wall_tolerance_m,
                                      options.wall_sample_m)});
  }
  return out;
}

void WriteMapQualityJson(const std::string& path, const std::vector<NamedMapQuality>& maps,
                         const RasterizeOptions& options, const Provenance& provenance) {
  Json list = Json::array();
  for (const NamedMapQuality& m : maps) {
    list.push_back({{"name", m.name},
                    {"scans_used", m.scans_used},
                    {"scans_skipped", m.scans_skipped},
                    {"occupied_cells", m.quality.occupied_cells},
                    {"occupied_near_wall_share", m.quality.occupied_near_wall_share},
                    {"wall_length_m", m.quality.wall_length_m},
                    {"observed_wall_share", m.quality.observed_wall_share}});
  }
  Json doc = NewDocument("radioslam.map_quality", 1, provenance);
  doc["tolerance_m"] = options.wall_tolerance_m;
  doc["sample_step_m"] = options.wall_sample_m;
  doc["resolution_m"] = options.grid.resolution_m;
  doc["maps"] = std::move(list);
  WriteJsonFile(path, doc, true);
}

}  // namespace rs
