// The native campaign format: a directory of plain-text logs that a robot (or the
// simulator) records. See docs/formats.md, "Native campaign".
//   campaign.yaml      name, format version, LiDAR mounting pose
//   odometry.csv       t_s,x_m,y_m,theta_rad        integrated wheel odometry (odom frame)
//   wifi.csv           t_s,device,bssid,ssid,rssi_dbm,freq_mhz
//   lte.csv            t_s,device,earfcn,pci,rsrp_dbm
//   lidar.txt          t_s angle_min_rad angle_increment_rad range_min_m range_max_m n r_0..r_n-1
//   ground_truth.csv   t_s,x_m,y_m,theta_rad        optional
//   walls.csv          x0_m,y0_m,x1_m,y1_m          optional true floor plan (simulated worlds)
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/types.h"

namespace rs {

struct Campaign {
  std::string name;
  Trajectory odometry;  // odom_from_robot, as the wheel encoders integrate it.
  // Times of odometry poses that start a new segment: the motion from the previous pose was
  // not measured (e.g. the next smartphone trace of a floor). Empty: one continuous odometry.
  std::vector<double> odometry_segment_starts_s;
  // A segment is a session (one recording with its own odometry frame). Their names, one
  // per session with the first included, or empty (unnamed).
  std::vector<std::string> session_names;
  // Per session (or empty = all 0): what was added to the session's recorded times to keep
  // the campaign clock strictly increasing when campaigns overlapping in time were merged
  // (recorded time = t_s - offset).
  std::vector<double> session_time_offsets_s;
  Trajectory ground_truth;       // world_from_robot; empty when unknown.
  std::vector<RadioScan> radio;  // WiFi and LTE scans of every device, by time.
  std::vector<LaserScan> scans;  // LiDAR scans, by time.
  Se2 robot_from_lidar;          // Mounting pose of the LiDAR.
  std::vector<Segment> walls;    // True floor plan in the world frame; empty when unknown.
};

// Number of sessions of a campaign (segment starts + 1).
inline size_t NumSessions(const Campaign& c) { return c.odometry_segment_starts_s.size() + 1; }

// Writes a campaign directory (creates it). Each file is written atomically.
void WriteNativeCampaign(const std::string& dir, const Campaign& campaign);

// Reads a campaign directory. Missing optional files leave the field empty; malformed lines
// throw InputError(file, line, ...).
Campaign ReadNativeCampaign(const std::string& dir);

// Reads / writes a walls.csv floor plan (header x0_m,y0_m,x1_m,y1_m).
std::vector<Segment> ReadWallsCsv(const std::string& path);
void WriteWallsCsv(const std::string& path, const std::vector<Segment>& walls);

// Transmitter ID of an LTE cell: "lte:<earfcn>:<pci>".
std::string LteCellId(int earfcn, int pci);

// Files of a campaign directory that exist, for input hashes.
std::vector<std::string> NativeCampaignFiles(const std::string& dir);

}  // namespace rs
