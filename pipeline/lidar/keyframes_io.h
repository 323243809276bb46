// Keyframes shared by the LiDAR stages: radioslam.keyframes v1 (JSON).
//   {"schema": "radioslam.keyframes", "schema_version": 1, "provenance": {...},
//    "keyframes": [{"t_s": 12.5, "scan_index": 40, "num_points": 412}, ...]}
// scan_index indexes the scans.json list; times strictly increase.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/types.h"
#include "pipeline/io/provenance.h"

namespace rs {

struct Keyframe {
  double t_s = 0.0;
  int scan_index = 0;
  int num_points = 0;  // Prepared (downsampled) points, for information only.
};

void WriteKeyframesJson(const std::string& path, const std::vector<Keyframe>& keyframes,
                        const Provenance& provenance);
// Throws InputError on a malformed file; `num_scans` > 0 also checks scan_index < num_scans
// and that each keyframe's time equals its scan's time when `scans` is given.
std::vector<Keyframe> ReadKeyframesJson(const std::string& path,
                                        const std::vector<ScanPoints>* scans = nullptr);

}  // namespace rs
