// Trajectory overlay figure: ground truth and estimates on one equal-aspect plot, walls under.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/types.h"

namespace rs {

// name: odometry | wifi | lte | fused | lidar (sets legend text and color).
using OverlayTrack = NamedTrajectory;

// Writes a PNG atomically.
void SaveOverlayPng(const std::string& path, const Trajectory& ground_truth,
                    const std::vector<OverlayTrack>& tracks, const std::vector<Segment>& walls,
                    const std::string& title, int width_px, int height_px);

// One estimate coloured by session (`session_starts_s`: start of each session after the
// first; `names` label the first ten in the legend), the ground truth thin on top.
void SaveSessionOverlayPng(const std::string& path, const Trajectory& ground_truth,
                           const Trajectory& estimate, const std::vector<double>& session_starts_s,
                           const std::vector<std::string>& names, const std::vector<Segment>& walls,
                           const std::string& title, int width_px, int height_px);

}  // namespace rs
