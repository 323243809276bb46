// Time lookups on trajectories.
#pragma once

#include <optional>

#include "pipeline/core/types.h"

namespace rs {

// Pose at time t_s by geodesic interpolation between the two bracketing poses.
// Returns nullopt when t_s lies outside [front.t_s, back.t_s] (beyond tolerance_s).
std::optional<Se2> InterpolateAt(const Trajectory& trajectory, double t_s,
                                 double tolerance_s = 1e-6);

// True when t_s lies between the last pose of one session and the first pose of the next
// (more than tolerance_s from both; `segment_starts_s` as SessionOf): the motion there was not
// measured, so no pose may be interpolated there.
bool BetweenSessions(const Trajectory& trajectory, const std::vector<double>& segment_starts_s,
                     double t_s, double tolerance_s = 1e-6);

// InterpolateAt that never interpolates across a session start: nullopt also when
// BetweenSessions (a record of a session taken before its first odometry pose, or after the
// previous session's last one).
std::optional<Se2> InterpolateInSession(const Trajectory& trajectory, double t_s,
                                        const std::vector<double>& segment_starts_s,
                                        double tolerance_s = 1e-6);

// Index of the pose whose time is nearest to t_s; -1 for an empty trajectory.
int NearestIndex(const Trajectory& trajectory, double t_s);

// Cumulative travelled distance at each pose (first entry 0).
std::vector<double> CumulativeDistance(const Trajectory& trajectory);

// Total path length.
double PathLength(const Trajectory& trajectory);

// True when times strictly increase.
bool IsTimeSorted(const Trajectory& trajectory);

// Session index (0-based) of time t_s given the sorted session (segment) starts: the number of
// starts <= t_s.
int SessionOf(const std::vector<double>& segment_starts_s, double t_s);

}  // namespace rs
