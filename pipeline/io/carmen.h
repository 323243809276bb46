// CARMEN robot logs (plain text or gzip): ODOM, FLASER and ROBOTLASER1 messages.
//   ODOM x y theta tv rv accel ts host logger_ts
//   FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ts host logger_ts
//   ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode
//               n r_1..r_n m e_1..e_m laser_x laser_y laser_theta robot_x robot_y robot_theta
//               tv rv forward_safety side_safety turn_axis ts host logger_ts
// FLASER carries no beam angles: they come from CarmenOptions (180 deg, -90..+90 by default).
// In "corrected" logs the poses are scan-matched, so they serve as ground truth.
//
// Clocks. Public logs often carry useless times: printed to 6 significant digits (a few
// distinct values), all zero, or garbage (subnormal numbers). timestamps: sequence then times
// the records by their order in the file, as GMapping processes such logs: laser message k
// (from 0) at (k + 1) / sequence_rate_hz, the ODOM records between two laser messages evenly
// between them. timestamps: auto (the default) detects a useless clock and does so with a
// warning.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/io/campaign.h"

namespace rs {

struct CarmenOptions {
  // Field of view of FLASER scans (deg), centred ahead.
  double flaser_fov_deg = 180.0;
  // Beam k of n: "exclusive" puts it at -fov/2 + k fov/n (the last beam short of +fov/2),
  // "inclusive" at -fov/2 + k fov/(n-1) (both ends), "auto" inclusive for odd n (181, 361
  // beams over 180 deg) and exclusive for even n (180 beams of 1 deg).
  std::string flaser_beam_spacing = "auto";
  // Record times: "log" (the log's ts fields), "sequence" (line order, see the file comment)
  // or "auto" (sequence when the log's clock is useless, with a warning).
  std::string timestamps = "auto";
  // Laser message rate of sequence timing (Hz).
  double sequence_rate_hz = 10.0;
  // auto: a clock is useless when fewer than this share of its laser (or ODOM) times are
  // distinct, when more than this share is zero or does not increase, or when any is
  // subnormal garbage.
  double min_distinct_time_share = 0.5;
  // Dropping more than this share of a message type (times not after the previous record)
  // fails the parse with a message, instead of keeping a few records. intel-corrected drops
  // 33% of its ODOM records (duplicated times), a 6-digit clock 99.5% of its laser messages.
  double max_dropped_share = 0.5;
  // A range value repeating exactly on at least this share of all beams, and the largest
  // value of the log's returns, is a laser's "no return" code (e.g. 32.76 m): such beams
  // become no return (counted as no_return_code_beams). 0 disables.
  double no_return_code_share = 0.01;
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
  // (unknown message types), "out_of_order:<TYPE>" (time not after the previous record),
  // "no_return_code_beams".
  std::map<std::string, long long> counts;
  // Clock the records were timed by: "log" or "sequence".
  std::string clock = "log";
  // Notes for the user, e.g. why the clock fell back to sequence.
  std::vector<std::string> warnings;
};

// Reads a CARMEN log; malformed lines throw InputError(path, line, ...).
CarmenLog ReadCarmenLog(const std::string& path, const CarmenOptions& options);

// The campaign of a CARMEN log (no radio): odometry, ground truth and scans per options.
Campaign CarmenCampaign(const CarmenLog& log, const std::string& name,
                        const CarmenOptions& options);

}  // namespace rs
