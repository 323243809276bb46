#include "pipeline/io/carmen.h"

#include <zlib.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>

#include "pipeline/core/error.h"

namespace rs {
namespace {

constexpr double kDegToRad = kPi / 180.0;

// Reads lines from a plain or gzip-compressed file (zlib reads plain files transparently).
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path), file_(gzopen(path.c_str(), "rb")) {
    if (file_ == nullptr) throw InputError(path, 0, "cannot open file");
    gzbuffer(file_, 1 << 16);
  }
  ~LineReader() { gzclose(file_); }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  bool Next(std::string* line) {
    line->clear();
    char buf[8192];
    while (gzgets(file_, buf, sizeof(buf)) != nullptr) {
      line->append(buf);
      if (!line->empty() && line->back() == '\n') break;
    }
    int err = 0;
    gzerror(file_, &err);
    if (err != Z_OK && err != Z_STREAM_END) {
      throw InputError(path_, line_no_ + 1,
                       "cannot decompress: " + std::string(gzerror(file_, &err)));
    }
    if (line->empty()) return false;
    ++line_no_;
    while (!line->empty() && (line->back() == '\n' || line->back() == '\r')) line->pop_back();
    CheckUtf8(*line, path_, line_no_);
    return true;
  }
  int line_no() const { return line_no_; }

 private:
  std::string path_;
  gzFile file_;
  int line_no_ = 0;
};

// Numeric access to the tokens of one message, with file:line errors.
struct Tokens {
  const std::vector<std::string>& t;
  const std::string& path;
  int line_no;

  void Need(size_t n, const char* what) const {
    if (t.size() < n) {
      throw InputError(path, line_no,
                       t[0] + ": expected at least " + std::to_string(n) + " fields (" + what +
                           "), found " + std::to_string(t.size()));
    }
  }
  double Num(size_t k, const char* field) const {
    double v;
    if (k >= t.size() || !ParseDouble(t[k], &v)) {
      throw InputError(
          path, line_no,
          t[0] + " field '" + field + "': '" + (k < t.size() ? t[k] : "") + "' is not a number");
    }
    return v;
  }
  // A time field; a subnormal value (underflow, the garbage of broken loggers) reads as 0 with
  // *garbage set, for the clock check to decide on.
  double Time(size_t k, bool* garbage) const {
    double v;
    *garbage = false;
    if (k < t.size() && !ParseDouble(t[k], &v)) {
      errno = 0;
      char* end = nullptr;
      const double u = std::strtod(t[k].c_str(), &end);
      if (end == t[k].c_str() + t[k].size() && errno == ERANGE && std::abs(u) < 1e-300) {
        *garbage = true;
        return 0.0;
      }
    }
    return Num(k, "ts");
  }
  int Count(size_t k, const char* field, int max) const {
    long long v;
    if (k >= t.size() || !ParseInt(t[k], &v) || v < 0 || v > max) {
      throw InputError(path, line_no,
                       t[0] + " field '" + field + "': '" + (k < t.size() ? t[k] : "") +
                           "' is not a count in [0, " + std::to_string(max) + "]");
    }
    return static_cast<int>(v);
  }
  std::vector<float> Ranges(size_t first, int n) const {
    std::vector<float> r(n);
    for (int i = 0; i < n; ++i) {
      const double v = Num(first + i, "range");
      if (v < 0.0) {
        throw InputError(path, line_no, t[0] + " field 'range': " + t[first + i] + " is negative");
      }
      r[i] = static_cast<float>(v);
    }
    return r;
  }
};

// Appends unless the time does not increase (counted as out of order).
bool AppendPose(Trajectory* trajectory, double t_s, const Se2& pose) {
  if (!trajectory->empty() && !(t_s > trajectory->back().t_s)) return false;
  trajectory->push_back({t_s, pose});
  return true;
}

std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

// One timed message of the log, before its time is chosen.
struct Record {
  bool laser = false;
  std::string type;
  int line = 0;
  double log_t_s = 0.0;       // The log's ts field.
  bool garbage_time = false;  // ts was subnormal (read as 0).
  double t_s = 0.0;           // The time used.
  Se2 odom_from_robot;        // ODOM pose, or the laser message's odometry.
  Se2 world_from_robot;       // Laser messages: the robot pose.
  LaserScan scan;             // Laser messages.
};

// Why the log times of the laser (or ODOM) records are useless, or "" when they are not.
std::string ClockProblem(const std::vector<Record>& records, bool laser,
                         const CarmenOptions& options) {
  size_t n = 0, garbage = 0, zero = 0, not_increasing = 0;
  std::set<double> distinct;
  double previous = 0.0;
  for (const Record& r : records) {
    if (r.laser != laser) continue;
    ++n;
    if (r.garbage_time) {
      ++garbage;
      continue;
    }
    if (r.log_t_s == 0.0) ++zero;
    if (!distinct.empty() && !(r.log_t_s > previous)) ++not_increasing;
    distinct.insert(r.log_t_s);
    previous = r.log_t_s;
  }
  const std::string what = laser ? " laser" : " ODOM";
  const std::string of = " of " + std::to_string(n) + what + " times";
  const double share = options.min_distinct_time_share;
  if (n < 2) return "";
  if (garbage > 0) return std::to_string(garbage) + of + " are subnormal garbage";
  if (zero > share * n) return std::to_string(zero) + of + " are zero";
  if (distinct.size() < share * n)
    return "only " + std::to_string(distinct.size()) + of + " differ";
  if (not_increasing > share * n) return std::to_string(not_increasing) + of + " do not increase";
  return "";
}

// Times by line order (see the header): laser message k at (k + 1) / rate, the m ODOM records
// before it (after the previous one) at k + j / (m + 1) for j = 1..m, over the rate.
void SequenceTimes(double rate_hz, std::vector<Record>* records) {
  size_t gap_begin = 0;
  int lasers = 0;
  for (size_t i = 0; i <= records->size(); ++i) {
    if (i < records->size() && !(*records)[i].laser) continue;
    const size_t m = i - gap_begin;
    for (size_t j = 0; j < m; ++j) {
      (*records)[gap_begin + j].t_s =
          (lasers + static_cast<double>(j + 1) / static_cast<double>(m + 1)) / rate_hz;
    }
    if (i < records->size()) (*records)[i].t_s = ++lasers / rate_hz;
    gap_begin = i + 1;
  }
}

// Sets every record's time per options.timestamps.
void ChooseClock(const std::string& path, const CarmenOptions& options,
                 std::vector<Record>* records, CarmenLog* log) {
  bool sequence = options.timestamps == "sequence";
  if (options.timestamps == "auto") {
    std::string problem = ClockProblem(*records, true, options);
    if (problem.empty()) problem = ClockProblem(*records, false, options);
    if (!problem.empty()) {
      sequence = true;
      log->warnings.push_back(
          path + ": useless clock (" + problem + "): records timed by line order at " +
          FormatNumber(options.sequence_rate_hz) + " Hz (parse.carmen.timestamps: auto)");
    }
  }
  log->clock = sequence ? "sequence" : "log";
  if (sequence) {
    SequenceTimes(options.sequence_rate_hz, records);
    return;
  }
  for (Record& r : *records) {
    if (r.garbage_time) {
      throw InputError(path, r.line,
                       r.type +
                           " field 'ts': subnormal garbage (parse.carmen.timestamps: "
                           "sequence times records by line order)");
    }
    r.t_s = r.log_t_s;
  }
}

// Fails when more than options.max_dropped_share of a message type was dropped.
void CheckDroppedShare(const std::string& path, const CarmenOptions& options,
                       const CarmenLog& log) {
  for (const char* type : {"ODOM", "FLASER", "ROBOTLASER1"}) {
    const auto kept = log.counts.find(type);
    const auto dropped = log.counts.find(std::string("out_of_order:") + type);
    if (dropped == log.counts.end()) continue;
    const long long total = dropped->second + (kept == log.counts.end() ? 0 : kept->second);
    if (dropped->second > options.max_dropped_share * total) {
      throw InputError(path, 0,
                       std::string(type) + ": " + std::to_string(dropped->second) + " of " +
                           std::to_string(total) +
                           " records have a time not after the previous one and would be "
                           "dropped, more than max_dropped_share " +
                           FormatNumber(options.max_dropped_share) + " (clock: " + log.clock +
                           "; parse.carmen.timestamps: sequence times records by line order)");
    }
  }
}

// Turns a "no return" code (the largest return, when it repeats on at least
// no_return_code_share of all beams) into no return.
void FlagNoReturnCode(const CarmenOptions& options, CarmenLog* log) {
  if (options.no_return_code_share <= 0.0) return;
  std::map<float, long long> histogram;
  long long beams = 0;
  for (const LaserScan& s : log->scans) {
    for (float r : s.ranges_m) {
      ++beams;
      if (r >= s.range_min_m && r <= s.range_max_m) ++histogram[r];
    }
  }
  if (histogram.empty()) return;
  const float largest = histogram.rbegin()->first;
  const long long repeats = histogram.rbegin()->second;
  if (repeats < options.no_return_code_share * beams || repeats < 2) return;
  for (LaserScan& s : log->scans) {
    for (float& r : s.ranges_m) {
      if (r == largest) r = 0.0f;  // Below range_min_m: no return.
    }
  }
  log->counts["no_return_code_beams"] += repeats;
  log->warnings.push_back("range " + FormatNumber(largest) + " m repeats on " +
                          std::to_string(repeats) + " of " + std::to_string(beams) +
                          " beams and is the largest return: read as a no-return code");
}

}  // namespace

void CarmenOptions::Visit(FieldVisitor& v) {
  v.Field("flaser_fov_deg", &flaser_fov_deg, "FLASER field of view, centred ahead (deg)");
  v.Field("flaser_beam_spacing", &flaser_beam_spacing,
          "FLASER beam k of n at -fov/2 + k fov/n (exclusive), k fov/(n-1) (inclusive), or "
          "inclusive for odd n (auto)");
  v.Field("timestamps", &timestamps, "record times: log | sequence (line order) | auto");
  v.Field("sequence_rate_hz", &sequence_rate_hz, "laser message rate of sequence times (Hz)");
  v.Field("min_distinct_time_share", &min_distinct_time_share,
          "auto: a clock with fewer distinct (more zero / non-increasing) times is useless");
  v.Field("max_dropped_share", &max_dropped_share,
          "fail when a larger share of a message type has a non-increasing time");
  v.Field("no_return_code_share", &no_return_code_share,
          "the largest range repeating on this share of beams is a no-return code; 0 off");
  v.Field("range_min_m", &range_min_m, "shorter returns are no return (m)");
  v.Field("range_max_m", &range_max_m, "longer returns are no return (m)");
  v.Field("robot_from_laser", &robot_from_laser,
          "laser mounting pose [x_m, y_m, theta_rad]; empty: from the log's PARAM");
  v.Field("odometry", &odometry, "odometry source: odom | laser");
  v.Field("ground_truth", &ground_truth, "ground truth source: laser | odom | none");
}

void CarmenOptions::Check() const {
  Require(flaser_fov_deg > 0.0 && flaser_fov_deg <= 360.0, "flaser_fov_deg", "must be in (0, 360]");
  Require(flaser_beam_spacing == "auto" || flaser_beam_spacing == "inclusive" ||
              flaser_beam_spacing == "exclusive",
          "flaser_beam_spacing", "must be 'auto', 'inclusive' or 'exclusive'");
  Require(timestamps == "log" || timestamps == "sequence" || timestamps == "auto", "timestamps",
          "must be 'log', 'sequence' or 'auto'");
  Require(sequence_rate_hz > 0.0 && sequence_rate_hz <= 1000.0, "sequence_rate_hz",
          "must be in (0, 1000]");
  Require(min_distinct_time_share > 0.0 && min_distinct_time_share <= 1.0,
          "min_distinct_time_share", "must be in (0, 1]");
  Require(max_dropped_share >= 0.0 && max_dropped_share < 1.0, "max_dropped_share",
          "must be in [0, 1)");
  Require(no_return_code_share >= 0.0 && no_return_code_share <= 1.0, "no_return_code_share",
          "must be in [0, 1]");
  Require(range_min_m >= 0.0, "range_min_m", "must be >= 0");
  Require(range_max_m > range_min_m, "range_max_m", "must exceed range_min_m");
  Require(robot_from_laser.empty() || robot_from_laser.size() == 3, "robot_from_laser",
          "must be empty or [x_m, y_m, theta_rad]");
  Require(odometry == "odom" || odometry == "laser", "odometry", "must be 'odom' or 'laser'");
  Require(ground_truth == "laser" || ground_truth == "odom" || ground_truth == "none",
          "ground_truth", "must be 'laser', 'odom' or 'none'");
}

namespace {

// The laser mount as the log reads it: from the options, the first FLASER (the mount then
// stays log.robot_from_laser) or ROBOTLASER1, or a robot_frontlaser_offset PARAM.
struct MountState {
  bool from_options = false;
  bool known = false;
};

// ODOM x y theta tv rv accel ts.
Record ParseOdom(const Tokens& tok) {
  Record r;
  tok.Need(8, "x y theta tv rv accel ts");
  r.laser = false;
  r.odom_from_robot = Se2(tok.Num(1, "x"), tok.Num(2, "y"), tok.Num(3, "theta"));
  for (size_t k = 4; k <= 6; ++k) tok.Num(k, k == 4 ? "tv" : k == 5 ? "rv" : "accel");
  r.log_t_s = tok.Time(7, &r.garbage_time);
  return r;
}

// FLASER n ranges x y theta odom_x odom_y odom_theta ts ...: fills the scan and poses of `r`
// (the laser pose through log->robot_from_laser); returns the index of the ts field.
size_t ParseFlaser(const Tokens& tok, const CarmenOptions& options, const CarmenLog& log,
                   MountState* mount, Record* r) {
  LaserScan& scan = r->scan;
  tok.Need(2, "n");
  const int n = tok.Count(1, "n", 65535);
  tok.Need(2 + n + 7, "n ranges x y theta odom_x odom_y odom_theta ts");
  scan.ranges_m = tok.Ranges(2, n);
  const double fov_rad = options.flaser_fov_deg * kDegToRad;
  const bool inclusive = options.flaser_beam_spacing == "inclusive" ||
                         (options.flaser_beam_spacing == "auto" && n % 2 == 1);
  const int intervals = inclusive ? n - 1 : n;
  scan.angle_min_rad = -0.5 * fov_rad;
  scan.angle_increment_rad = intervals > 0 ? fov_rad / intervals : 0.0;
  scan.range_max_m = options.range_max_m;
  const size_t k = 2 + n;
  const Se2 world_from_laser = Se2(tok.Num(k, "x"), tok.Num(k + 1, "y"), tok.Num(k + 2, "theta"));
  r->world_from_robot = world_from_laser * log.robot_from_laser.Inverse();
  r->odom_from_robot =
      Se2(tok.Num(k + 3, "odom_x"), tok.Num(k + 4, "odom_y"), tok.Num(k + 5, "odom_theta"));
  mount->known = true;
  scan.robot_from_sensor = log.robot_from_laser;
  return k + 6;
}

// ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode n ranges
// m remissions laser_pose robot_pose tv rv safety turn_axis ts ...: fills `r`; the first one
// sets the mount when nothing else did. Returns the index of the ts field.
size_t ParseRobotLaser1(const Tokens& tok, const CarmenOptions& options, CarmenLog* log,
                        MountState* mount, Record* r) {
  LaserScan& scan = r->scan;
  tok.Need(9, "type start_angle fov resolution max_range accuracy remission_mode n");
  scan.angle_min_rad = tok.Num(2, "start_angle");
  const double fov_rad = tok.Num(3, "fov");
  scan.angle_increment_rad = tok.Num(4, "resolution");
  const double max_range_m = tok.Num(5, "max_range");
  const int n = tok.Count(8, "num_readings", 65535);
  tok.Need(9 + n + 1, "num_remissions");
  scan.ranges_m = tok.Ranges(9, n);
  const int m = tok.Count(9 + n, "num_remissions", 65535);
  const size_t k = 10 + n + m;
  tok.Need(k + 12, "laser pose, robot pose, tv rv safety turn_axis ts");
  for (int i = 0; i < m; ++i) tok.Num(10 + n + i, "remission");
  if (!(scan.angle_increment_rad > 0.0) || !(fov_rad > 0.0)) {
    throw InputError(tok.path, tok.line_no,
                     "ROBOTLASER1 fields 'fov'/'resolution': must be positive");
  }
  scan.range_max_m =
      max_range_m > 0.0 ? std::min(max_range_m, options.range_max_m) : options.range_max_m;
  const Se2 world_from_laser =
      Se2(tok.Num(k, "laser_x"), tok.Num(k + 1, "laser_y"), tok.Num(k + 2, "laser_theta"));
  r->world_from_robot =
      Se2(tok.Num(k + 3, "robot_x"), tok.Num(k + 4, "robot_y"), tok.Num(k + 5, "robot_theta"));
  r->odom_from_robot = r->world_from_robot;
  for (size_t i = k + 6; i < k + 11; ++i) tok.Num(i, "tv/rv/safety/turn_axis");
  if (!mount->known) {
    log->robot_from_laser = Between(r->world_from_robot, world_from_laser);
    mount->known = true;
  }
  scan.robot_from_sensor =
      mount->from_options ? log->robot_from_laser : Between(r->world_from_robot, world_from_laser);
  return k + 11;
}

// A FLASER or ROBOTLASER1 message (t[0]).
Record ParseLaser(const Tokens& tok, const CarmenOptions& options, CarmenLog* log,
                  MountState* mount) {
  Record r;
  const size_t ts = tok.t[0] == "FLASER" ? ParseFlaser(tok, options, *log, mount, &r)
                                         : ParseRobotLaser1(tok, options, log, mount, &r);
  r.laser = true;
  r.log_t_s = tok.Time(ts, &r.garbage_time);
  r.scan.range_min_m = options.range_min_m;
  return r;
}

// The records in log order (laser and ODOM messages); PARAM and other messages are counted.
std::vector<Record> ReadRecords(const std::string& path, const CarmenOptions& options,
                                CarmenLog* log) {
  MountState mount;
  mount.from_options = mount.known = options.robot_from_laser.size() == 3;
  if (mount.from_options) {
    log->robot_from_laser =
        Se2(options.robot_from_laser[0], options.robot_from_laser[1], options.robot_from_laser[2]);
  }
  std::vector<Record> records;
  LineReader reader(path);
  std::string line;
  while (reader.Next(&line)) {
    const std::vector<std::string> t = SplitWhitespace(line);
    if (t.empty() || t[0][0] == '#') continue;
    const Tokens tok{t, path, reader.line_no()};
    const std::string& type = t[0];
    if (type == "ODOM" || type == "FLASER" || type == "ROBOTLASER1") {
      Record r = type == "ODOM" ? ParseOdom(tok) : ParseLaser(tok, options, log, &mount);
      r.type = type;
      r.line = reader.line_no();
      records.push_back(std::move(r));
    } else if (type == "PARAM") {
      ++log->counts["PARAM"];
      if (t.size() >= 3 && t[1] == "robot_frontlaser_offset" && !mount.known) {
        log->robot_from_laser = Se2(tok.Num(2, "param_value"), 0.0, 0.0);
      }
    } else {
      ++log->counts["skipped:" + type];
    }
  }
  return records;
}

// The records, on the chosen clock, into the log's trajectories and scans (out-of-order
// ones counted and dropped).
void AppendRecords(const std::string& path, std::vector<Record>* records, CarmenLog* log) {
  for (Record& r : *records) {
    if (!r.laser) {
      ++log->counts[AppendPose(&log->odom, r.t_s, r.odom_from_robot) ? "ODOM"
                                                                     : "out_of_order:ODOM"];
      continue;
    }
    if (!AppendPose(&log->laser_robot, r.t_s, r.world_from_robot)) {
      ++log->counts["out_of_order:" + r.type];
      continue;
    }
    if (!AppendPose(&log->laser_odom, r.t_s, r.odom_from_robot)) {
      throw InputError(path, r.line, "internal: laser odometry out of order");
    }
    r.scan.t_s = r.t_s;
    log->scans.push_back(std::move(r.scan));
    ++log->counts[r.type];
  }
}

}  // namespace

CarmenLog ReadCarmenLog(const std::string& path, const CarmenOptions& options) {
  CarmenLog log;
  std::vector<Record> records = ReadRecords(path, options, &log);
  ChooseClock(path, options, &records, &log);
  AppendRecords(path, &records, &log);
  CheckDroppedShare(path, options, log);
  FlagNoReturnCode(options, &log);
  return log;
}

Campaign CarmenCampaign(const CarmenLog& log, const std::string& name,
                        const CarmenOptions& options) {
  Campaign c;
  c.name = name;
  c.robot_from_lidar = log.robot_from_laser;
  c.odometry = options.odometry == "odom" && !log.odom.empty() ? log.odom : log.laser_odom;
  if (options.ground_truth == "laser") c.ground_truth = log.laser_robot;
  if (options.ground_truth == "odom") c.ground_truth = log.odom;
  c.scans = log.scans;
  return c;
}

}  // namespace rs
