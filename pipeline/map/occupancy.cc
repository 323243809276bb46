#include "pipeline/map/occupancy.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "pipeline/io/atomic_file.h"

namespace rs {

void OccupancyOptions::Visit(FieldVisitor& v) {
  v.Field("resolution_m", &resolution_m, "cell size (m)");
  v.Field("hit_log_odds", &hit_log_odds, "log-odds added at a scan end point");
  v.Field("miss_log_odds", &miss_log_odds, "log-odds added where a ray passes (negative)");
  v.Field("min_log_odds", &min_log_odds, "lower clamp of the log-odds");
  v.Field("max_log_odds", &max_log_odds, "upper clamp of the log-odds");
  v.Field("occupied_thresh", &occupied_thresh, "occupied above this probability (map.yaml)");
  v.Field("free_thresh", &free_thresh, "free below this probability (map.yaml)");
  v.Field("margin_m", &margin_m, "border around all rays (m)");
  v.Field("max_cells", &max_cells, "largest grid (cells); a larger map is an error");
}

void OccupancyOptions::Check() const {
  Require(resolution_m >= 0.005 && resolution_m <= 1.0, "resolution_m", "must be in [0.005, 1]");
  Require(hit_log_odds > 0.0, "hit_log_odds", "must be > 0");
  Require(miss_log_odds < 0.0, "miss_log_odds", "must be < 0");
  Require(min_log_odds < 0.0, "min_log_odds", "must be < 0");
  Require(max_log_odds > 0.0, "max_log_odds", "must be > 0");
  Require(occupied_thresh > 0.5 && occupied_thresh < 1.0, "occupied_thresh", "must be in (0.5, 1)");
  Require(free_thresh > 0.0 && free_thresh < 0.5, "free_thresh", "must be in (0, 0.5)");
  Require(margin_m >= 0.0, "margin_m", "must be >= 0");
  Require(max_cells >= 1, "max_cells", "must be >= 1");
}

double OccupancyGrid::Probability(int col, int row) const {
  const double l = log_odds[static_cast<size_t>(row) * cols + col];
  return 1.0 - 1.0 / (1.0 + std::exp(l));
}

bool OccupancyGrid::CellOf(const Eigen::Vector2d& p, int* col, int* row) const {
  const double cx = std::floor((p.x() - origin_m.x()) / resolution_m);
  const double cy = std::floor((p.y() - origin_m.y()) / resolution_m);
  if (cx < 0 || cy < 0 || cx >= cols || cy >= rows) return false;
  *col = static_cast<int>(cx);
  *row = static_cast<int>(cy);
  return true;
}

namespace {

// Origin on a multiple of the resolution so maps of the same area line up, and the size in
// cells (doubles, >= 1; infinite or NaN for non-finite bounds).
Eigen::Vector2d GridOrigin(const Eigen::Vector2d& lo_m, const OccupancyOptions& o) {
  return ((lo_m.array() - o.margin_m) / o.resolution_m).floor() * o.resolution_m;
}
Eigen::Vector2d GridSize(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m,
                         const OccupancyOptions& o) {
  const Eigen::Vector2d extent = hi_m + Eigen::Vector2d::Constant(o.margin_m) - GridOrigin(lo_m, o);
  return (extent / o.resolution_m).array().ceil().max(1.0);
}

}  // namespace

double GridCells(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m,
                 const OccupancyOptions& o) {
  const Eigen::Vector2d size = GridSize(lo_m, hi_m, o);
  const double cells = size.x() * size.y();
  return std::isfinite(cells) ? cells : HUGE_VAL;
}

OccupancyGrid MakeGrid(const Eigen::Vector2d& lo_m, const Eigen::Vector2d& hi_m,
                       const OccupancyOptions& o) {
  if (!(GridCells(lo_m, hi_m, o) <= o.max_cells)) {
    throw std::invalid_argument("MakeGrid: more than max_cells cells");
  }
  OccupancyGrid g;
  g.resolution_m = o.resolution_m;
  g.origin_m = GridOrigin(lo_m, o);
  const Eigen::Vector2d size = GridSize(lo_m, hi_m, o);
  g.cols = static_cast<int>(size.x());
  g.rows = static_cast<int>(size.y());
  g.log_odds.assign(static_cast<size_t>(g.cols) * g.rows, 0.0f);
  g.observed.assign(g.log_odds.size(), 0);
  return g;
}

void ScanBounds(const std::vector<PosedScan>& scans, Eigen::Vector2d* lo, Eigen::Vector2d* hi) {
  *lo = Eigen::Vector2d::Constant(1e300);
  *hi = Eigen::Vector2d::Constant(-1e300);
  for (const PosedScan& s : scans) {
    *lo = lo->cwiseMin(s.world_from_sensor.translation());
    *hi = hi->cwiseMax(s.world_from_sensor.translation());
    for (const auto& p : s.p_in_sensor) {
      const Eigen::Vector2d w = s.world_from_sensor * p;
      *lo = lo->cwiseMin(w);
      *hi = hi->cwiseMax(w);
    }
  }
  if (scans.empty()) *lo = *hi = Eigen::Vector2d::Zero();
}

void Integrate(const std::vector<PosedScan>& scans, const OccupancyOptions& o,
               OccupancyGrid* grid) {
  OccupancyGrid& g = *grid;
  // Per-scan stamps: a cell gets at most one hit or one miss per scan; hits win.
  std::vector<int> hit_stamp(g.log_odds.size(), -1), miss_stamp(g.log_odds.size(), -1);
  auto apply = [&](size_t idx, double delta) {
    g.log_odds[idx] = static_cast<float>(
        std::min(o.max_log_odds, std::max(o.min_log_odds, g.log_odds[idx] + delta)));
    g.observed[idx] = 1;
  };
  for (int s = 0; s < static_cast<int>(scans.size()); ++s) {
    const PosedScan& scan = scans[s];
    int c0 = 0, r0 = 0;
    if (!g.CellOf(scan.world_from_sensor.translation(), &c0, &r0)) continue;
    std::vector<std::pair<int, int>> ends;
    ends.reserve(scan.p_in_sensor.size());
    for (const auto& p : scan.p_in_sensor) {
      int c = 0, r = 0;
      if (!g.CellOf(scan.world_from_sensor * p, &c, &r)) continue;
      ends.emplace_back(c, r);
      hit_stamp[static_cast<size_t>(r) * g.cols + c] = s;
    }
    for (const auto& [c1, r1] : ends) {
      // Bresenham from the sensor cell to the end cell (exclusive).
      int x = c0, y = r0;
      const int dx = std::abs(c1 - c0), dy = -std::abs(r1 - r0);
      const int sx = c0 < c1 ? 1 : -1, sy = r0 < r1 ? 1 : -1;
      int err = dx + dy;
      while (x != c1 || y != r1) {
        const size_t idx = static_cast<size_t>(y) * g.cols + x;
        if (hit_stamp[idx] != s && miss_stamp[idx] != s) {
          miss_stamp[idx] = s;
          apply(idx, o.miss_log_odds);
        }
        const int e2 = 2 * err;
        if (e2 >= dy) {
          err += dy;
          x += sx;
        }
        if (e2 <= dx) {
          err += dx;
          y += sy;
        }
      }
    }
    for (const auto& [c, r] : ends) {
      const size_t idx = static_cast<size_t>(r) * g.cols + c;
      if (hit_stamp[idx] == s) {
        hit_stamp[idx] = -2 - s;  // Applied once for this scan.
        apply(idx, o.hit_log_odds);
      }
    }
  }
}

OccupancyGrid BuildOccupancyGrid(const std::vector<PosedScan>& scans,
                                 const OccupancyOptions& options) {
  Eigen::Vector2d lo, hi;
  ScanBounds(scans, &lo, &hi);
  OccupancyGrid grid = MakeGrid(lo, hi, options);
  Integrate(scans, options, &grid);
  return grid;
}

std::vector<unsigned char> TrinaryImage(const OccupancyGrid& g, const OccupancyOptions& o) {
  std::vector<unsigned char> px(g.log_odds.size(), 205);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      if (!g.observed[static_cast<size_t>(r) * g.cols + c]) continue;
      const double p = g.Probability(c, r);
      unsigned char v = 205;
      if (p > o.occupied_thresh) v = 0;
      if (p < o.free_thresh) v = 254;
      px[static_cast<size_t>(g.rows - 1 - r) * g.cols + c] = v;
    }
  }
  return px;
}

std::vector<unsigned char> ProbabilityImage(const OccupancyGrid& g) {
  std::vector<unsigned char> px(g.log_odds.size());
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      px[static_cast<size_t>(g.rows - 1 - r) * g.cols + c] =
          static_cast<unsigned char>(std::lround(255.0 * (1.0 - g.Probability(c, r))));
    }
  }
  return px;
}

void WriteMapServer(const std::string& pgm_path, const std::string& yaml_path,
                    const OccupancyGrid& g, const OccupancyOptions& o) {
  const std::vector<unsigned char> px = TrinaryImage(g, o);
  WriteFileAtomically(
      pgm_path,
      [&](std::ostream& out) {
        out << "P5\n" << g.cols << " " << g.rows << "\n255\n";
        out.write(reinterpret_cast<const char*>(px.data()),
                  static_cast<std::streamsize>(px.size()));
      },
      true);
  const std::string image = pgm_path.substr(pgm_path.find_last_of('/') + 1);
  char text[512];
  std::snprintf(text, sizeof(text),
                "image: %s\nresolution: %.6f\norigin: [%.6f, %.6f, 0.000000]\nnegate: 0\n"
                "occupied_thresh: %.6f\nfree_thresh: %.6f\n",
                image.c_str(), g.resolution_m, g.origin_m.x(), g.origin_m.y(), o.occupied_thresh,
                o.free_thresh);
  WriteTextAtomically(yaml_path, text);
}

}  // namespace rs
