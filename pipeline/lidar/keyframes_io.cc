#include "pipeline/lidar/keyframes_io.h"

#include <cmath>

#include "pipeline/core/error.h"
#include "pipeline/io/json_util.h"

namespace rs {

constexpr char kKeyframesSchema[] = "radioslam.keyframes";

void WriteKeyframesJson(const std::string& path, const std::vector<Keyframe>& keyframes,
                        const Provenance& provenance) {
  Json doc = NewDocument(kKeyframesSchema, 1, provenance);
  Json list = Json::array();
  for (const Keyframe& k : keyframes) {
    list.push_back({{"t_s", k.t_s}, {"scan_index", k.scan_index}, {"num_points", k.num_points}});
  }
  doc["keyframes"] = std::move(list);
  WriteJsonFile(path, doc);
}

std::vector<Keyframe> ReadKeyframesJson(const std::string& path,
                                        const std::vector<ScanPoints>* scans) {
  const Json doc = ReadJsonFile(path);
  CheckSchema(doc, path, kKeyframesSchema, 1);
  const Json& list = GetArray(doc, "keyframes", path, "");
  std::vector<Keyframe> out;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "keyframes[" + std::to_string(i) + "]";
    Keyframe k;
    k.t_s = GetNumber(list[i], "t_s", path, where);
    const double index = GetNumber(list[i], "scan_index", path, where);
    if (index < 0 || index != std::floor(index)) {
      throw InputError(path, 0, where + ".scan_index: must be a non-negative integer");
    }
    k.scan_index = static_cast<int>(index);
    if (list[i].contains("num_points")) {
      k.num_points = static_cast<int>(GetNumber(list[i], "num_points", path, where));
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
