// Ground-truth trajectory of the robot along the route waypoints: straight legs at constant
// speed, corners rounded by arcs of turn_radius_m (curvature-limited), turns sharper than
// max_arc_turn_rad (or too tight for the legs) made by rotating in place.
#pragma once

#include "pipeline/core/types.h"
#include "pipeline/sim/world.h"

namespace rs {
namespace sim {

// Samples world_from_robot at rate_hz from t = 0 to the end of the route.
Trajectory SimulateGroundTruth(const RouteParams& route);

}  // namespace sim
}  // namespace rs
