// The walls section of a world file: shapes (segment, rect, polyline, polygon, pillar, pillars,
// rooms) and doors cut into them. Internal to rs_sim.
#pragma once

#include <vector>

#include "pipeline/io/strict_yaml.h"
#include "pipeline/sim/world.h"

namespace rs {
namespace sim {

// Reads `walls:` (attenuation_db, door_width_m, items, doors) into wall segments.
void ReadFloorPlan(StrictMap walls_section, std::vector<Wall>* walls);

}  // namespace sim
}  // namespace rs
