// Helpers for the simulator tests.
#pragma once

#include <string>

#include "pipeline/sim/world.h"

namespace rs {

inline std::string WorldPath(const std::string& name) {
  return std::string(RS_SOURCE_DIR) + "/data/worlds/" + name + ".yaml";
}

// A minimal valid world: one closed room, two waypoints, one AP, no LTE.
inline std::string MinimalWorldYaml(const std::string& extra_wall_items = "",
                                    const std::string& wifi_extra = "") {
  return "name: t\n"
         "walls:\n"
         "  items:\n"
         "    - rect: [0, 0, 20, 10]\n" +
         extra_wall_items +
         "route:\n"
         "  waypoints: [[2, 5], [18, 5]]\n"
         "wifi:\n"
         "  devices: [{name: p1}]\n"
         "  aps: [{id: 298, position: [1, 1]}]\n" +
         wifi_extra + "lidar: {rate_hz: 1}\n";
}

}  // namespace rs
