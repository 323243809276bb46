#include "pipeline/io/ilc20.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "pipeline/core/error.h"

namespace rs {
namespace {

namespace fs = std::filesystem;

long long Millis(const std::vector<std::string>& f, size_t k, const char* field,
                 const std::string& path, int line_no) {
  long long v;
  if (!ParseInt(f[k], &v) || v < 0) {
    throw InputError(path, line_no,
                     std::string("field '") + field + "': '" + f[k] + "' is not a Unix time in ms");
  }
  return v;
}

double Number(const std::vector<std::string>& f, size_t k, const char* field,
              const std::string& path, int line_no) {
  double v;
  if (!ParseDouble(f[k], &v)) {
    throw InputError(path, line_no,
                     f[1] + " field '" + field + "': '" + f[k] + "' is not a number");
  }
  return v;
}

void NeedFields(const std::vector<std::string>& f, size_t lo, size_t hi, const std::string& path,
                int line_no) {
  if (f.size() < lo || f.size() > hi) {
    throw InputError(path, line_no,
                     f[1] + ": expected " + std::to_string(lo) +
                         (hi > lo ? "-" + std::to_string(hi) : std::string()) +
                         " tab-separated fields, found " + std::to_string(f.size()));
  }
}

bool ValidBssid(std::string* bssid) {
  if (bssid->size() != 17) return false;
  for (size_t i = 0; i < 17; ++i) {
    char& c = (*bssid)[i];
    if (i % 3 == 2) {
      if (c != ':') return false;
    } else {
      if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
      c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
  }
  return true;
}

// "#\tkey:value" header lines.
bool HeaderValue(const std::string& line, const std::string& key, long long* value) {
  const std::vector<std::string> f = SplitFields(line, '\t');
  for (const std::string& field : f) {
    if (field.rfind(key + ":", 0) == 0) return ParseInt(field.substr(key.size() + 1), value);
  }
  return false;
}

template <class T>
void SortByTime(std::vector<T>* v) {
  std::stable_sort(v->begin(), v->end(), [](const T& a, const T& b) { return a.t_s < b.t_s; });
}

}  // namespace

void Ilc20Options::Visit(FieldVisitor& v) {
  v.Field("wifi_max_age_s", &wifi_max_age_s, "drop WiFi entries last seen longer before (s)");
}

void Ilc20Options::Check() const {
  Require(wifi_max_age_s >= 0.0, "wifi_max_age_s", "must be >= 0");
}

long long Ilc20StartTime(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open file");
  std::string line;
  for (int line_no = 1; std::getline(in, line) && line_no <= 64; ++line_no) {
    long long v;
    if (!line.empty() && line[0] == '#' && HeaderValue(line, "startTime", &v)) return v;
  }
  throw InputError(path, 0, "no '#\\tstartTime:<ms>' header in the first 64 lines");
}

namespace {

// A data line: its tab-separated fields, file and line number; its time in seconds after
// the campaign origin.
struct TraceLine {
  const std::vector<std::string>& f;
  const std::string& path;
  int no;
  double t_s;
};

// TYPE_WIFI t ssid bssid rssi frequency last_seen: the reading into the scan of its time
// (`scans`, by ms; a repeated BSSID keeps the stronger). False when it is stale.
bool ParseWifi(const TraceLine& l, long long t_ms, const Ilc20Options& options,
               std::map<long long, RadioScan>* scans, Ilc20Trace* trace) {
  const std::vector<std::string>& f = l.f;
  NeedFields(f, 7, 7, l.path, l.no);
  std::string bssid = f[3];
  if (!ValidBssid(&bssid)) {
    throw InputError(l.path, l.no, "TYPE_WIFI field 'bssid': '" + f[3] + "' is not a MAC address");
  }
  const double rssi_dbm = Number(f, 4, "rssi", l.path, l.no);
  if (rssi_dbm < -160.0 || rssi_dbm > 0.0) {
    throw InputError(l.path, l.no, "TYPE_WIFI field 'rssi': " + f[4] + " dBm is outside [-160, 0]");
  }
  const double freq_mhz = Number(f, 5, "frequency", l.path, l.no);
  if (freq_mhz <= 0.0) {
    throw InputError(l.path, l.no, "TYPE_WIFI field 'frequency': must be positive");
  }
  const long long seen_ms = Millis(f, 6, "last_seen", l.path, l.no);
  ++trace->counts["TYPE_WIFI"];
  if ((t_ms - seen_ms) * 1e-3 > options.wifi_max_age_s) {
    ++trace->counts["wifi_stale"];
    return false;
  }
  RadioScan& scan = (*scans)[t_ms];
  scan.t_s = l.t_s;
  auto same = std::find_if(scan.readings.begin(), scan.readings.end(),
                           [&](const RssReading& r) { return r.transmitter_id == bssid; });
  if (same != scan.readings.end()) {
    ++trace->counts["wifi_duplicate"];
    same->rss_dbm = std::max(same->rss_dbm, rssi_dbm);
  } else {
    scan.readings.push_back({bssid, rssi_dbm});
  }
  return true;
}

// TYPE_ACCELEROMETER / TYPE_GYROSCOPE t x y z accuracy.
Vec3Sample ParseVec3(const TraceLine& l) {
  NeedFields(l.f, 6, 6, l.path, l.no);
  Vec3Sample s{l.t_s,
               Eigen::Vector3d(Number(l.f, 2, "x", l.path, l.no), Number(l.f, 3, "y", l.path, l.no),
                               Number(l.f, 4, "z", l.path, l.no))};
  Number(l.f, 5, "accuracy", l.path, l.no);
  return s;
}

// TYPE_ROTATION_VECTOR t x y z [w] accuracy: w from the unit norm when absent.
QuatSample ParseRotationVector(const TraceLine& l) {
  const std::vector<std::string>& f = l.f;
  NeedFields(f, 6, 7, l.path, l.no);
  const double x = Number(f, 2, "x", l.path, l.no), y = Number(f, 3, "y", l.path, l.no),
               z = Number(f, 4, "z", l.path, l.no);
  const double n2 = x * x + y * y + z * z;
  if (n2 > 1.0 + 1e-3) {
    throw InputError(l.path, l.no, "TYPE_ROTATION_VECTOR: |(x, y, z)| exceeds 1");
  }
  const double w =
      f.size() == 7 ? Number(f, 5, "w", l.path, l.no) : std::sqrt(std::max(0.0, 1.0 - n2));
  Number(f, f.size() - 1, "accuracy", l.path, l.no);
  Eigen::Quaterniond q(w, x, y, z);
  if (q.norm() < 0.5) throw InputError(l.path, l.no, "TYPE_ROTATION_VECTOR: not a rotation");
  return {l.t_s, q.normalized()};
}

// One data line into `trace` (`scans`: the WiFi scans by time, ms).
void ParseTraceLine(const std::string& line, const std::string& path, int line_no,
                    long long origin_ms, const Ilc20Options& options,
                    std::map<long long, RadioScan>* scans, Ilc20Trace* trace) {
  const std::vector<std::string> f = SplitFields(line, '\t');
  if (f.size() < 2) throw InputError(path, line_no, "expected '<unix_ms>\\tTYPE_...'");
  const long long t_ms = Millis(f, 0, "timestamp", path, line_no);
  const TraceLine l{f, path, line_no, (t_ms - origin_ms) * 1e-3};
  const std::string& type = f[1];
  if (type == "TYPE_WAYPOINT") {
    NeedFields(f, 4, 4, path, line_no);
    trace->waypoints.push_back({l.t_s, Eigen::Vector2d(Number(f, 2, "x", path, line_no),
                                                       Number(f, 3, "y", path, line_no))});
  } else if (type == "TYPE_WIFI") {
    if (!ParseWifi(l, t_ms, options, scans, trace)) return;
  } else if (type == "TYPE_ACCELEROMETER" || type == "TYPE_GYROSCOPE") {
    (type == "TYPE_GYROSCOPE" ? trace->gyroscope : trace->accelerometer).push_back(ParseVec3(l));
  } else if (type == "TYPE_ROTATION_VECTOR") {
    trace->rotation.push_back(ParseRotationVector(l));
  } else if (type.rfind("TYPE_", 0) == 0) {
    ++trace->counts["skipped:" + type];
    return;
  } else {
    throw InputError(path, line_no, "unknown record '" + type + "' (expected TYPE_...)");
  }
  ++trace->counts[type == "TYPE_WIFI" ? "wifi_kept" : type];
}

}  // namespace

Ilc20Trace ReadIlc20Trace(const std::string& path, long long origin_ms,
                          const Ilc20Options& options) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open file");
  Ilc20Trace trace;
  trace.name = fs::path(path).stem().string();
  std::map<long long, RadioScan> scans;  // By scan time (ms).
  std::string line;
  int line_no = 0;
  bool has_start = false;
  while (std::getline(in, line)) {
    ++line_no;
    CheckUtf8(line, path, line_no);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      has_start = has_start || HeaderValue(line, "startTime", &trace.start_ms);
      HeaderValue(line, "endTime", &trace.end_ms);
      continue;
    }
    ParseTraceLine(line, path, line_no, origin_ms, options, &scans, &trace);
  }
  if (!has_start) throw InputError(path, 0, "no '#\\tstartTime:<ms>' header");
  for (auto& [t_ms, scan] : scans) {
    scan.technology = Technology::kWifi;
    scan.device = trace.name;
    trace.wifi.push_back(std::move(scan));
  }
  trace.counts["wifi_scans"] = static_cast<long long>(trace.wifi.size());
  SortByTime(&trace.waypoints);
  SortByTime(&trace.accelerometer);
  SortByTime(&trace.gyroscope);
  SortByTime(&trace.rotation);
  return trace;
}

std::vector<std::string> Ilc20TraceFiles(const std::string& dir) {
  std::string d = dir;
  if (fs::is_directory(fs::path(dir) / "path_data_files")) d = dir + "/path_data_files";
  if (!fs::is_directory(d)) throw InputError(dir, 0, "not a directory of ILC 2.0 traces");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(d)) {
    if (e.is_regular_file() && e.path().extension() == ".txt") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(d, 0, "no *.txt trace files");
  return files;
}

std::vector<Ilc20Trace> ReadIlc20Floor(const std::string& dir, const Ilc20Options& options) {
  const std::vector<std::string> files = Ilc20TraceFiles(dir);
  std::vector<std::pair<long long, std::string>> by_start;
  for (const std::string& f : files) by_start.emplace_back(Ilc20StartTime(f), f);
  std::sort(by_start.begin(), by_start.end());
  const long long origin_ms = by_start.front().first / 1000 * 1000;
  std::vector<Ilc20Trace> traces;
  for (const auto& [start_ms, file] : by_start) {
    traces.push_back(ReadIlc20Trace(file, origin_ms, options));
  }
  return traces;
}

bool WaypointPositionAt(const std::vector<Waypoint>& waypoints, double t_s, Eigen::Vector2d* p) {
  if (waypoints.empty() || t_s < waypoints.front().t_s || t_s > waypoints.back().t_s) return false;
  auto it = std::lower_bound(waypoints.begin(), waypoints.end(), t_s,
                             [](const Waypoint& w, double t) { return w.t_s < t; });
  if (it == waypoints.begin()) {
    *p = it->p_in_world;
    return true;
  }
  const Waypoint& b = *it;
  const Waypoint& a = *(it - 1);
  const double span = b.t_s - a.t_s;
  const double alpha = span > 0.0 ? (t_s - a.t_s) / span : 1.0;
  *p = a.p_in_world + alpha * (b.p_in_world - a.p_in_world);
  return true;
}

}  // namespace rs
