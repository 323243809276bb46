// Keyframes shared by the LiDAR stages: radioslam.keyframes v2 (JSON).
//   {"schema": "radioslam.keyframes", "schema_version": 2, "provenance": {...},
//    "scan_prep": {...lidar_odometry.scan_prep...},
//    "keyframes": [{"t_s": 12.5, "scan_index": 40, "num_points": 412}, ...]}
// scan_index indexes the scans.json list; times strictly increase. scan_prep is the scan
// preparation the keyframes were selected with; the later LiDAR stages prepare the same
// scans with it, so it is configured once (lidar_odometry.scan_prep).
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/types.h"
#include "pipeline/io/provenance.h"
#include "pipeline/lidar/scan_prep.h"

namespace rs {

struct Keyframe {
  double t_s = 0.0;
  int scan_index = 0;
  int num_points = 0;  // Prepared (downsampled) points, for information only.
};

void WriteKeyframesJson(const std::string& path, const std::vector<Keyframe>& keyframes,
                        const ScanPrepOptions& scan_prep, const Provenance& provenance);
// Throws InputError on a malformed file (also a v1 file, which has no scan_prep). With
// `scans`, also checks scan_index < scans->size() and that each keyframe's time equals its
// scan's time. With `scan_prep`, fills it from the file (checked).
std::vector<Keyframe> ReadKeyframesJson(const std::string& path,
                                        const std::vector<ScanPoints>* scans = nullptr,
                                        ScanPrepOptions* scan_prep = nullptr);

}  // namespace rs
