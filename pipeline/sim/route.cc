#include "pipeline/sim/route.h"

#include <algorithm>
#include <cmath>

namespace rs {
namespace sim {
namespace {

// A constant-twist piece of motion: start pose, twist per second and duration.
struct Piece {
  Se2 start;
  Eigen::Vector3d twist_per_s;  // (v_x, v_y, omega).
  double duration_s;
};

Se2 PoseIn(const Piece& p, double dt_s) {
  return p.start * Se2::Exp(p.twist_per_s * std::clamp(dt_s, 0.0, p.duration_s));
}

Se2 EndOf(const Piece& p) { return PoseIn(p, p.duration_s); }

}  // namespace

Trajectory SimulateGroundTruth(const RouteParams& route) {
  const std::vector<Eigen::Vector2d>& w = route.waypoints;
  const size_t n = w.size();
  const double v = route.speed_m_s;
  std::vector<double> heading(n - 1), leg(n - 1);
  for (size_t k = 0; k + 1 < n; ++k) {
    const Eigen::Vector2d d = w[k + 1] - w[k];
    heading[k] = std::atan2(d.y(), d.x());
    leg[k] = d.norm();
  }
  // Corner k (between legs k-1 and k): tangent length cut from both legs, arc or rotation.
  std::vector<double> cut(n, 0.0), radius(n, 0.0), turn(n, 0.0);
  for (size_t k = 1; k + 1 < n; ++k) {
    turn[k] = NormalizeAngle(heading[k] - heading[k - 1]);
    const double half = std::abs(turn[k]) / 2;
    if (std::abs(turn[k]) < 1e-9 || std::abs(turn[k]) > route.max_arc_turn_rad) continue;
    // Tangent length r tan(phi / 2), limited to 45 % of the shorter adjacent leg.
    const double max_cut = 0.45 * std::min(leg[k - 1], leg[k]);
    const double r = std::min(route.turn_radius_m, max_cut / std::tan(half));
    if (r < 0.1) continue;  // Too tight: rotate in place.
    radius[k] = r;
    cut[k] = r * std::tan(half);
  }
  std::vector<Piece> pieces;
  Se2 pose(w[0], heading[0]);
  for (size_t k = 0; k + 1 < n; ++k) {
    if (k > 0 && radius[k] == 0.0 && std::abs(turn[k]) > 1e-9) {
      pieces.push_back({pose, Eigen::Vector3d(0, 0, std::copysign(route.turn_rate_rad_s, turn[k])),
                        std::abs(turn[k]) / route.turn_rate_rad_s});
      pose = EndOf(pieces.back());
    } else if (k > 0 && radius[k] > 0.0) {
      const double curvature = std::copysign(1.0 / radius[k], turn[k]);
      pieces.push_back(
          {pose, Eigen::Vector3d(v, 0, v * curvature), radius[k] * std::abs(turn[k]) / v});
      pose = EndOf(pieces.back());
    }
    // Re-anchor on the ideal geometry so rounding never accumulates.
    pose = Se2(w[k] + cut[k] * Eigen::Vector2d(std::cos(heading[k]), std::sin(heading[k])),
               heading[k]);
    const double straight = leg[k] - cut[k] - cut[k + 1];
    if (straight > 1e-9) {
      pieces.push_back({pose, Eigen::Vector3d(v, 0, 0), straight / v});
      pose = EndOf(pieces.back());
    }
  }
  double total_s = 0.0;
  for (const Piece& p : pieces) total_s += p.duration_s;

  Trajectory gt;
  const double dt = 1.0 / route.rate_hz;
  size_t piece = 0;
  double piece_start_s = 0.0;
  const long long samples = static_cast<long long>(std::floor(total_s / dt + 1e-9));
  for (long long i = 0; i <= samples; ++i) {
    const double t = std::round(i * dt * 1000.0) / 1000.0;
    while (piece + 1 < pieces.size() && t > piece_start_s + pieces[piece].duration_s) {
      piece_start_s += pieces[piece].duration_s;
      ++piece;
    }
    gt.push_back({t, PoseIn(pieces[piece], t - piece_start_s)});
  }
  return gt;
}

}  // namespace sim
}  // namespace rs
