#include <cstring>
#include <fstream>
#include <sstream>

#include "pipeline/core/error.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {
namespace {

constexpr char kScanSchema[] = "radioslam.scans";

// Vertex record of the scans PLY: float x, float y, float z, uint scan, ushort beam.
constexpr size_t kRecordBytes = 4 * 3 + 4 + 2;
// Bounds of the counts a scans file may announce: beams per scan (ushort beam index) and
// points in all (2^40 records, far beyond any log, so sums and byte sizes cannot overflow).
constexpr long long kMaxBeams = 65536;
constexpr long long kMaxPoints = 1LL << 40;

template <class T>
void Put(std::string* buffer, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  buffer->append(bytes, sizeof(T));
}

template <class T>
T Take(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

}  // namespace

void WriteScans(const std::string& json_path, const std::string& ply_path,
                const std::vector<ScanPoints>& scans, const Provenance& provenance) {
  size_t total = 0;
  for (const ScanPoints& s : scans) total += s.p_in_sensor.size();
  std::string body;
  body.reserve(total * kRecordBytes);
  Json list = Json::array();
  size_t first = 0;
  for (size_t i = 0; i < scans.size(); ++i) {
    const ScanPoints& s = scans[i];
    for (size_t k = 0; k < s.p_in_sensor.size(); ++k) {
      Put<float>(&body, s.p_in_sensor[k].x());
      Put<float>(&body, s.p_in_sensor[k].y());
      Put<float>(&body, 0.0f);
      Put<uint32_t>(&body, static_cast<uint32_t>(i));
      Put<uint16_t>(&body, s.beam[k]);
    }
    list.push_back(
        {{"t_s", s.t_s},
         {"angle_min_rad", s.angle_min_rad},
         {"angle_increment_rad", s.angle_increment_rad},
         {"range_min_m", s.range_min_m},
         {"range_max_m", s.range_max_m},
         {"num_beams", s.num_beams},
         {"robot_from_sensor",
          {s.robot_from_sensor.x(), s.robot_from_sensor.y(), s.robot_from_sensor.theta()}},
         {"first_point", first},
         {"num_points", s.p_in_sensor.size()}});
    first += s.p_in_sensor.size();
  }
  WriteFileAtomically(
      ply_path,
      [&](std::ostream& out) {
        out << "ply\nformat binary_little_endian 1.0\ncomment radioslam.scans points v1\n"
            << "comment x, y in the sensor frame (metres); scan indexes the JSON list\n"
            << "element vertex " << total << "\n"
            << "property float x\nproperty float y\nproperty float z\n"
            << "property uint scan\nproperty ushort beam\nend_header\n";
        out.write(body.data(), static_cast<std::streamsize>(body.size()));
      },
      true);
  Json doc = NewDocument(kScanSchema, 1, provenance);
  doc["points_file"] = ply_path.substr(ply_path.find_last_of('/') + 1);
  doc["num_points"] = total;
  doc["scans"] = std::move(list);
  WriteJsonFile(json_path, doc);
}

std::vector<ScanPoints> ReadScans(const std::string& json_path, const std::string& ply_path) {
  const Json doc = ReadJsonFile(json_path);
  CheckSchema(doc, json_path, kScanSchema, 1);
  const Json& list = GetArray(doc, "scans", json_path, "");
  std::vector<ScanPoints> scans(list.size());
  std::vector<size_t> first(list.size()), count(list.size());
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "scans[" + std::to_string(i) + "]";
    const Json& j = list[i];
    ScanPoints& s = scans[i];
    s.t_s = GetNumber(j, "t_s", json_path, where);
    s.angle_min_rad = GetNumber(j, "angle_min_rad", json_path, where);
    s.angle_increment_rad = GetNumber(j, "angle_increment_rad", json_path, where);
    s.range_min_m = GetNumber(j, "range_min_m", json_path, where);
    s.range_max_m = GetNumber(j, "range_max_m", json_path, where);
    s.num_beams = static_cast<int>(GetInteger(j, "num_beams", json_path, where, 0, kMaxBeams));
    const Json& m = GetArray(j, "robot_from_sensor", json_path, where);
    if (m.size() != 3) throw InputError(json_path, 0, where + ".robot_from_sensor: expected 3");
    s.robot_from_sensor = Se2(AsNumber(m[0], json_path, where), AsNumber(m[1], json_path, where),
                              AsNumber(m[2], json_path, where));
    first[i] = static_cast<size_t>(GetInteger(j, "first_point", json_path, where, 0, kMaxPoints));
    count[i] = static_cast<size_t>(GetInteger(j, "num_points", json_path, where, 0, kMaxPoints));
  }

  const std::string data = ReadFileToString(ply_path);
  const std::string kEnd = "end_header\n";
  const size_t header_end = data.find(kEnd);
  if (data.rfind("ply\n", 0) != 0 || header_end == std::string::npos) {
    throw InputError(ply_path, 1, "not a PLY file (missing 'ply' or 'end_header')");
  }
  std::istringstream header(data.substr(0, header_end));
  std::string line;
  size_t num_vertices = 0;
  std::string properties;
  int line_no = 0;
  while (std::getline(header, line)) {
    ++line_no;
    if (line.rfind("format", 0) == 0 && line != "format binary_little_endian 1.0") {
      throw InputError(ply_path, line_no, "expected 'format binary_little_endian 1.0'");
    }
    if (line.rfind("element vertex ", 0) == 0) {
      long long n = 0;
      if (!ParseInt(line.substr(15), &n) || n < 0 || n > kMaxPoints) {
        throw InputError(ply_path, line_no,
                         "element vertex: '" + line.substr(15) + "' is not a count in [0, " +
                             std::to_string(kMaxPoints) + "]");
      }
      num_vertices = static_cast<size_t>(n);
    }
    if (line.rfind("property ", 0) == 0) properties += line.substr(9) + ";";
  }
  if (properties != "float x;float y;float z;uint scan;ushort beam;") {
    throw InputError(ply_path, 0,
                     "vertex properties must be x y z (float), scan (uint), beam (ushort)");
  }
  const size_t body = header_end + kEnd.size();
  if (data.size() - body != num_vertices * kRecordBytes) {
    throw InputError(ply_path, 0,
                     "body holds " + std::to_string(data.size() - body) +
                         " bytes, header announces " + std::to_string(num_vertices) + " vertices");
  }
  for (size_t i = 0; i < scans.size(); ++i) {
    if (first[i] + count[i] > num_vertices) {
      throw InputError(json_path, 0, "scans[" + std::to_string(i) + "]: points beyond the PLY");
    }
    scans[i].p_in_sensor.reserve(count[i]);
    for (size_t k = first[i]; k < first[i] + count[i]; ++k) {
      const char* p = data.data() + body + k * kRecordBytes;
      if (Take<uint32_t>(p + 12) != i) {
        throw InputError(ply_path, 0, "vertex " + std::to_string(k) + ": scan index mismatch");
      }
      scans[i].p_in_sensor.emplace_back(Take<float>(p), Take<float>(p + 4));
      scans[i].beam.push_back(Take<uint16_t>(p + 16));
    }
  }
  return scans;
}

void WritePointCloudPly(const std::string& path, const std::vector<Eigen::Vector2f>& points) {
  WriteFileAtomically(
      path,
      [&](std::ostream& out) {
        out << "ply\nformat binary_little_endian 1.0\nelement vertex " << points.size()
            << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
        std::string body;
        body.reserve(points.size() * 12);
        for (const Eigen::Vector2f& p : points) {
          Put<float>(&body, p.x());
          Put<float>(&body, p.y());
          Put<float>(&body, 0.0f);
        }
        out.write(body.data(), static_cast<std::streamsize>(body.size()));
      },
      true);
}

}  // namespace rs
