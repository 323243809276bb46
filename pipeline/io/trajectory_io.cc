#include <algorithm>
#include <cmath>
#include <cstring>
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

namespace {

// One pose read from a file: appended to `out` unless its time does not increase.
void AppendPose(double t_s, double x_m, double y_m, double theta_rad, const std::string& path,
                const std::string& where, Trajectory* out) {
  if (!out->empty() && !(t_s > out->back().t_s)) {
    throw InputError(path, 0, where + ": time does not increase");
  }
  out->push_back({t_s, Se2(x_m, y_m, theta_rad)});
}

// The optional "segment_starts_s" and "session_names" of a trajectory document (JSON, or the
// header of the binary form), checked against its poses; read only when asked for.
void ReadSessions(const Json& doc, const std::string& path, const Trajectory& poses,
                  std::vector<double>* segment_starts_s, std::vector<std::string>* session_names) {
  if (segment_starts_s == nullptr && session_names == nullptr) return;
  std::vector<double> starts_read;
  if (segment_starts_s == nullptr) segment_starts_s = &starts_read;
  segment_starts_s->clear();
  if (doc.contains("segment_starts_s")) {
    const Json& starts = GetArray(doc, "segment_starts_s", path, "");
    for (size_t i = 0; i < starts.size(); ++i) {
      const std::string where = "segment_starts_s[" + std::to_string(i) + "]";
      const double t = AsNumber(starts[i], path, where);
      if (!segment_starts_s->empty() && !(t > segment_starts_s->back())) {
        throw InputError(path, 0, where + ": not increasing");
      }
      const auto it = std::lower_bound(poses.begin(), poses.end(), t,
                                       [](const StampedPose& p, double v) { return p.t_s < v; });
      if (it == poses.end() || it == poses.begin() || it->t_s != t) {
        throw InputError(path, 0, where + ": not the time of a pose after the first");
      }
      segment_starts_s->push_back(t);
    }
  }
  std::vector<std::string> names = ReadSessionNames(doc, path, segment_starts_s->size() + 1);
  if (session_names != nullptr) *session_names = std::move(names);
}

}  // namespace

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
    AppendPose(AsNumber(p[0], path, where + "[0]"), AsNumber(p[1], path, where + "[1]"),
               AsNumber(p[2], path, where + "[2]"), AsNumber(p[3], path, where + "[3]"), path,
               where, &out);
  }
  ReadSessions(doc, path, out, segment_starts_s, session_names);
  return out;
}

// radioslam.trajectory_binary v1 ------------------------------------------------------------

namespace {

constexpr char kBinaryMagic[] = "radioslam.binary\n";  // First line of every binary file.
constexpr size_t kBinaryMagicBytes = sizeof(kBinaryMagic) - 1;
constexpr char kTrajectoryBinarySchema[] = "radioslam.trajectory_binary";
constexpr size_t kPoseRecordBytes = 4 * sizeof(double);
constexpr const char* kColumns[4] = {"t_s", "x_m", "y_m", "theta_rad"};
static_assert(sizeof(double) == 8, "the binary trajectory stores IEEE-754 float64");
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "the binary trajectory reader and writer assume a little-endian host"
#endif

}  // namespace

void WriteTrajectoryBinary(const std::string& path, const Trajectory& trajectory,
                           const Provenance& provenance,
                           const std::vector<double>& segment_starts_s,
                           const std::vector<std::string>& session_names) {
  if (!session_names.empty() && session_names.size() != segment_starts_s.size() + 1) {
    throw std::invalid_argument("WriteTrajectoryBinary: session_names must be one per session");
  }
  if (trajectory.empty()) {
    throw std::invalid_argument(
        "WriteTrajectoryBinary: an empty trajectory (the reader needs a pose)");
  }
  Json header = NewDocument(kTrajectoryBinarySchema, 1, provenance);
  header["frame"] = "world_from_robot";
  header["columns"] = {"t_s", "x_m", "y_m", "theta_rad"};
  header["record"] = "float64 little-endian";
  header["num_poses"] = trajectory.size();
  if (!segment_starts_s.empty()) header["segment_starts_s"] = segment_starts_s;
  if (!session_names.empty()) header["session_names"] = session_names;
  // Compact JSON escapes every control character, so the header is one line.
  const std::string header_text = header.dump(-1, ' ', false, Json::error_handler_t::replace);
  std::string body(trajectory.size() * kPoseRecordBytes, '\0');
  for (size_t i = 0; i < trajectory.size(); ++i) {
    const StampedPose& p = trajectory[i];
    const double record[4] = {p.t_s, p.world_from_robot.x(), p.world_from_robot.y(),
                              p.world_from_robot.theta()};
    std::memcpy(&body[i * kPoseRecordBytes], record, kPoseRecordBytes);
  }
  WriteFileAtomically(
      path,
      [&](std::ostream& out) {
        out << kBinaryMagic << header_text << '\n';
        out.write(body.data(), static_cast<std::streamsize>(body.size()));
      },
      true);
}

bool IsBinaryFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[kBinaryMagicBytes];
  return in.read(head, kBinaryMagicBytes) &&
         std::memcmp(head, kBinaryMagic, kBinaryMagicBytes) == 0;
}

Trajectory ReadTrajectoryBinary(const std::string& path, std::vector<double>* segment_starts_s,
                                std::vector<std::string>* session_names) {
  const std::string data = ReadFileToString(path);
  if (data.compare(0, kBinaryMagicBytes, kBinaryMagic) != 0) {
    throw InputError(path, 1, "not a radioslam binary file (first line is not 'radioslam.binary')");
  }
  const size_t header_end = data.find('\n', kBinaryMagicBytes);
  if (header_end == std::string::npos) {
    throw InputError(path, 2, "truncated: the header line has no end");
  }
  Json header;
  try {
    header = Json::parse(data.begin() + kBinaryMagicBytes, data.begin() + header_end);
  } catch (const Json::exception& e) {
    throw InputError(path, 2, std::string("header: invalid JSON: ") + e.what());
  }
  CheckSchema(header, path, kTrajectoryBinarySchema, 1);
  if (GetString(header, "record", path, "") != "float64 little-endian") {
    throw InputError(path, 2, "record: expected 'float64 little-endian'");
  }
  const size_t n = static_cast<size_t>(GetInteger(header, "num_poses", path, "", 1, 1LL << 40));
  const size_t body = header_end + 1, body_bytes = data.size() - body;
  if (body_bytes != n * kPoseRecordBytes) {
    throw InputError(path, 0,
                     "body holds " + std::to_string(body_bytes) + " bytes, num_poses " +
                         std::to_string(n) + " needs " + std::to_string(n * kPoseRecordBytes) +
                         (body_bytes < n * kPoseRecordBytes ? " (truncated file)" : ""));
  }
  Trajectory out;
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    double r[4];
    std::memcpy(r, data.data() + body + i * kPoseRecordBytes, kPoseRecordBytes);
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(r[k])) {
        throw InputError(path, 0,
                         "pose " + std::to_string(i) + ": column " + std::to_string(k) + " (" +
                             kColumns[k] + ") is not finite");
      }
    }
    if (!out.empty() && !(r[0] > out.back().t_s)) {
      throw InputError(path, 0, "pose " + std::to_string(i) + ": time does not increase");
    }
    out.push_back({r[0], Se2(r[1], r[2], r[3])});
  }
  ReadSessions(header, path, out, segment_starts_s, session_names);
  return out;
}

Trajectory ReadTrajectory(const std::string& path, std::vector<double>* segment_starts_s,
                          std::vector<std::string>* session_names) {
  return IsBinaryFile(path) ? ReadTrajectoryBinary(path, segment_starts_s, session_names)
                            : ReadTrajectoryJson(path, segment_starts_s, session_names);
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
