#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {

constexpr char kTrajectorySchema[] = "radioslam.trajectory";

void WriteTrajectoryJson(const std::string& path, const Trajectory& trajectory,
                         const Provenance& provenance, const std::vector<double>& segment_starts_s,
                         const std::vector<std::string>& session_names) {
  if (!session_names.empty() && session_names.size() != segment_starts_s.size() + 1) {
    throw std::invalid_argument("WriteTrajectoryJson: session_names must be one per session");
  }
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
  if (!session_names.empty()) doc["session_names"] = session_names;
  WriteJsonFile(path, doc);
}

namespace {

// The optional "session_names": distinct non-empty strings, one per session.
std::vector<std::string> ReadSessionNames(const Json& doc, const std::string& path,
                                          size_t num_sessions) {
  std::vector<std::string> names;
  if (!doc.contains("session_names")) return names;
  const Json& list = GetArray(doc, "session_names", path, "");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "session_names[" + std::to_string(i) + "]";
    if (!list[i].is_string() || list[i].get<std::string>().empty()) {
      throw InputError(path, 0, where + ": expected a non-empty string");
    }
    names.push_back(list[i].get<std::string>());
    if (std::find(names.begin(), names.end() - 1, names.back()) != names.end() - 1) {
      throw InputError(path, 0, where + ": '" + names.back() + "' given twice");
    }
  }
  if (names.size() != num_sessions) {
    throw InputError(path, 0,
                     "session_names: " + std::to_string(names.size()) + " names, expected " +
                         std::to_string(num_sessions) +
                         " (one per session: segment_starts_s has one per session after the "
                         "first)");
  }
  return names;
}

}  // namespace

std::vector<double> SessionStartsOn(const Trajectory& trajectory,
                                    const std::vector<double>& segment_starts_s,
                                    const std::vector<std::string>& names,
                                    std::vector<std::string>* kept_names) {
  std::vector<double> starts;
  if (kept_names != nullptr) kept_names->clear();
  int previous = -1;
  for (const StampedPose& p : trajectory) {
    const int session = SessionOf(segment_starts_s, p.t_s);
    if (session == previous) continue;
    if (previous >= 0) starts.push_back(p.t_s);
    if (kept_names != nullptr && session < static_cast<int>(names.size())) {
      kept_names->push_back(names[session]);
    }
    previous = session;
  }
  return starts;
}

Trajectory ReadTrajectoryJson(const std::string& path, std::vector<double>* segment_starts_s,
                              std::vector<std::string>* session_names) {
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
  // Sessions are read (and checked) only when asked for.
  if (segment_starts_s == nullptr && session_names == nullptr) return out;
  std::vector<double> starts_read;
  if (segment_starts_s == nullptr) segment_starts_s = &starts_read;
  {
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
  std::vector<std::string> names = ReadSessionNames(doc, path, segment_starts_s->size() + 1);
  if (session_names != nullptr) *session_names = std::move(names);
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
