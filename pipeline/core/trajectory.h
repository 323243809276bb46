// Time lookups on trajectories.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "pipeline/core/types.h"

namespace rs {

// Pose at time t_s by geodesic interpolation between the two bracketing poses, ignoring
// sessions (PoseInSessions with none).
// Returns nullopt when t_s lies outside [front.t_s, back.t_s] (beyond tolerance_s).
std::optional<Se2> InterpolateAt(const Trajectory& trajectory, double t_s,
                                 double tolerance_s = 1e-6);

// True when t_s lies between the last pose of one session and the first pose of the next
// (more than tolerance_s from both; `segment_starts_s` as SessionOf): the motion there was not
// measured, so no pose may be interpolated there.
bool BetweenSessions(const Trajectory& trajectory, const std::vector<double>& segment_starts_s,
                     double t_s, double tolerance_s = 1e-6);

// Where a time falls on a trajectory made of sessions: between poses a and b, at fraction
// alpha of the way (a == b at or beyond the first or last pose, or when snapped; at a later
// pose's own time alpha is 1); t_s is the time placed (moved onto a session's end pose when
// snapped).
struct TrajectoryPoint {
  double t_s = 0.0;
  size_t a = 0, b = 0;
  double alpha = 0.0;
  bool snapped = false;
};

// The one pose lookup of a trajectory with sessions (`segment_starts_s` as SessionOf): inside a
// session, between the two bracketing poses; in a gap between two sessions (BetweenSessions
// with tolerance_s: the motion there was not measured, so nothing is interpolated across it)
// within snap_s of the earlier session's last pose or the later one's first, at that pose (the
// nearer; the earlier on a tie); farther in a gap, or outside [front.t_s - tolerance_s,
// back.t_s + tolerance_s], nullopt. Without sessions it is InterpolateAt.
std::optional<TrajectoryPoint> LocateInSessions(const Trajectory& trajectory, double t_s,
                                                const std::vector<double>& segment_starts_s,
                                                double snap_s = 0.0, double tolerance_s = 1e-6);

// The pose at a located point: the pose itself when a == b, else the geodesic interpolation.
Se2 PoseAt(const Trajectory& trajectory, const TrajectoryPoint& point);

// PoseAt(LocateInSessions(...)): the pose at t_s, or nullopt where LocateInSessions has none.
std::optional<Se2> PoseInSessions(const Trajectory& trajectory, double t_s,
                                  const std::vector<double>& segment_starts_s, double snap_s = 0.0,
                                  double tolerance_s = 1e-6);

// Index of the pose whose time is nearest to t_s; -1 for an empty trajectory.
int NearestIndex(const Trajectory& trajectory, double t_s);

// Cumulative travelled distance at each pose (first entry 0).
std::vector<double> CumulativeDistance(const Trajectory& trajectory);

// A per-pose quantity `values` (one per pose of `trajectory`: the travelled distance of
// CumulativeDistance, a cumulative turn, ...) at time t_s, linear between poses; clamped to
// the first and last pose outside the trajectory's time span.
double InterpolateScalar(const Trajectory& trajectory, const std::vector<double>& values,
                         double t_s);

// Total path length.
double PathLength(const Trajectory& trajectory);

// True when times strictly increase.
bool IsTimeSorted(const Trajectory& trajectory);

// Session index (0-based) of time t_s given the sorted session (segment) starts: the number of
// starts <= t_s.
int SessionOf(const std::vector<double>& segment_starts_s, double t_s);

}  // namespace rs
