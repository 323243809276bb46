// Microsoft Indoor Location Competition 2.0 smartphone traces (one .txt per walk):
// tab-separated lines "<unix_ms>\tTYPE_...\t...", header/footer comments start with '#'
// ("#\tstartTime:<ms>", "#\tendTime:<ms>").
//   TYPE_WAYPOINT        x_m y_m                                   surveyed position
//   TYPE_WIFI            ssid bssid rssi_dbm freq_mhz last_seen_ms  one AP of one scan
//   TYPE_ACCELEROMETER   x y z accuracy                            m/s^2, device frame
//   TYPE_GYROSCOPE       x y z accuracy                            rad/s, device frame
//   TYPE_ROTATION_VECTOR x y z [w] accuracy                        device -> ENU quaternion
// Lines of one WiFi scan share its timestamp. Other TYPE_* lines are skipped and counted.
// This file only reads; pedestrian dead reckoning lives in pipeline/pdr.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"

namespace rs {

// Options of reading the traces (config group parse.ilc20; its PDR and odometry placement
// keys, parse.ilc20.anchor and parse.ilc20.pdr.*, belong to the campaign assembly:
// IlcCampaignOptions in pipeline/pdr/ilc_campaign.h).
struct Ilc20Options {
  // WiFi entries whose last-seen time is older than the scan by more than this are cached
  // results and are dropped (s).
  double wifi_max_age_s = 3.0;

  void Visit(FieldVisitor& v);
  void Check() const;
};

struct Vec3Sample {
  double t_s = 0.0;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};

struct QuatSample {
  double t_s = 0.0;
  Eigen::Quaterniond world_from_device = Eigen::Quaterniond::Identity();  // ENU world.
};

struct Waypoint {
  double t_s = 0.0;
  Eigen::Vector2d p_in_world = Eigen::Vector2d::Zero();
};

// One trace, all streams sorted by time. Times are seconds since `origin_ms`.
struct Ilc20Trace {
  std::string name;  // File stem; used as the device id of its scans.
  long long start_ms = 0;
  long long end_ms = 0;
  std::vector<Waypoint> waypoints;
  std::vector<RadioScan> wifi;
  std::vector<Vec3Sample> accelerometer;
  std::vector<Vec3Sample> gyroscope;
  std::vector<QuatSample> rotation;
  // "TYPE_WIFI" (lines), "wifi_stale" (dropped cached entries), "wifi_duplicate"
  // (same BSSID twice in one scan; the stronger is kept), "skipped:<TYPE>", ...
  std::map<std::string, long long> counts;
};

// Reads one trace file; times are (unix_ms - origin_ms) / 1000. Malformed lines throw
// InputError(path, line, ...).
Ilc20Trace ReadIlc20Trace(const std::string& path, long long origin_ms,
                          const Ilc20Options& options);

// The trace files of a floor: `dir` itself or its path_data_files/ subdirectory, every *.txt,
// sorted by name.
std::vector<std::string> Ilc20TraceFiles(const std::string& dir);

// The "startTime" header of a trace (unix ms); InputError when absent.
long long Ilc20StartTime(const std::string& path);

// Reads every trace of a floor, sorted by start time, with a common time origin: the earliest
// start time rounded down to a whole second.
std::vector<Ilc20Trace> ReadIlc20Floor(const std::string& dir, const Ilc20Options& options);

// Ground-truth position at t_s by linear interpolation between the bracketing waypoints;
// false outside [first, last] waypoint time.
bool WaypointPositionAt(const std::vector<Waypoint>& waypoints, double t_s, Eigen::Vector2d* p);

}  // namespace rs
