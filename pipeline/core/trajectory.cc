#include "pipeline/core/trajectory.h"

#include <algorithm>
#include <cmath>

namespace rs {

std::optional<Se2> InterpolateAt(const Trajectory& trajectory, double t_s, double tolerance_s) {
  return PoseInSessions(trajectory, t_s, {}, 0.0, tolerance_s);
}

namespace {

// Index of the first pose at or after t_s (trajectory.size() when none).
size_t FirstAtOrAfter(const Trajectory& trajectory, double t_s) {
  auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t_s,
                             [](const StampedPose& p, double t) { return p.t_s < t; });
  return static_cast<size_t>(it - trajectory.begin());
}

// BetweenSessions for t_s bracketed by poses b - 1 and b (b = FirstAtOrAfter(t_s)).
bool InGap(const Trajectory& trajectory, const std::vector<double>& segment_starts_s, double t_s,
           size_t b, double tolerance_s) {
  if (segment_starts_s.empty() || b == 0 || b >= trajectory.size()) return false;
  const StampedPose& after = trajectory[b];
  const StampedPose& before = trajectory[b - 1];
  if (t_s - before.t_s <= tolerance_s || after.t_s - t_s <= tolerance_s) return false;
  return SessionOf(segment_starts_s, before.t_s) != SessionOf(segment_starts_s, after.t_s);
}

}  // namespace

bool BetweenSessions(const Trajectory& trajectory, const std::vector<double>& segment_starts_s,
                     double t_s, double tolerance_s) {
  if (segment_starts_s.empty() || trajectory.empty()) return false;
  return InGap(trajectory, segment_starts_s, t_s, FirstAtOrAfter(trajectory, t_s), tolerance_s);
}

std::optional<TrajectoryPoint> LocateInSessions(const Trajectory& trajectory, double t_s,
                                                const std::vector<double>& segment_starts_s,
                                                double snap_s, double tolerance_s) {
  if (trajectory.empty()) return std::nullopt;
  if (t_s < trajectory.front().t_s - tolerance_s || t_s > trajectory.back().t_s + tolerance_s) {
    return std::nullopt;
  }
  const size_t b = FirstAtOrAfter(trajectory, t_s);  // The one search.
  TrajectoryPoint point;
  point.t_s = t_s;
  if (b == 0 || b == trajectory.size()) {
    point.a = point.b = std::min(b, trajectory.size() - 1);
    return point;
  }
  const size_t a = b - 1;
  if (InGap(trajectory, segment_starts_s, t_s, b, tolerance_s)) {
    const double after_end_s = t_s - trajectory[a].t_s, before_start_s = trajectory[b].t_s - t_s;
    if (std::min(after_end_s, before_start_s) > snap_s) return std::nullopt;
    point.a = point.b = after_end_s <= before_start_s ? a : b;
    point.t_s = trajectory[point.a].t_s;
    point.snapped = true;
    return point;
  }
  // At pose b's own time alpha is 1: PoseAt interpolates to it, as InterpolateAt always did
  // (the pose graph's and the LiDAR chain's results are chaotic to the last bit).
  point.a = a;
  point.b = b;
  point.alpha = (t_s - trajectory[a].t_s) / (trajectory[b].t_s - trajectory[a].t_s);
  return point;
}

Se2 PoseAt(const Trajectory& trajectory, const TrajectoryPoint& point) {
  if (point.a == point.b) return trajectory[point.a].world_from_robot;
  return Interpolate(trajectory[point.a].world_from_robot, trajectory[point.b].world_from_robot,
                     point.alpha);
}

std::optional<Se2> PoseInSessions(const Trajectory& trajectory, double t_s,
                                  const std::vector<double>& segment_starts_s, double snap_s,
                                  double tolerance_s) {
  const std::optional<TrajectoryPoint> point =
      LocateInSessions(trajectory, t_s, segment_starts_s, snap_s, tolerance_s);
  if (!point) return std::nullopt;
  return PoseAt(trajectory, *point);
}

int NearestIndex(const Trajectory& trajectory, double t_s) {
  if (trajectory.empty()) return -1;
  auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t_s,
                             [](const StampedPose& p, double t) { return p.t_s < t; });
  if (it == trajectory.begin()) return 0;
  if (it == trajectory.end()) return static_cast<int>(trajectory.size()) - 1;
  const int j = static_cast<int>(it - trajectory.begin());
  return (t_s - trajectory[j - 1].t_s) <= (trajectory[j].t_s - t_s) ? j - 1 : j;
}

std::vector<double> CumulativeDistance(const Trajectory& trajectory) {
  std::vector<double> d(trajectory.size(), 0.0);
  for (size_t i = 1; i < trajectory.size(); ++i) {
    d[i] = d[i - 1] + (trajectory[i].world_from_robot.translation() -
                       trajectory[i - 1].world_from_robot.translation())
                          .norm();
  }
  return d;
}

double InterpolateScalar(const Trajectory& trajectory, const std::vector<double>& values,
                         double t_s) {
  const auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t_s,
                                   [](const StampedPose& p, double t) { return p.t_s < t; });
  if (it == trajectory.begin()) return values.front();
  if (it == trajectory.end()) return values.back();
  const size_t k = static_cast<size_t>(it - trajectory.begin());
  const double dt = trajectory[k].t_s - trajectory[k - 1].t_s;
  const double w = dt > 0.0 ? (t_s - trajectory[k - 1].t_s) / dt : 0.0;
  return values[k - 1] + w * (values[k] - values[k - 1]);
}

double PathLength(const Trajectory& trajectory) {
  const std::vector<double> d = CumulativeDistance(trajectory);
  return d.empty() ? 0.0 : d.back();
}

bool IsTimeSorted(const Trajectory& trajectory) {
  for (size_t i = 1; i < trajectory.size(); ++i) {
    if (!(trajectory[i].t_s > trajectory[i - 1].t_s)) return false;
  }
  return true;
}

int SessionOf(const std::vector<double>& segment_starts_s, double t_s) {
  return static_cast<int>(std::upper_bound(segment_starts_s.begin(), segment_starts_s.end(), t_s) -
                          segment_starts_s.begin());
}

}  // namespace rs
