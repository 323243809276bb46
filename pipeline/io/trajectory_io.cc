#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {

constexpr char kTrajectorySchema[] = "radioslam.trajectory";

void WriteTrajectoryJson(const std::string& path, const Trajectory& trajectory,
                         const Provenance& provenance,
                         const std::vector<double>& segment_starts_s) {
  Json doc = NewDocument(kTrajectorySchema, 1, provenance);
  doc["frame"] = "world_from_robot";
  doc["columns"] = {"t_s", "x_m", "y_m", "theta_rad"};
  Json poses = Json::array();
  for (const StampedPose& p : trajectory) {
    poses.push_back(
        {p.t_s, p.world_from_robot.x(), p.world_from_robot.y(), p.world_from_robot.theta()});
  }
  doc["poses"] = std::move(poses);
  if (!segment_starts_s.empty()) doc["segment_starts_s"] = segment_starts_s;
  WriteJsonFile(path, doc);
}

Trajectory ReadTrajectoryJson(const std::string& path, std::vector<double>* segment_starts_s) {
  const Json doc = ReadJsonFile(path);
  CheckSchema(doc, path, kTrajectorySchema, 1);
  const Json& poses = GetArray(doc, "poses", path, "");
  if (poses.empty()) throw InputError(path, 0, "poses: empty list (a trajectory has >= 1 pose)");
  Trajectory out;
  out.reserve(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::string where = "poses[" + std::to_string(i) + "]";
    const Json& p = poses[i];
    if (!p.is_array() || p.size() != 4) {
      throw InputError(path, 0, where + ": expected [t_s, x_m, y_m, theta_rad]");
    }
    StampedPose sp;
    sp.t_s = AsNumber(p[0], path, where + "[0]");
    sp.world_from_robot =
        Se2(AsNumber(p[1], path, where + "[1]"), AsNumber(p[2], path, where + "[2]"),
            AsNumber(p[3], path, where + "[3]"));
    if (!out.empty() && !(sp.t_s > out.back().t_s)) {
      throw InputError(path, 0, where + ": time does not increase");
    }
    out.push_back(sp);
  }
  if (segment_starts_s != nullptr) {
    segment_starts_s->clear();
    if (doc.contains("segment_starts_s")) {
      const Json& starts = GetArray(doc, "segment_starts_s", path, "");
      for (size_t i = 0; i < starts.size(); ++i) {
        const std::string where = "segment_starts_s[" + std::to_string(i) + "]";
        const double t = AsNumber(starts[i], path, where);
        if (!segment_starts_s->empty() && !(t > segment_starts_s->back())) {
          throw InputError(path, 0, where + ": not increasing");
        }
        const auto it = std::lower_bound(out.begin(), out.end(), t,
                                         [](const StampedPose& p, double v) { return p.t_s < v; });
        if (it == out.end() || it == out.begin() || it->t_s != t) {
          throw InputError(path, 0, where + ": not the time of a pose after the first");
        }
        segment_starts_s->push_back(t);
      }
    }
  }
  return out;
}

void WriteTrajectoryTum(const std::string& path, const Trajectory& trajectory) {
  WriteFileAtomically(path, [&](std::ostream& out) {
    out << std::setprecision(9) << std::fixed;
    for (const StampedPose& p : trajectory) {
      const double half = 0.5 * p.world_from_robot.theta();
      out << p.t_s << ' ' << p.world_from_robot.x() << ' ' << p.world_from_robot.y() << " 0 0 0 "
          << std::sin(half) << ' ' << std::cos(half) << '\n';
    }
  });
}

Trajectory ReadTrajectoryTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "cannot open file");
  Trajectory out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    CheckUtf8(line, path, line_no);
    const std::vector<std::string> f = SplitWhitespace(line);
    if (f.empty() || f[0][0] == '#') continue;
    if (f.size() != 8) throw InputError(path, line_no, "expected 8 fields 't x y z qx qy qz qw'");
    double v[8];
    for (int k = 0; k < 8; ++k) {
      if (!ParseDouble(f[k], &v[k])) {
        throw InputError(path, line_no, "field " + std::to_string(k + 1) + ": not a number");
      }
    }
    // Yaw from a general quaternion (qx, qy, qz, qw).
    const double yaw =
        std::atan2(2.0 * (v[7] * v[6] + v[4] * v[5]), 1.0 - 2.0 * (v[5] * v[5] + v[6] * v[6]));
    if (!out.empty() && !(v[0] > out.back().t_s)) {
      throw InputError(path, line_no, "time does not increase");
    }
    out.push_back({v[0], Se2(v[1], v[2], yaw)});
  }
  return out;
}

}  // namespace rs
