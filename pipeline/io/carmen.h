// CARMEN robot logs (plain text or gzip): ODOM, FLASER and ROBOTLASER1 messages.
//   ODOM x y theta tv rv accel ts host logger_ts
//   FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ts host logger_ts
//   ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode
//               n r_1..r_n m e_1..e_m laser_x laser_y laser_theta robot_x robot_y robot_theta
//               tv rv forward_safety side_safety turn_axis ts host logger_ts
// FLASER carries no beam angles: they come from CarmenOptions (180 deg, -90..+90 by default).
// In "corrected" logs the poses are scan-matched, so they serve as ground truth.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/io/campaign.h"

namespace rs {

struct CarmenOptions {
  // Field of view of FLASER scans (deg); beam k is at -fov/2 + k * fov / n.
  double flaser_fov_deg = 180.0;
  // Returns outside [range_min_m, range_max_m] are no return (m). ROBOTLASER1's own
  // maximum range is used when it is smaller. The default drops the "no return" values of
  // the shared logs: 50 m in aces-corrected, 81.83 m in intel-corrected.
  double range_min_m = 0.05;
  double range_max_m = 49.9;
  // Mounting pose of the laser on the robot {x_m, y_m, theta_rad}. Empty: from the log's
  // PARAM robot_frontlaser_offset (x only), else identity. ROBOTLASER1 gives it per scan.
  std::vector<double> robot_from_laser;
  // Source of Campaign::odometry: "odom" (ODOM messages; the laser messages' odometry
  // fields when the log has none) or "laser" (the laser messages' odometry fields).
  std::string odometry = "odom";
  // Source of Campaign::ground_truth: "laser" (robot pose of each laser message),
  // "odom" (ODOM messages) or "none".
  std::string ground_truth = "laser";

  void Visit(FieldVisitor& v);
  void Check() const;
};

// What a CARMEN log holds, after dropping records whose time does not increase.
struct CarmenLog {
  Trajectory odom;               // ODOM poses.
  Trajectory laser_odom;         // Robot odometry poses of the laser messages.
  Trajectory laser_robot;        // Robot poses (world_from_robot) of the laser messages.
  std::vector<LaserScan> scans;  // One per laser message, same order as laser_robot.
  Se2 robot_from_laser;          // From options, PARAM or the first ROBOTLASER1.
  // Counters: "ODOM", "FLASER", "ROBOTLASER1" (kept records), "PARAM", "skipped:<TYPE>"
  // (unknown message types), "out_of_order:<TYPE>" (time not after the previous record).
  std::map<std::string, long long> counts;
};

// Reads a CARMEN log; malformed lines throw InputError(path, line, ...).
CarmenLog ReadCarmenLog(const std::string& path, const CarmenOptions& options);

// The campaign of a CARMEN log (no radio): odometry, ground truth and scans per options.
Campaign CarmenCampaign(const CarmenLog& log, const std::string& name,
                        const CarmenOptions& options);

}  // namespace rs
