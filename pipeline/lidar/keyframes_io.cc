#include "pipeline/lidar/keyframes_io.h"

#include <cmath>
#include <limits>

#include "pipeline/core/error.h"
#include "pipeline/io/config.h"
#include "pipeline/io/json_util.h"

namespace rs {

constexpr char kKeyframesSchema[] = "radioslam.keyframes";
constexpr int kKeyframesVersion = 2;

void WriteKeyframesJson(const std::string& path, const std::vector<Keyframe>& keyframes,
                        const ScanPrepOptions& scan_prep, const Provenance& provenance) {
  Json doc = NewDocument(kKeyframesSchema, kKeyframesVersion, provenance);
  ScanPrepOptions prep = scan_prep;
  doc["scan_prep"] = Json::parse(FieldsToJson([&](FieldVisitor& v) { prep.Visit(v); }));
  Json list = Json::array();
  for (const Keyframe& k : keyframes) {
    list.push_back({{"t_s", k.t_s}, {"scan_index", k.scan_index}, {"num_points", k.num_points}});
  }
  doc["keyframes"] = std::move(list);
  WriteJsonFile(path, doc);
}

std::vector<Keyframe> ReadKeyframesJson(const std::string& path,
                                        const std::vector<ScanPoints>* scans,
                                        ScanPrepOptions* scan_prep) {
  const Json doc = ReadJsonFile(path);
  CheckSchema(doc, path, kKeyframesSchema, kKeyframesVersion);
  if (GetNumber(doc, "schema_version", path, "") < kKeyframesVersion) {
    throw InputError(path, 0,
                     "schema_version: 1 has no scan_prep; re-run rs-lidar-odometry to write v2");
  }
  if (!doc.contains("scan_prep") || !doc["scan_prep"].is_object()) {
    throw InputError(path, 0, "scan_prep: missing or not an object");
  }
  if (scan_prep != nullptr) {
    // JSON is YAML: the strict config loader checks keys and types. The options are read as
    // group scan_prep of a lidar_odometry section, where they come from.
    ScanPrepOptions prep;
    const Json wrapped = {{"lidar_odometry", {{"scan_prep", doc["scan_prep"]}}}};
    const VisitFn visit = [&](FieldVisitor& v) { VisitGroup(v, "scan_prep", "", &prep); };
    LoadConfigSectionFromString(wrapped.dump(), path, "lidar_odometry", visit);
    try {
      prep.Check();
    } catch (const OptionError& e) {
      throw InputError(path, 0, std::string("scan_prep.") + e.what());
    }
    *scan_prep = prep;
  }
  const Json& list = GetArray(doc, "keyframes", path, "");
  if (list.empty()) throw InputError(path, 0, "keyframes: empty list");
  std::vector<Keyframe> out;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "keyframes[" + std::to_string(i) + "]";
    Keyframe k;
    k.t_s = GetNumber(list[i], "t_s", path, where);
    k.scan_index = static_cast<int>(
        GetInteger(list[i], "scan_index", path, where, 0, std::numeric_limits<int>::max()));
    if (list[i].contains("num_points")) {
      k.num_points = static_cast<int>(
          GetInteger(list[i], "num_points", path, where, 0, std::numeric_limits<int>::max()));
    }
    if (!out.empty() && !(k.t_s > out.back().t_s)) {
      throw InputError(path, 0, where + ".t_s: times must strictly increase");
    }
    if (scans != nullptr) {
      if (k.scan_index >= static_cast<int>(scans->size())) {
        throw InputError(
            path, 0, where + ".scan_index: beyond the " + std::to_string(scans->size()) + " scans");
      }
      if (std::abs((*scans)[k.scan_index].t_s - k.t_s) > 1e-6) {
        throw InputError(path, 0, where + ".t_s: differs from the scan's time (other scans file?)");
      }
    }
    out.push_back(k);
  }
  return out;
}

}  // namespace rs
