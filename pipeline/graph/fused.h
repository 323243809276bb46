// The fused WiFi+LTE graph's closure selection (section optimize_fused, issue 9): closures of
// a weaker technology are admitted only between places the stronger one does not already tie.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/types.h"
#include "pipeline/graph/graph_builder.h"

namespace rs {

// A closure of `tied_sources` is tied when a kept distance closure of another source (no
// robust_weight attribute, or one >= 0.5) joins the same two places: with s the travelled
// distance along `odometry` and each closure's ends ordered by s, |s_a - s_a'| <= window_m
// and |s_b - s_b'| <= window_m, each end in the same session as its counterpart
// (`segment_starts_s` as SessionOf). Where WiFi SLAM already ties two places, an LTE closure
// there adds no position the WiFi closure does not give more precisely, only its bound's
// one-sided pull (a within bound only draws poses together, and shrinks a map that is
// already too small).
// Returns per constraint of `files` (concatenated) whether it is tied; false for every
// constraint outside tied_sources and for all when tied_sources is empty.
std::vector<bool> TiedClosures(const std::vector<ConstraintFile>& files, const Trajectory& odometry,
                               const std::vector<double>& segment_starts_s,
                               const std::vector<std::string>& tied_sources, double window_m);

// `files` without the tied closures (TiedClosures); *num_dropped (may be null) counts them.
std::vector<ConstraintFile> DropTiedClosures(const std::vector<ConstraintFile>& files,
                                             const Trajectory& odometry,
                                             const std::vector<double>& segment_starts_s,
                                             const std::vector<std::string>& tied_sources,
                                             double window_m, int* num_dropped);

}  // namespace rs
