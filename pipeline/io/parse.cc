#include "pipeline/io/parse.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "pipeline/core/error.h"
#include "pipeline/core/se2.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {

namespace {

namespace fs = std::filesystem;

void AddCounts(const std::map<std::string, long long>& from, const std::string& prefix,
               ParseCounts* counts) {
  if (counts == nullptr) return;
  for (const auto& [key, n] : from) (*counts)[prefix + key] += n;
}

std::string CampaignName(const std::string& input) {
  std::string name = fs::path(input).filename().string();
  if (name.empty()) name = fs::path(input).parent_path().filename().string();
  for (const char* ext : {".gz", ".log", ".clf", ".bag", ".db3", ".mcap"}) {
    const std::string e = ext;
    if (name.size() > e.size() && name.substr(name.size() - e.size()) == e) {
      name.resize(name.size() - e.size());
    }
  }
  return name;
}

double EarliestTime(const Campaign& c) {
  double t = c.odometry.front().t_s;
  if (!c.ground_truth.empty()) t = std::min(t, c.ground_truth.front().t_s);
  if (!c.radio.empty()) t = std::min(t, c.radio.front().t_s);
  if (!c.scans.empty()) t = std::min(t, c.scans.front().t_s);
  return t;
}

double LatestTime(const Campaign& c) {
  double t = c.odometry.back().t_s;
  if (!c.ground_truth.empty()) t = std::max(t, c.ground_truth.back().t_s);
  for (const RadioScan& s : c.radio) t = std::max(t, s.t_s);  // By time, but stable-sorted.
  if (!c.scans.empty()) t = std::max(t, c.scans.back().t_s);
  return t;
}

void ShiftTimes(double dt_s, Campaign* c) {
  if (dt_s == 0.0) return;
  for (StampedPose& p : c->odometry) p.t_s += dt_s;
  for (StampedPose& p : c->ground_truth) p.t_s += dt_s;
  for (RadioScan& s : c->radio) s.t_s += dt_s;
  for (LaserScan& s : c->scans) s.t_s += dt_s;
  for (double& t : c->odometry_segment_starts_s) t += dt_s;
}

// A name not yet in `taken` ("name", else "name-2", "name-3", ...).
std::string UniqueName(const std::string& name, const std::vector<std::string>& taken) {
  std::string out = name;
  for (int k = 2; std::find(taken.begin(), taken.end(), out) != taken.end(); ++k) {
    out = name + "-" + std::to_string(k);
  }
  return out;
}

// Drops the radio and LiDAR scans of `c` that no odometry pose of their session brackets
// (before its first pose, after its last, between two of its sessions): merged, they would be
// interpolated across the gap to the neighbouring campaign. Reported in `counts`.
void DropRecordsOutsideSessions(Campaign* c, ParseCounts* counts) {
  const auto outside = [&](double t_s) {
    return t_s < c->odometry.front().t_s - 1e-6 || t_s > c->odometry.back().t_s + 1e-6 ||
           BetweenSessions(c->odometry, c->odometry_segment_starts_s, t_s);
  };
  const size_t radio = c->radio.size(), scans = c->scans.size();
  c->radio.erase(std::remove_if(c->radio.begin(), c->radio.end(),
                                [&](const RadioScan& s) { return outside(s.t_s); }),
                 c->radio.end());
  c->scans.erase(std::remove_if(c->scans.begin(), c->scans.end(),
                                [&](const LaserScan& s) { return outside(s.t_s); }),
                 c->scans.end());
  const long long dropped_radio = static_cast<long long>(radio - c->radio.size());
  const long long dropped_scans = static_cast<long long>(scans - c->scans.size());
  if (counts == nullptr || dropped_radio + dropped_scans == 0) return;
  (*counts)["merge.radio_scans_outside_sessions"] += dropped_radio;
  (*counts)["merge.lidar_scans_outside_sessions"] += dropped_scans;
  (*counts)[std::string(kWarningPrefix) + c->name + ": " + std::to_string(dropped_radio) +
            " radio and " + std::to_string(dropped_scans) +
            " LiDAR scans outside its sessions' odometry time spans dropped (no pose to "
            "interpolate them at)"] = 1;
}

}  // namespace

Campaign MergeCampaigns(std::vector<Campaign> campaigns, const std::vector<std::string>& names,
                        double gap_s, ParseCounts* counts) {
  if (campaigns.empty()) throw std::invalid_argument("MergeCampaigns: no campaign");
  if (!names.empty() && names.size() != campaigns.size()) {
    throw std::invalid_argument("MergeCampaigns: one name per campaign");
  }
  for (size_t k = 0; k < names.size(); ++k) campaigns[k].name = names[k];
  if (campaigns.size() == 1) return std::move(campaigns[0]);
  std::vector<size_t> order(campaigns.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return EarliestTime(campaigns[a]) < EarliestTime(campaigns[b]);
  });
  Campaign out;
  double end_s = 0.0;
  bool have_scans = false;
  for (size_t idx : order) {
    Campaign& c = campaigns[idx];
    DropRecordsOutsideSessions(&c, counts);
    out.name += (out.name.empty() ? "" : "+") + c.name;
    double offset_s = 0.0;
    const double start_s = EarliestTime(c);
    if (!out.odometry.empty() && !(start_s > end_s)) offset_s = end_s + gap_s - start_s;
    ShiftTimes(offset_s, &c);
    if (!out.odometry.empty()) out.odometry_segment_starts_s.push_back(c.odometry.front().t_s);
    out.odometry_segment_starts_s.insert(out.odometry_segment_starts_s.end(),
                                         c.odometry_segment_starts_s.begin(),
                                         c.odometry_segment_starts_s.end());
    for (size_t k = 0; k < NumSessions(c); ++k) {
      std::string name = c.name;
      if (NumSessions(c) > 1) {
        name +=
            "/" + (k < c.session_names.size() ? c.session_names[k] : "session" + std::to_string(k));
      }
      out.session_names.push_back(UniqueName(name, out.session_names));
      const double own_s = k < c.session_time_offsets_s.size() ? c.session_time_offsets_s[k] : 0.0;
      out.session_time_offsets_s.push_back(own_s + offset_s);
    }
    if (!c.scans.empty()) {
      const Se2 a = out.robot_from_lidar, b = c.robot_from_lidar;
      if (have_scans && (std::abs(a.x() - b.x()) > 1e-6 || std::abs(a.y() - b.y()) > 1e-6 ||
                         std::abs(a.theta() - b.theta()) > 1e-6)) {
        throw InputError(c.name, 0,
                         "lidar.robot_from_sensor differs from the campaigns before it: "
                         "merged campaigns need one LiDAR mount");
      }
      out.robot_from_lidar = b;
      have_scans = true;
    }
    if (out.walls.empty()) out.walls = c.walls;
    out.odometry.insert(out.odometry.end(), c.odometry.begin(), c.odometry.end());
    out.ground_truth.insert(out.ground_truth.end(), c.ground_truth.begin(), c.ground_truth.end());
    out.radio.insert(out.radio.end(), c.radio.begin(), c.radio.end());
    out.scans.insert(out.scans.end(), c.scans.begin(), c.scans.end());
    end_s = LatestTime(c);
  }
  return out;
}

void RosbagOptions::Visit(FieldVisitor& v) {
  v.Field("odometry_topic", &odometry_topic, "nav_msgs/Odometry topic of the odometry");
  v.Field("odometry_source", &odometry_source, "odometry from: auto | topic | tf");
  v.Field("scan_topic", &scan_topic, "LaserScan or MultiEchoLaserScan topic; '' none");
  v.Field("ground_truth_topic", &ground_truth_topic, "nav_msgs/Odometry ground truth; '' none");
  v.Field("base_frame", &base_frame, "required odometry child_frame_id; '' any (tf: base_link)");
  v.Field("odom_frame", &odom_frame, "parent frame of the tf odometry transforms");
  v.Field("tf_topic", &tf_topic, "tf2_msgs/TFMessage topic of moving transforms");
  v.Field("tf_static_topic", &tf_static_topic, "tf2_msgs/TFMessage topic of static transforms");
  v.Field("laser_mount", &laser_mount, "laser mount from: auto | tf_static | config");
  v.Field("robot_from_laser", &robot_from_laser, "laser mounting pose [x_m, y_m, theta_rad]");
  v.Field("multi_echo", &multi_echo, "MultiEchoLaserScan echo: first | last | strongest");
  v.Field("time_source", &time_source, "message time: header | bag");
}

void RosbagOptions::Check() const {
  Require(!odometry_topic.empty() || odometry_source == "tf", "odometry_topic",
          "must not be empty unless odometry_source is tf");
  Require(odometry_source == "auto" || odometry_source == "topic" || odometry_source == "tf",
          "odometry_source", "must be auto, topic or tf");
  Require(!odom_frame.empty(), "odom_frame", "must not be empty");
  Require(laser_mount == "auto" || laser_mount == "tf_static" || laser_mount == "config",
          "laser_mount", "must be auto, tf_static or config");
  Require(robot_from_laser.size() == 3, "robot_from_laser", "must be [x_m, y_m, theta_rad]");
  Require(multi_echo == "first" || multi_echo == "last" || multi_echo == "strongest", "multi_echo",
          "must be first, last or strongest");
  Require(time_source == "header" || time_source == "bag", "time_source",
          "must be 'header' or 'bag'");
}

void ParseOptions::Visit(FieldVisitor& v, const std::function<void(FieldVisitor&)>& ilc20_more) {
  v.Field("format", &format, "input format: native | carmen | ilc20 | rosbag");
  v.Field("min_rss_dbm", &min_rss_dbm, "drop WiFi readings weaker than this (dBm)");
  v.Field("min_rsrp_dbm", &min_rsrp_dbm, "drop LTE readings (RSRP) weaker than this (dBm)");
  v.Field("lidar_stride", &lidar_stride, "keep every n-th LiDAR scan");
  VisitGroup(v, "carmen", "CARMEN logs (format carmen)", &carmen);
  v.BeginGroup("ilc20", "ILC 2.0 smartphone traces (format ilc20)");
  ilc20.Visit(v);
  if (ilc20_more) ilc20_more(v);
  v.EndGroup();
  VisitGroup(v, "rosbag", "ROS 1 and ROS 2 bags (format rosbag)", &rosbag);
  VisitGroup(v, "radio_csv", "radio CSV logs merged into non-native formats", &radio_csv);
}

void ParseOptions::Check() const {
  Require(format == "native" || format == "carmen" || format == "ilc20" || format == "rosbag",
          "format", "must be native, carmen, ilc20 or rosbag");
  Require(min_rss_dbm <= 0.0 && min_rss_dbm >= -160.0, "min_rss_dbm", "must be in [-160, 0]");
  Require(min_rsrp_dbm <= 0.0 && min_rsrp_dbm >= -160.0, "min_rsrp_dbm", "must be in [-160, 0]");
  Require(lidar_stride >= 1, "lidar_stride", "must be >= 1");
  Require(format != "native" || (radio_csv.wifi_files.empty() && radio_csv.lte_files.empty()),
          "radio_csv", "native campaigns carry their own wifi.csv/lte.csv");
  CheckGroup("carmen", carmen);
  CheckGroup("ilc20", ilc20);
  CheckGroup("rosbag", rosbag);
  CheckGroup("radio_csv", radio_csv);
}

std::string InputDirectory(const std::string& input) {
  if (fs::is_directory(input)) return input;
  const std::string parent = fs::path(input).parent_path().string();
  return parent.empty() ? "." : parent;
}

Campaign LoadCampaign(const std::string& input, const ParseOptions& options, ParseCounts* counts) {
  Campaign c;
  if (options.format == "native") {
    c = ReadNativeCampaign(input);
  } else if (options.format == "carmen") {
    const CarmenLog log = ReadCarmenLog(input, options.carmen);
    AddCounts(log.counts, "carmen.", counts);
    if (counts != nullptr) {
      if (log.clock == "sequence") (*counts)["carmen.clock_sequence"] = 1;
      for (const std::string& w : log.warnings) (*counts)[kWarningPrefix + w] = 1;
    }
    c = CarmenCampaign(log, CampaignName(input), options.carmen);
  } else {
    throw std::invalid_argument("LoadCampaign: format '" + options.format +
                                "' is read by a higher layer");
  }
  FinishCampaign(input, options, &c, counts);
  return c;
}

void CanonicalizeScanGeometry(LaserScan* scan) {
  auto as_float = [](double v) { return static_cast<double>(static_cast<float>(v)); };
  scan->angle_min_rad = as_float(scan->angle_min_rad);
  scan->angle_increment_rad = as_float(scan->angle_increment_rad);
  scan->range_min_m = as_float(scan->range_min_m);
  scan->range_max_m = as_float(scan->range_max_m);
}

double CanonicalTime(double t_s) { return static_cast<double>(std::llround(t_s * 1e6)) / 1e6; }

void CanonicalizeTimes(Campaign* c) {
  for (StampedPose& p : c->odometry) p.t_s = CanonicalTime(p.t_s);
  for (StampedPose& p : c->ground_truth) p.t_s = CanonicalTime(p.t_s);
  for (LaserScan& s : c->scans) s.t_s = CanonicalTime(s.t_s);
  for (RadioScan& s : c->radio) s.t_s = CanonicalTime(s.t_s);
  for (double& t : c->odometry_segment_starts_s) t = CanonicalTime(t);
}

// Throws when two consecutive times of one stream became equal at microsecond resolution.
template <typename T>
void RequireIncreasing(const std::string& input, const char* stream, const std::vector<T>& v) {
  for (size_t i = 1; i < v.size(); ++i) {
    if (v[i].t_s <= v[i - 1].t_s) {
      throw InputError(input, 0,
                       std::string(stream) + " " + std::to_string(i) +
                           ": time does not increase at microsecond resolution (" +
                           std::to_string(v[i].t_s) + " s after " + std::to_string(v[i - 1].t_s) +
                           " s); samples less than 0.5 us apart cannot be told apart");
    }
  }
}

void FinishCampaign(const std::string& input, const ParseOptions& options, Campaign* c,
                    ParseCounts* counts) {
  if (c->odometry.empty()) {
    throw InputError(
        input, 0,
        "no odometry poses (an empty or binary file, or not a '" + options.format + "' campaign?)");
  }
  if (options.format != "native") {
    std::vector<RadioScan> extra = ReadRadioCsvFiles(InputDirectory(input), options.radio_csv);
    if (counts != nullptr && !extra.empty()) (*counts)["radio_csv.scans"] += extra.size();
    c->radio.insert(c->radio.end(), extra.begin(), extra.end());
    std::stable_sort(c->radio.begin(), c->radio.end(),
                     [](const RadioScan& a, const RadioScan& b) { return a.t_s < b.t_s; });
  }
  for (RadioScan& s : c->radio) {
    const double min_dbm =
        s.technology == Technology::kLte ? options.min_rsrp_dbm : options.min_rss_dbm;
    s.readings.erase(std::remove_if(s.readings.begin(), s.readings.end(),
                                    [&](const RssReading& r) { return r.rss_dbm < min_dbm; }),
                     s.readings.end());
  }
  c->radio.erase(std::remove_if(c->radio.begin(), c->radio.end(),
                                [](const RadioScan& s) { return s.readings.empty(); }),
                 c->radio.end());
  if (options.format != "native") {
    for (LaserScan& s : c->scans) CanonicalizeScanGeometry(&s);
  }
  if (options.format == "carmen" || options.format == "rosbag") {
    CanonicalizeTimes(c);
    RequireIncreasing(input, "odometry pose", c->odometry);
    RequireIncreasing(input, "LiDAR scan", c->scans);
  }
  if (options.lidar_stride > 1) {
    std::vector<LaserScan> kept;
    for (size_t i = 0; i < c->scans.size(); i += options.lidar_stride) kept.push_back(c->scans[i]);
    c->scans = std::move(kept);
  }
}

std::vector<std::string> CampaignInputFiles(const std::string& input, const ParseOptions& options) {
  std::vector<std::string> files;
  if (options.format == "native") return NativeCampaignFiles(input);
  if (options.format == "ilc20") {
    files = Ilc20TraceFiles(input);
  } else if (options.format == "rosbag" &&
             (fs::is_directory(input) || fs::path(input).filename() == "metadata.yaml")) {
    // A rosbag2 directory (or its metadata.yaml): metadata.yaml and its storage files.
    const fs::path dir = fs::path(InputDirectory(input));
    for (const auto& entry : fs::directory_iterator(dir)) {
      const std::string ext = entry.path().extension().string();
      if (entry.path().filename() == "metadata.yaml" || ext == ".db3" || ext == ".mcap") {
        files.push_back(entry.path().string());
      }
    }
    std::sort(files.begin(), files.end());
  } else {
    files.push_back(input);
  }
  for (const std::string& f : RadioCsvFiles(InputDirectory(input), options.radio_csv)) {
    files.push_back(f);
  }
  return files;
}

std::vector<SessionStats> CampaignSessionStats(const Campaign& c) {
  std::vector<SessionStats> out(NumSessions(c));
  std::vector<Trajectory> odometry(out.size()), truth(out.size());
  for (const StampedPose& p : c.odometry) {
    odometry[SessionOf(c.odometry_segment_starts_s, p.t_s)].push_back(p);
  }
  for (const StampedPose& p : c.ground_truth) {
    truth[SessionOf(c.odometry_segment_starts_s, p.t_s)].push_back(p);
  }
  for (size_t k = 0; k < out.size(); ++k) {
    SessionStats& s = out[k];
    s.name = k < c.session_names.size() ? c.session_names[k] : "session" + std::to_string(k);
    s.time_offset_s = k < c.session_time_offsets_s.size() ? c.session_time_offsets_s[k] : 0.0;
    s.num_odometry = static_cast<int>(odometry[k].size());
    if (!odometry[k].empty()) {
      s.t_start_s = odometry[k].front().t_s;
      s.t_end_s = odometry[k].back().t_s;
    }
    s.duration_s = s.t_end_s - s.t_start_s;
    s.odometry_length_m = PathLength(odometry[k]);
    s.ground_truth_length_m = PathLength(truth[k]);
  }
  return out;
}

void WriteIntermediate(const std::string& out_dir, const Campaign& c,
                       const Provenance& provenance) {
  WriteTrajectoryJson(out_dir + "/odometry.json", c.odometry, provenance,
                      c.odometry_segment_starts_s, c.session_names);
  // The same odometry in binary, for the stages that read it (JSON stays for people).
  WriteTrajectoryBinary(out_dir + "/odometry.bin", c.odometry, provenance,
                        c.odometry_segment_starts_s, c.session_names);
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
  // Length and duration summed over sessions: the jumps between them were not travelled.
  const std::vector<SessionStats> sessions = CampaignSessionStats(c);
  double duration_s = 0.0, odometry_length_m = 0.0, ground_truth_length_m = 0.0;
  Json session_list = Json::array();
  for (const SessionStats& s : sessions) {
    duration_s += s.duration_s;
    odometry_length_m += s.odometry_length_m;
    ground_truth_length_m += s.ground_truth_length_m;
    session_list.push_back({{"name", s.name},
                            {"t_start_s", s.t_start_s},
                            {"t_end_s", s.t_end_s},
                            {"time_offset_s", s.time_offset_s},
                            {"num_odometry", s.num_odometry},
                            {"duration_s", s.duration_s},
                            {"odometry_length_m", s.odometry_length_m},
                            {"ground_truth_length_m", s.ground_truth_length_m}});
  }
  summary["duration_s"] = duration_s;
  summary["odometry_length_m"] = odometry_length_m;
  summary["ground_truth_length_m"] = ground_truth_length_m;
  summary["num_odometry"] = c.odometry.size();
  summary["num_odometry_segments"] = c.odometry_segment_starts_s.size() + 1;
  summary["sessions"] = std::move(session_list);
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
