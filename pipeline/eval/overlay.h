// Trajectory overlay figure: ground truth and estimates on one equal-aspect plot, walls under.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/types.h"

namespace rs {

struct OverlayTrack {
  std::string name;  // odometry | wifi | lte | lidar (sets legend text and color)
  Trajectory trajectory;
};

// Writes a PNG atomically.
void SaveOverlayPng(const std::string& path, const Trajectory& ground_truth,
                    const std::vector<OverlayTrack>& tracks, const std::vector<Segment>& walls,
                    const std::string& title, int width_px, int height_px);

}  // namespace rs
