#include "pipeline/io/parse.h"

#include <algorithm>
#include <set>

#include "pipeline/core/trajectory.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {

void ParseOptions::Visit(FieldVisitor& v) {
  v.Field("format", &format, "input format: native");
  v.Field("min_rss_dbm", &min_rss_dbm, "drop readings weaker than this (dBm)");
  v.Field("lidar_stride", &lidar_stride, "keep every n-th LiDAR scan");
}

void ParseOptions::Check() const {
  Require(format == "native", "format", "must be 'native'");
  Require(min_rss_dbm <= 0.0 && min_rss_dbm >= -160.0, "min_rss_dbm", "must be in [-160, 0]");
  Require(lidar_stride >= 1, "lidar_stride", "must be >= 1");
}

Campaign LoadCampaign(const std::string& input, const ParseOptions& options) {
  Campaign c = ReadNativeCampaign(input);
  for (RadioScan& s : c.radio) {
    s.readings.erase(std::remove_if(s.readings.begin(), s.readings.end(),
                                    [&](const RssReading& r) {
                                      return r.rss_dbm < options.min_rss_dbm;
                                    }),
                     s.readings.end());
  }
  c.radio.erase(std::remove_if(c.radio.begin(), c.radio.end(),
                               [](const RadioScan& s) { return s.readings.empty(); }),
                c.radio.end());
  if (options.lidar_stride > 1) {
    std::vector<LaserScan> kept;
    for (size_t i = 0; i < c.scans.size(); i += options.lidar_stride) kept.push_back(c.scans[i]);
    c.scans = std::move(kept);
  }
  return c;
}

std::vector<std::string> CampaignInputFiles(const std::string& input,
                                            const ParseOptions& /*options*/) {
  return NativeCampaignFiles(input);
}

void WriteIntermediate(const std::string& out_dir, const Campaign& c, const Provenance& provenance) {
  WriteTrajectoryJson(out_dir + "/odometry.json", c.odometry, provenance);
  WriteTrajectoryTum(out_dir + "/odometry.tum", c.odometry);
  if (!c.ground_truth.empty()) {
    WriteTrajectoryJson(out_dir + "/ground_truth.json", c.ground_truth, provenance);
    WriteTrajectoryTum(out_dir + "/ground_truth.tum", c.ground_truth);
  }
  if (!c.walls.empty()) WriteWallsCsv(out_dir + "/walls.csv", c.walls);
  WriteRadioScansJson(out_dir + "/fingerprints.json", c.radio, provenance);
  std::vector<ScanPoints> points;
  points.reserve(c.scans.size());
  for (const LaserScan& s : c.scans) points.push_back(ToPoints(s));
  WriteScans(out_dir + "/scans.json", out_dir + "/scans.ply", points, provenance);

  // Summary, the numbers of the paper's Table I that the campaign alone determines.
  Json summary = NewDocument("radioslam.campaign_summary", 1, provenance);
  summary["name"] = c.name;
  summary["duration_s"] = c.odometry.empty() ? 0.0 : c.odometry.back().t_s - c.odometry.front().t_s;
  summary["odometry_length_m"] = PathLength(c.odometry);
  summary["ground_truth_length_m"] = PathLength(c.ground_truth);
  summary["num_odometry"] = c.odometry.size();
  summary["num_ground_truth"] = c.ground_truth.size();
  summary["num_scans"] = c.scans.size();
  for (Technology tech : {Technology::kWifi, Technology::kLte}) {
    std::set<std::string> ids, devices;
    size_t scans = 0, readings = 0;
    for (const RadioScan& s : c.radio) {
      if (s.technology != tech) continue;
      ++scans;
      readings += s.readings.size();
      devices.insert(s.device);
      for (const RssReading& r : s.readings) ids.insert(r.transmitter_id);
    }
    summary[TechnologyName(tech)] = {
        {"num_scans", scans},
        {"num_devices", devices.size()},
        {"num_transmitters", ids.size()},
        {"transmitters_per_scan", scans ? static_cast<double>(readings) / scans : 0.0}};
  }
  WriteJsonFile(out_dir + "/campaign.json", summary, true);
}

}  // namespace rs
