// The simulated world: floor plan, radio transmitters, route and sensor parameters, as loaded
// from a world YAML file (data/worlds/*.yaml; the format is described at the top of each world
// file). Loading is strict: an unknown key or a value of the wrong type is an InputError naming
// the file, line and dotted key.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "pipeline/core/se2.h"
#include "pipeline/core/types.h"

namespace rs {

// A wall segment with its radio attenuation.
struct Wall {
  Segment segment;
  double attenuation_db = 0.0;  // WiFi loss when a path crosses it; LTE uses it scaled.
};

struct RouteParams {
  double speed_m_s = 0.4;         // Driving speed on straight legs and arcs.
  double turn_radius_m = 0.5;     // Radius of the arcs that round waypoint corners.
  double turn_rate_rad_s = 0.5;   // Rotation rate when turning in place (sharp turns).
  double max_arc_turn_rad = 2.0;  // Turns sharper than this rotate in place.
  double rate_hz = 10.0;          // Ground-truth / odometry sampling rate.
  double clearance_m = 0.25;      // Minimum distance of every route leg to every wall.
  std::vector<Eigen::Vector2d> waypoints;
  std::vector<int> waypoint_lines;  // YAML line of each waypoint (for error messages).
};

struct OdometryParams {
  double wheel_base_m = 0.5;
  double left_scale = 1.0;                          // Encoder distance / true distance, left wheel.
  double right_scale = 1.0;                         // Same, right wheel.
  double wheel_noise_m_per_sqrt_m = 0.005;          // Std of a wheel increment per sqrt(metre).
  double heading_bias_rad_s = 0.0;                  // Constant gyro-like heading bias.
  double heading_bias_walk_rad_s_per_sqrt_s = 0.0;  // Random walk of that bias.
  double heading_noise_rad_per_sqrt_s = 0.0;        // White heading noise.
};

struct AccessPoint {
  int id = 0;  // BSSID is 02:00:00:00:hh:ll of this number.
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double p0_dbm = 0.0;              // RSS at 1 m.
  double path_loss_exponent = 0.0;  // n in RSS = P0 - 10 n log10(d / 1 m).
  double shadowing_sigma_db = 0.0;
};

struct RadioDevice {
  std::string name;
  double period_s = 2.0;  // Mean time between scans.
  double jitter_s = 0.3;  // Uniform jitter of each scan time, +-.
  double offset_s = 0.0;  // Time of the first scan.
  double bias_db = 0.0;   // Receiver gain offset of this phone.
  int earfcn = 0;         // LTE only: the one band this phone scans.
};

// Radio model shared by WiFi and LTE.
struct RadioParams {
  double p0_dbm = -40.0;
  double path_loss_exponent = 2.5;
  double shadowing_sigma_db = 4.0;
  double shadowing_decorrelation_m = 6.0;  // Gudmundson exp(-d / d_c) correlation distance.
  double noise_sigma_db = 2.0;             // Per-scan Gaussian noise.
  double threshold_dbm = -95.0;            // Weaker readings are never reported.
  double miss_probability = 0.03;          // Random miss probability well above threshold.
  double miss_ramp_db = 6.0;            // Within this margin above threshold misses rise towards 1.
  double max_wall_loss_db = 30.0;       // Cap of the summed wall losses.
  double wall_attenuation_scale = 1.0;  // Multiplies each wall's attenuation_db.
  double penetration_loss_db = 0.0;     // Constant building entry loss (LTE).
  std::vector<RadioDevice> devices;
};

struct LteCell {
  int pci = 0;
  int earfcn = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double p0_dbm = 0.0;
  double path_loss_exponent = 0.0;
  double shadowing_sigma_db = 0.0;
};

struct LidarParams {
  double rate_hz = 2.0;
  double fov_deg = 270.0;
  int beams = 1081;
  double range_min_m = 0.06;
  double range_max_m = 20.0;
  double range_noise_m = 0.02;
  double dropout_probability = 0.01;
  Se2 robot_from_sensor = Se2(0.2, 0.0, 0.0);
};

struct World {
  std::string name;
  std::string source;  // File it was loaded from.
  std::vector<Wall> walls;
  RouteParams route;
  OdometryParams odometry;
  RadioParams wifi;
  std::vector<AccessPoint> aps;
  RadioParams lte;
  std::vector<LteCell> cells;
  LidarParams lidar;
};

// Loads a world file; throws InputError(file, line, "key: problem").
World LoadWorld(const std::string& path);
// Same from text; `origin` names it in messages.
World LoadWorldFromString(const std::string& yaml_text, const std::string& origin);

// "02:00:00:00:01:2a" for id 298.
std::string WifiBssid(int id);

}  // namespace rs
