#include "pipeline/io/campaign.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/strict_yaml.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

const char kOdometryHeader[] = "t_s,x_m,y_m,theta_rad";
const char kWifiHeader[] = "t_s,device,bssid,ssid,rssi_dbm,freq_mhz";
const char kLteHeader[] = "t_s,device,earfcn,pci,rsrp_dbm";
const char kWallsHeader[] = "x0_m,y0_m,x1_m,y1_m";

// Reads a CSV with an exact header line; calls `row` with the fields and line number.
template <class RowFn>
void ReadCsv(const std::string& path, const std::string& header, RowFn row) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::string line;
  int line_no = 0;
  const size_t expected = SplitFields(header, ',').size();
  while (std::getline(in, line)) {
    ++line_no;
    CheckUtf8(line, path, line_no);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line != header) throw InputError(path, 1, "expected header '" + header + "'");
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = SplitFields(line, ',');
    if (f.size() != expected) {
      throw InputError(path, line_no,
                       "expected " + std::to_string(expected) + " fields (" + header + "), found " +
                           std::to_string(f.size()));
    }
    row(f, line_no);
  }
  if (line_no == 0) throw InputError(path, 0, "empty file (expected header '" + header + "')");
}

double Number(const std::vector<std::string>& f, size_t k, const std::string& header,
              const std::string& path, int line_no) {
  double v;
  if (!ParseDouble(f[k], &v)) {
    throw InputError(path, line_no,
                     "field '" + SplitFields(header, ',')[k] + "': '" + f[k] + "' is not a number");
  }
  return v;
}

Trajectory ReadPoseCsv(const std::string& path) {
  Trajectory out;
  ReadCsv(path, kOdometryHeader, [&](const std::vector<std::string>& f, int line_no) {
    StampedPose p;
    p.t_s = Number(f, 0, kOdometryHeader, path, line_no);
    p.world_from_robot = Se2(Number(f, 1, kOdometryHeader, path, line_no),
                             Number(f, 2, kOdometryHeader, path, line_no),
                             Number(f, 3, kOdometryHeader, path, line_no));
    if (!out.empty() && !(p.t_s > out.back().t_s)) {
      throw InputError(path, line_no, "field 't_s': time does not increase");
    }
    out.push_back(p);
  });
  return out;
}

void WritePoseCsv(const std::string& path, const Trajectory& trajectory) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << kOdometryHeader << "\n" << std::fixed;
    for (const StampedPose& p : trajectory) {
      out << std::setprecision(3) << p.t_s << ',' << std::setprecision(5) << p.world_from_robot.x()
          << ',' << p.world_from_robot.y() << ',' << std::setprecision(6)
          << p.world_from_robot.theta() << '\n';
    }
  });
}

// campaign.yaml "sessions": [{name, start_s}, ...], the first without start_s (it starts with
// the campaign). Times are rounded as odometry.csv writes them.
void WriteSessions(const Campaign& c, YAML::Emitter* meta) {
  if (c.odometry_segment_starts_s.empty() && c.session_names.empty()) return;
  *meta << YAML::Key << "sessions" << YAML::Value << YAML::BeginSeq;
  for (size_t k = 0; k < NumSessions(c); ++k) {
    *meta << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value
          << (k < c.session_names.size() ? c.session_names[k] : "session" + std::to_string(k));
    if (k > 0) {
      *meta << YAML::Key << "start_s" << YAML::Value
            << std::round(c.odometry_segment_starts_s[k - 1] * 1000.0) / 1000.0;
    }
    *meta << YAML::EndMap;
  }
  *meta << YAML::EndSeq;
}

struct SessionDecl {
  std::string name;
  double start_s = 0.0;
  int line = 0;
};

std::vector<SessionDecl> ReadSessions(const YAML::Node& node, const std::string& path) {
  std::vector<SessionDecl> out;
  if (!node.IsDefined()) return out;
  RequireSequence(node, path, "sessions");
  for (size_t k = 0; k < node.size(); ++k) {
    const std::string key = "sessions[" + std::to_string(k) + "]";
    StrictMap m(node[k], path, key);
    SessionDecl d;
    d.line = m.line();
    d.name = m.String("name", "");
    if (d.name.empty()) m.Fail("name", "missing or empty");
    for (const SessionDecl& o : out) {
      if (o.name == d.name) m.Fail("name", "'" + d.name + "' given twice");
    }
    if (k == 0 && m.Has("start_s")) m.Fail("start_s", "the first session starts with the campaign");
    if (k > 0) {
      if (!m.Has("start_s")) m.Fail("start_s", "missing (every session after the first has one)");
      d.start_s = m.Number("start_s", 0.0);
    }
    m.Finish();
    out.push_back(d);
  }
  return out;
}

// Sessions declared in campaign.yaml onto the odometry: each start_s must be the time of an
// odometry pose after the first (within the 1 ms of odometry.csv), increasing.
void ApplySessions(const std::vector<SessionDecl>& decls, const std::string& path, Campaign* c) {
  for (size_t k = 0; k < decls.size(); ++k) {
    c->session_names.push_back(decls[k].name);
    if (k == 0) continue;
    const std::string where = "sessions[" + std::to_string(k) + "].start_s";
    const auto it =
        std::lower_bound(c->odometry.begin(), c->odometry.end(), decls[k].start_s - 5e-4,
                         [](const StampedPose& p, double v) { return p.t_s < v; });
    if (it == c->odometry.end() || it == c->odometry.begin() ||
        std::abs(it->t_s - decls[k].start_s) > 5e-4) {
      throw InputError(path, decls[k].line,
                       where + ": not the time of an odometry pose after the first");
    }
    if (!c->odometry_segment_starts_s.empty() && !(it->t_s > c->odometry_segment_starts_s.back())) {
      throw InputError(path, decls[k].line, where + ": not increasing");
    }
    c->odometry_segment_starts_s.push_back(it->t_s);
  }
}

// Groups consecutive rows with the same (time, device) into one scan.
void AppendReading(std::vector<RadioScan>* scans, double t_s, Technology tech,
                   const std::string& device, RssReading reading) {
  if (scans->empty() || scans->back().t_s != t_s || scans->back().device != device ||
      scans->back().technology != tech) {
    RadioScan s;
    s.t_s = t_s;
    s.technology = tech;
    s.device = device;
    scans->push_back(std::move(s));
  }
  scans->back().readings.push_back(std::move(reading));
}

void CheckRss(double rss_dbm, const std::string& field, const std::string& path, int line_no) {
  if (rss_dbm < -160.0 || rss_dbm > 0.0) {
    throw InputError(
        path, line_no,
        "field '" + field + "': " + std::to_string(rss_dbm) + " dBm is outside [-160, 0]");
  }
}

}  // namespace

std::vector<Segment> ReadWallsCsv(const std::string& path) {
  std::vector<Segment> walls;
  ReadCsv(path, kWallsHeader, [&](const std::vector<std::string>& f, int line_no) {
    double v[4];
    for (int k = 0; k < 4; ++k) v[k] = Number(f, k, kWallsHeader, path, line_no);
    walls.push_back({Eigen::Vector2d(v[0], v[1]), Eigen::Vector2d(v[2], v[3])});
  });
  return walls;
}

void WriteWallsCsv(const std::string& path, const std::vector<Segment>& walls) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << kWallsHeader << "\n" << std::setprecision(10);
    for (const Segment& w : walls) {
      out << w.a.x() << ',' << w.a.y() << ',' << w.b.x() << ',' << w.b.y() << '\n';
    }
  });
}

std::string LteCellId(int earfcn, int pci) {
  return "lte:" + std::to_string(earfcn) + ":" + std::to_string(pci);
}

void WriteNativeCampaign(const std::string& dir, const Campaign& c) {
  fs::create_directories(dir);
  YAML::Emitter meta;
  meta << YAML::BeginMap << YAML::Key << "format" << YAML::Value << "radioslam.campaign"
       << YAML::Key << "format_version" << YAML::Value << 1 << YAML::Key << "name" << YAML::Value
       << c.name << YAML::Key << "lidar" << YAML::Value << YAML::BeginMap << YAML::Key
       << "robot_from_sensor" << YAML::Value << YAML::Flow << YAML::BeginSeq
       << c.robot_from_lidar.x() << c.robot_from_lidar.y() << c.robot_from_lidar.theta()
       << YAML::EndSeq << YAML::EndMap;
  WriteSessions(c, &meta);
  meta << YAML::EndMap;
  WriteTextAtomically(dir + "/campaign.yaml", std::string(meta.c_str()) + "\n");
  WritePoseCsv(dir + "/odometry.csv", c.odometry);
  if (!c.ground_truth.empty()) WritePoseCsv(dir + "/ground_truth.csv", c.ground_truth);
  if (!c.walls.empty()) WriteWallsCsv(dir + "/walls.csv", c.walls);

  WriteFileAtomically(dir + "/wifi.csv", [&](std::ostream& out) {
    out << kWifiHeader << "\n" << std::fixed;
    for (const RadioScan& s : c.radio) {
      if (s.technology != Technology::kWifi) continue;
      for (const RssReading& r : s.readings) {
        out << std::setprecision(3) << s.t_s << ',' << s.device << ',' << r.transmitter_id
            << ",radioslam-sim," << std::setprecision(1) << r.rss_dbm << ",2437\n";
      }
    }
  });
  WriteFileAtomically(dir + "/lte.csv", [&](std::ostream& out) {
    out << kLteHeader << "\n" << std::fixed;
    for (const RadioScan& s : c.radio) {
      if (s.technology != Technology::kLte) continue;
      for (const RssReading& r : s.readings) {
        // Transmitter IDs are "lte:<earfcn>:<pci>".
        const std::vector<std::string> id = SplitFields(r.transmitter_id, ':');
        if (id.size() != 3) throw std::runtime_error("bad LTE id " + r.transmitter_id);
        out << std::setprecision(3) << s.t_s << ',' << s.device << ',' << id[1] << ',' << id[2]
            << ',' << std::setprecision(1) << r.rss_dbm << '\n';
      }
    }
  });
  WriteFileAtomically(dir + "/lidar.txt", [&](std::ostream& out) {
    out << "# t_s angle_min_rad angle_increment_rad range_min_m range_max_m n r_0 .. r_n-1"
           " (0 = no return)\n";
    for (const LaserScan& s : c.scans) {
      out << std::fixed << std::setprecision(3) << s.t_s << ' ' << std::setprecision(7)
          << s.angle_min_rad << ' ' << s.angle_increment_rad << ' ' << std::setprecision(3)
          << s.range_min_m << ' ' << s.range_max_m << ' ' << s.ranges_m.size();
      for (float r : s.ranges_m) {
        if (std::isfinite(r) && r >= s.range_min_m && r <= s.range_max_m) {
          out << ' ' << r;
        } else {
          out << " 0";
        }
      }
      out << '\n';
    }
  });
}

namespace {

// campaign.yaml: format, name, the LiDAR mount into `c`; returns the declared sessions.
std::vector<SessionDecl> ReadCampaignMeta(const std::string& meta_path, Campaign* c) {
  StrictMap meta(LoadStrictYamlFile(meta_path), meta_path, "");
  if (meta.String("format", "") != "radioslam.campaign") {
    meta.Fail("format", "expected 'radioslam.campaign'");
  }
  if (meta.Int("format_version", 0) != 1)
    meta.Fail("format_version", "only version 1 is supported");
  c->name = meta.String("name", "");
  StrictMap lidar = meta.Map("lidar");
  if (lidar.Has("robot_from_sensor")) {
    const std::vector<double> m =
        ToNumbers(lidar.Child("robot_from_sensor"), meta_path, "lidar.robot_from_sensor", 3);
    c->robot_from_lidar = Se2(m[0], m[1], m[2]);
  }
  lidar.Finish();
  const std::vector<SessionDecl> sessions = ReadSessions(meta.Child("sessions"), meta_path);
  meta.Finish();
  return sessions;
}

// wifi.csv (kWifiHeader; BSSIDs lower-cased).
void ReadWifiCsv(const std::string& path, std::vector<RadioScan>* radio) {
  ReadCsv(path, kWifiHeader, [&](const std::vector<std::string>& f, int line_no) {
    const double t = Number(f, 0, kWifiHeader, path, line_no);
    if (f[1].empty()) throw InputError(path, line_no, "field 'device': empty");
    if (f[2].empty()) throw InputError(path, line_no, "field 'bssid': empty");
    const double rss = Number(f, 4, kWifiHeader, path, line_no);
    CheckRss(rss, "rssi_dbm", path, line_no);
    Number(f, 5, kWifiHeader, path, line_no);
    std::string bssid = f[2];
    std::transform(bssid.begin(), bssid.end(), bssid.begin(), ::tolower);
    AppendReading(radio, t, Technology::kWifi, f[1], {bssid, rss});
  });
}

// lte.csv (kLteHeader; cells named by LteCellId).
void ReadLteCsv(const std::string& path, std::vector<RadioScan>* radio) {
  ReadCsv(path, kLteHeader, [&](const std::vector<std::string>& f, int line_no) {
    const double t = Number(f, 0, kLteHeader, path, line_no);
    if (f[1].empty()) throw InputError(path, line_no, "field 'device': empty");
    long long earfcn, pci;
    if (!ParseInt(f[2], &earfcn) || earfcn < 0) {
      throw InputError(path, line_no, "field 'earfcn': '" + f[2] + "' is not a channel number");
    }
    if (!ParseInt(f[3], &pci) || pci < 0 || pci > 503) {
      throw InputError(path, line_no, "field 'pci': '" + f[3] + "' is not in 0..503");
    }
    const double rss = Number(f, 4, kLteHeader, path, line_no);
    CheckRss(rss, "rsrp_dbm", path, line_no);
    AppendReading(radio, t, Technology::kLte, f[1],
                  {LteCellId(static_cast<int>(earfcn), static_cast<int>(pci)), rss});
  });
}

// One lidar.txt line: t_s angle_min_rad angle_increment_rad range_min_m range_max_m n r_1..r_n.
LaserScan ParseLidarLine(const std::vector<std::string>& f, const std::string& path, int line_no,
                         const Se2& robot_from_lidar) {
  if (f.size() < 6) throw InputError(path, line_no, "expected at least 6 fields");
  double v[5];
  const char* names[5] = {"t_s", "angle_min_rad", "angle_increment_rad", "range_min_m",
                          "range_max_m"};
  for (int k = 0; k < 5; ++k) {
    if (!ParseDouble(f[k], &v[k])) {
      throw InputError(path, line_no, std::string("field '") + names[k] + "': not a number");
    }
  }
  long long n;
  if (!ParseInt(f[5], &n) || n < 1 || n > 65535) {
    throw InputError(path, line_no, "field 'n': '" + f[5] + "' is not a beam count");
  }
  if (f.size() != static_cast<size_t>(6 + n)) {
    throw InputError(
        path, line_no,
        "expected " + std::to_string(n) + " ranges, found " + std::to_string(f.size() - 6));
  }
  if (!(v[4] > v[3]) || v[3] < 0.0) {
    throw InputError(path, line_no, "range limits: need 0 <= range_min_m < range_max_m");
  }
  LaserScan s;
  s.t_s = v[0];
  s.angle_min_rad = v[1];
  s.angle_increment_rad = v[2];
  s.range_min_m = v[3];
  s.range_max_m = v[4];
  s.robot_from_sensor = robot_from_lidar;
  s.ranges_m.resize(n);
  for (long long k = 0; k < n; ++k) {
    double r;
    if (!ParseDouble(f[6 + k], &r) || r < 0.0) {
      throw InputError(
          path, line_no,
          "range " + std::to_string(k) + ": '" + f[6 + k] + "' is not a non-negative number");
    }
    s.ranges_m[k] = static_cast<float>(r);
  }
  return s;
}

// lidar.txt: one scan per line, times increasing.
void ReadLidarTxt(const std::string& path, const Se2& robot_from_lidar,
                  std::vector<LaserScan>* scans) {
  std::ifstream in(path);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    CheckUtf8(line, path, line_no);
    if (line.empty() || line[0] == '#') continue;
    LaserScan s = ParseLidarLine(SplitWhitespace(line), path, line_no, robot_from_lidar);
    if (!scans->empty() && !(s.t_s > scans->back().t_s)) {
      throw InputError(path, line_no, "field 't_s': time does not increase");
    }
    scans->push_back(std::move(s));
  }
}

}  // namespace

Campaign ReadNativeCampaign(const std::string& dir) {
  Campaign c;
  const std::string meta_path = dir + "/campaign.yaml";
  if (!fs::exists(meta_path)) throw InputError(meta_path, 0, "missing (not a campaign directory)");
  const std::vector<SessionDecl> sessions = ReadCampaignMeta(meta_path, &c);
  c.odometry = ReadPoseCsv(dir + "/odometry.csv");
  if (c.odometry.empty()) throw InputError(dir + "/odometry.csv", 0, "no poses (only a header?)");
  ApplySessions(sessions, meta_path, &c);
  if (fs::exists(dir + "/ground_truth.csv"))
    c.ground_truth = ReadPoseCsv(dir + "/ground_truth.csv");
  if (fs::exists(dir + "/walls.csv")) c.walls = ReadWallsCsv(dir + "/walls.csv");
  if (fs::exists(dir + "/wifi.csv")) ReadWifiCsv(dir + "/wifi.csv", &c.radio);
  if (fs::exists(dir + "/lte.csv")) ReadLteCsv(dir + "/lte.csv", &c.radio);
  std::stable_sort(c.radio.begin(), c.radio.end(),
                   [](const RadioScan& a, const RadioScan& b) { return a.t_s < b.t_s; });
  if (fs::exists(dir + "/lidar.txt"))
    ReadLidarTxt(dir + "/lidar.txt", c.robot_from_lidar, &c.scans);
  return c;
}

std::vector<std::string> NativeCampaignFiles(const std::string& dir) {
  std::vector<std::string> out;
  for (const char* name : {"campaign.yaml", "odometry.csv", "wifi.csv", "lte.csv", "lidar.txt",
                           "ground_truth.csv", "walls.csv"}) {
    if (fs::exists(dir + "/" + name)) out.push_back(dir + "/" + name);
  }
  return out;
}

}  // namespace rs
