// The parse stage's library entry: read a campaign in one of the supported input formats
// and write the intermediate files (docs/formats.md).
//   native  a radioslam campaign directory (pipeline/io/campaign.h)
//   carmen  a CARMEN log, plain or gzip (pipeline/io/carmen.h)
//   ilc20   a floor of ILC 2.0 smartphone traces (pipeline/io/ilc20.h reads them; they need
//           PDR, so the campaign is assembled in pipeline/pdr/ilc_campaign.h, which also holds
//           the parse stage's whole options struct, ParseStageOptions)
//   rosbag  a ROS1 bag (pipeline/ros/rosbag_campaign.h; optional, RADIOSLAM_WITH_ROS)
// Formats other than native may add radio scans from CSV logs (radio_csv).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/io/campaign.h"
#include "pipeline/io/carmen.h"
#include "pipeline/io/ilc20.h"
#include "pipeline/io/provenance.h"
#include "pipeline/io/radio_csv.h"

namespace rs {

struct RosbagOptions {
  // nav_msgs/Odometry topic of the wheel odometry.
  std::string odometry_topic = "/odom";
  // Where odometry comes from: "topic" (odometry_topic), "tf" (odom_frame -> base frame
  // transforms on tf_topic) or "auto" (the topic when the bag has it, else tf).
  std::string odometry_source = "auto";
  // sensor_msgs/LaserScan or MultiEchoLaserScan topic; "" = no LiDAR.
  std::string scan_topic = "/scan";
  // nav_msgs/Odometry topic of a ground-truth pose source; "" = none.
  std::string ground_truth_topic = "";
  // Expected child_frame_id of the odometry messages; "" accepts any. Odometry from tf
  // follows odom_frame -> base_frame, with "" meaning "base_link".
  std::string base_frame = "";
  // Parent frame of the odometry transforms on tf_topic.
  std::string odom_frame = "odom";
  // tf2_msgs/TFMessage topics of the moving and the static transforms.
  std::string tf_topic = "/tf";
  std::string tf_static_topic = "/tf_static";
  // Laser mounting pose: "config" (robot_from_laser), "tf_static" (the static transforms
  // from the base frame to the scans' frame_id) or "auto" (tf_static when it has that
  // chain, else robot_from_laser).
  std::string laser_mount = "auto";
  // Mounting pose of the laser on the robot {x_m, y_m, theta_rad}.
  std::vector<double> robot_from_laser = {0.0, 0.0, 0.0};
  // Echo kept of each MultiEchoLaserScan beam: "first", "last" or "strongest" (the highest
  // intensity).
  std::string multi_echo = "first";
  // Message time: "header" (header.stamp) or "bag" (the time the bag recorded it).
  std::string time_source = "header";

  void Visit(FieldVisitor& v);
  void Check() const;
};

// The options of the readers below the pdr layer (io, ros): every key of the parse section but
// the ILC campaign assembly's (parse.ilc20.anchor, parse.ilc20.pdr.*), which ParseStageOptions
// (pipeline/pdr/ilc_campaign.h) adds in the group ilc20.
struct ParseOptions {
  // Input format: native | carmen | ilc20 | rosbag.
  std::string format = "native";
  // Readings weaker than this are dropped, as a phone's detection threshold would (dBm).
  double min_rss_dbm = -100.0;
  // LTE readings (RSRP) weaker than this are dropped (dBm); RSRP spans about -140..-44 dBm.
  double min_rsrp_dbm = -140.0;
  // Keep every n-th LiDAR scan (1 keeps all).
  int lidar_stride = 1;
  CarmenOptions carmen;
  Ilc20Options ilc20;
  RosbagOptions rosbag;
  RadioCsvOptions radio_csv;

  void Visit(FieldVisitor& v) { Visit(v, nullptr); }
  // The same, visiting `ilc20_more` (when set) inside the group ilc20 after its own fields.
  void Visit(FieldVisitor& v, const std::function<void(FieldVisitor&)>& ilc20_more);
  void Check() const;
};

// Counters a reader reports (records kept, skipped, out of order), by name. A key starting
// with kWarningPrefix is a warning for the user (its count is 1).
using ParseCounts = std::map<std::string, long long>;
constexpr char kWarningPrefix[] = "warning: ";

// Reads a campaign in the formats the io layer reads itself (native, carmen), then applies
// FinishCampaign. Other formats throw std::invalid_argument: see the file comment.
Campaign LoadCampaign(const std::string& input, const ParseOptions& options,
                      ParseCounts* counts = nullptr);

// The canonical scan geometry of a recorded log: angle_min, angle_increment and the range
// limits rounded to float32, the precision sensor_msgs/LaserScan stores them in (and scans.ply
// the points in). A log read from CARMEN text and the same log converted to a ROS bag then
// give the same doubles, so the same results (without it, -pi/2 and float32(-pi/2), 4.4e-8
// rad apart, fall on either side of lidar.txt's 7th decimal).
void CanonicalizeScanGeometry(LaserScan* scan);

// Robot logs (CARMEN, ROS bags) on one clock: every time rounded to the microsecond, CARMEN's
// resolution (a bag's integer nanoseconds of the same log land on the same microsecond), as
// the double nearest to that count of microseconds, so both sources give the same times.
double CanonicalTime(double t_s);
void CanonicalizeTimes(Campaign* campaign);

// Common tail of every reader: merges radio_csv scans (formats other than native), drops
// weak readings and empty scans, gives the scans of formats other than native their canonical
// geometry (CanonicalizeScanGeometry; a native lidar.txt is read as written), gives carmen and
// rosbag campaigns their canonical times (CanonicalizeTimes), and thins LiDAR scans.
void FinishCampaign(const std::string& input, const ParseOptions& options, Campaign* campaign,
                    ParseCounts* counts = nullptr);

// Input files of a campaign, for provenance hashes.
std::vector<std::string> CampaignInputFiles(const std::string& input, const ParseOptions& options);

// Directory against which radio_csv paths resolve: the input itself when it is a directory,
// else its parent.
std::string InputDirectory(const std::string& input);

// Per-session figures of a campaign (sessions by odometry_segment_starts_s; ground truth
// assigned to sessions by time). Durations and lengths stop at session boundaries.
struct SessionStats {
  std::string name;        // session_names[k], or "session<k>" when unnamed.
  double t_start_s = 0.0;  // First and last odometry time (campaign clock).
  double t_end_s = 0.0;
  double time_offset_s = 0.0;  // Recorded time = t_s - time_offset_s.
  int num_odometry = 0;
  double duration_s = 0.0;
  double odometry_length_m = 0.0;
  double ground_truth_length_m = 0.0;
};
std::vector<SessionStats> CampaignSessionStats(const Campaign& campaign);

// Concatenates campaigns read separately as the sessions of one, in start-time order (the
// earliest time of any record). Each campaign keeps its sessions (named "<campaign>/<name>"
// when it has several, else by the campaign's name; `names` (one per campaign) replaces the
// campaign names when not empty). A campaign starting at or before the end of the previous
// one (several robots at once) is shifted in time to start `gap_s` after it; the shift is
// recorded in session_time_offsets_s. Odometry frames are kept as recorded: no motion is
// invented between sessions. Ground truth, radio and LiDAR scans are shifted alike; the
// LiDAR mounts must agree (InputError on `names`), walls come from the first campaign with
// any. Radio and LiDAR scans that no odometry pose of their session brackets (before a
// campaign's first odometry pose, after its last, between its sessions) are dropped: merged,
// they would be interpolated across the gap to the neighbouring campaign; `counts` (may be
// null) gets "merge.radio_scans_outside_sessions", "merge.lidar_scans_outside_sessions" and a
// warning per campaign. One campaign is returned as is.
Campaign MergeCampaigns(std::vector<Campaign> campaigns, const std::vector<std::string>& names,
                        double gap_s = 1.0, ParseCounts* counts = nullptr);

// Writes the intermediate files into `out_dir`:
//   odometry.json/.tum/.bin (.bin: radioslam.trajectory_binary), ground_truth.json/.tum (when
//   known), fingerprints.json, scans.json + scans.ply, campaign.json (summary).
void WriteIntermediate(const std::string& out_dir, const Campaign& campaign,
                       const Provenance& provenance);

}  // namespace rs
