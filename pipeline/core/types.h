// Plain data types shared by every layer. No I/O, no algorithms.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/core/se2.h"

namespace rs {

// A robot pose at a time. Times are seconds on the campaign clock.
struct StampedPose {
  double t_s = 0.0;
  Se2 world_from_robot;
};

// Poses sorted by strictly increasing time.
using Trajectory = std::vector<StampedPose>;

// A trajectory with the name it is shown and reported by (e.g. "wifi", "Radio+LiDAR SLAM").
struct NamedTrajectory {
  std::string name;
  Trajectory trajectory;
  std::vector<double> segment_starts_s = {};  // Its sessions (SessionOf); empty: one.
};

enum class Technology { kWifi, kLte };

// "wifi" / "lte".
const char* TechnologyName(Technology tech);
// Parses "wifi" / "lte"; returns false for anything else.
bool ParseTechnology(const std::string& name, Technology* tech);
// The one checked parse of a technology name, for every reader and stage: "wifi" / "lte", else
// InputError(file, line, "<field>: '<name>' is not wifi or lte") (field "" leaves it out).
Technology TechnologyOrThrow(const std::string& name, const std::string& file, int line,
                             const std::string& field);

// One received signal strength reading of one transmitter.
struct RssReading {
  std::string transmitter_id;  // WiFi BSSID ("aa:bb:..") or LTE cell ("lte:<earfcn>:<pci>").
  double rss_dbm = 0.0;        // RSSI for WiFi, RSRP for LTE.
};

// One scan of one device: what a phone reported at time t_s.
struct RadioScan {
  double t_s = 0.0;
  Technology technology = Technology::kWifi;
  std::string device;  // Phone / radio identifier.
  std::vector<RssReading> readings;
};

// One 2D laser scan with its geometry. Beam k points at angle_min + k * angle_increment
// in the sensor frame. Ranges outside [range_min_m, range_max_m] or non-finite are no return.
struct LaserScan {
  double t_s = 0.0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  Se2 robot_from_sensor;  // Mounting pose of the sensor on the robot.
  std::vector<float> ranges_m;
};

// Points of one scan in the sensor frame (valid returns only), with their beam index.
struct ScanPoints {
  double t_s = 0.0;
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  double range_min_m = 0.0;
  double range_max_m = 0.0;
  int num_beams = 0;
  Se2 robot_from_sensor;
  std::vector<Eigen::Vector2f> p_in_sensor;
  std::vector<uint16_t> beam;
};

// Converts valid returns of a scan into points in the sensor frame.
ScanPoints ToPoints(const LaserScan& scan);

// The likelihood of a distance measurement z with scale sigma between positions p_i, p_j.
enum class DistanceForm {
  kGaussian,  // r = (||p_i - p_j|| - z) / sigma: the paper's Gaussian around z (Eq. 5).
  kWithin,    // r = max(0, ||p_i - p_j|| - z) / sigma: at most z apart, no cost inside.
};

// "gaussian" / "within".
const char* DistanceFormName(DistanceForm form);
// Parses "gaussian" / "within"; returns false for anything else.
bool ParseDistanceForm(const std::string& name, DistanceForm* form);

// A relative-pose or distance measurement between two poses, identified by time.
struct Constraint {
  enum class Type { kSe2, kDistance };
  Type type = Type::kSe2;
  double t_i_s = 0.0;
  double t_j_s = 0.0;
  // kSe2: measured i_from_j with a 3x3 information matrix over (x, y, theta).
  Se2 i_from_j;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  // kDistance: measured ||p_i - p_j|| with its standard deviation (kWithin: the bound z and
  // the scale of the cost beyond it).
  double distance_m = 0.0;
  double sigma_m = 1.0;
  DistanceForm form = DistanceForm::kGaussian;
  std::string source;  // "odometry", "wifi", "lte", "icp", "lidar-loop", ...
  // Named scalars kept for debugging (similarity, model mean, fitness, inliers, ...).
  std::vector<std::pair<std::string, double>> attributes;
};

// The value of attribute `key` of `c`, or null when it has none.
const double* FindAttribute(const Constraint& c, const std::string& key);

// True when an earlier robust solve rejected `c`: its attribute robust_weight (rs-optimize
// --out-closures, the final GNC weight) is below 0.5. False without the attribute.
bool RejectedBySolve(const Constraint& c);

// A wall segment of a floor plan.
struct Segment {
  Eigen::Vector2d a;
  Eigen::Vector2d b;
};

}  // namespace rs
