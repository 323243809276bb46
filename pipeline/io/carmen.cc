#include "pipeline/io/carmen.h"

#include <zlib.h>

#include <cmath>
#include <memory>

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

}  // namespace

void CarmenOptions::Visit(FieldVisitor& v) {
  v.Field("flaser_fov_deg", &flaser_fov_deg, "FLASER field of view, centred ahead (deg)");
  v.Field("range_min_m", &range_min_m, "shorter returns are no return (m)");
  v.Field("range_max_m", &range_max_m, "longer returns are no return (m)");
  v.Field("robot_from_laser", &robot_from_laser,
          "laser mounting pose [x_m, y_m, theta_rad]; empty: from the log's PARAM");
  v.Field("odometry", &odometry, "odometry source: odom | laser");
  v.Field("ground_truth", &ground_truth, "ground truth source: laser | odom | none");
}

void CarmenOptions::Check() const {
  Require(flaser_fov_deg > 0.0 && flaser_fov_deg <= 360.0, "flaser_fov_deg", "must be in (0, 360]");
  Require(range_min_m >= 0.0, "range_min_m", "must be >= 0");
  Require(range_max_m > range_min_m, "range_max_m", "must exceed range_min_m");
  Require(robot_from_laser.empty() || robot_from_laser.size() == 3, "robot_from_laser",
          "must be empty or [x_m, y_m, theta_rad]");
  Require(odometry == "odom" || odometry == "laser", "odometry", "must be 'odom' or 'laser'");
  Require(ground_truth == "laser" || ground_truth == "odom" || ground_truth == "none",
          "ground_truth", "must be 'laser', 'odom' or 'none'");
}

CarmenLog ReadCarmenLog(const std::string& path, const CarmenOptions& options) {
  CarmenLog log;
  bool mount_from_options = options.robot_from_laser.size() == 3;
  bool mount_known = mount_from_options;
  if (mount_from_options) {
    log.robot_from_laser =
        Se2(options.robot_from_laser[0], options.robot_from_laser[1], options.robot_from_laser[2]);
  }
  LineReader reader(path);
  std::string line;
  while (reader.Next(&line)) {
    const std::vector<std::string> t = SplitWhitespace(line);
    if (t.empty() || t[0][0] == '#') continue;
    const Tokens tok{t, path, reader.line_no()};
    const std::string& type = t[0];
    if (type == "ODOM") {
      tok.Need(8, "x y theta tv rv accel ts");
      const Se2 pose(tok.Num(1, "x"), tok.Num(2, "y"), tok.Num(3, "theta"));
      for (size_t k = 4; k <= 6; ++k) tok.Num(k, k == 4 ? "tv" : k == 5 ? "rv" : "accel");
      const double t_s = tok.Num(7, "ts");
      ++log.counts[AppendPose(&log.odom, t_s, pose) ? "ODOM" : "out_of_order:ODOM"];
    } else if (type == "FLASER" || type == "ROBOTLASER1") {
      LaserScan scan;
      size_t k;  // Index of the first pose field.
      Se2 world_from_laser, world_from_robot, odom_from_robot;
      if (type == "FLASER") {
        tok.Need(2, "n");
        const int n = tok.Count(1, "n", 65535);
        tok.Need(2 + n + 7, "n ranges x y theta odom_x odom_y odom_theta ts");
        scan.ranges_m = tok.Ranges(2, n);
        const double fov_rad = options.flaser_fov_deg * kDegToRad;
        scan.angle_min_rad = -0.5 * fov_rad;
        scan.angle_increment_rad = n > 0 ? fov_rad / n : 0.0;
        scan.range_max_m = options.range_max_m;
        k = 2 + n;
        world_from_laser = Se2(tok.Num(k, "x"), tok.Num(k + 1, "y"), tok.Num(k + 2, "theta"));
        world_from_robot = world_from_laser * log.robot_from_laser.Inverse();
        odom_from_robot =
            Se2(tok.Num(k + 3, "odom_x"), tok.Num(k + 4, "odom_y"), tok.Num(k + 5, "odom_theta"));
        k += 6;
        mount_known = true;
      } else {
        tok.Need(9, "type start_angle fov resolution max_range accuracy remission_mode n");
        scan.angle_min_rad = tok.Num(2, "start_angle");
        const double fov_rad = tok.Num(3, "fov");
        scan.angle_increment_rad = tok.Num(4, "resolution");
        const double max_range_m = tok.Num(5, "max_range");
        const int n = tok.Count(8, "num_readings", 65535);
        tok.Need(9 + n + 1, "num_remissions");
        scan.ranges_m = tok.Ranges(9, n);
        const int m = tok.Count(9 + n, "num_remissions", 65535);
        k = 10 + n + m;
        tok.Need(k + 12, "laser pose, robot pose, tv rv safety turn_axis ts");
        for (int i = 0; i < m; ++i) tok.Num(10 + n + i, "remission");
        if (!(scan.angle_increment_rad > 0.0) || !(fov_rad > 0.0)) {
          throw InputError(path, reader.line_no(),
                           "ROBOTLASER1 fields 'fov'/'resolution': must be positive");
        }
        scan.range_max_m =
            max_range_m > 0.0 ? std::min(max_range_m, options.range_max_m) : options.range_max_m;
        world_from_laser =
            Se2(tok.Num(k, "laser_x"), tok.Num(k + 1, "laser_y"), tok.Num(k + 2, "laser_theta"));
        world_from_robot = Se2(tok.Num(k + 3, "robot_x"), tok.Num(k + 4, "robot_y"),
                               tok.Num(k + 5, "robot_theta"));
        odom_from_robot = world_from_robot;
        for (size_t i = k + 6; i < k + 11; ++i) tok.Num(i, "tv/rv/safety/turn_axis");
        k += 11;
        if (!mount_known) {
          log.robot_from_laser = Between(world_from_robot, world_from_laser);
          mount_known = true;
        }
      }
      scan.t_s = tok.Num(k, "ts");
      scan.range_min_m = options.range_min_m;
      scan.robot_from_sensor = type == "FLASER" || mount_from_options
                                   ? log.robot_from_laser
                                   : Between(world_from_robot, world_from_laser);
      if (!AppendPose(&log.laser_robot, scan.t_s, world_from_robot)) {
        ++log.counts["out_of_order:" + type];
        continue;
      }
      if (!AppendPose(&log.laser_odom, scan.t_s, odom_from_robot)) {
        throw InputError(path, reader.line_no(), "internal: laser odometry out of order");
      }
      log.scans.push_back(std::move(scan));
      ++log.counts[type];
    } else if (type == "PARAM") {
      ++log.counts["PARAM"];
      if (t.size() >= 3 && t[1] == "robot_frontlaser_offset" && !mount_known) {
        log.robot_from_laser = Se2(tok.Num(2, "param_value"), 0.0, 0.0);
      }
    } else {
      ++log.counts["skipped:" + type];
    }
  }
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
