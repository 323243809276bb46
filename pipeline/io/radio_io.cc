#include "pipeline/core/error.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

namespace rs {

constexpr char kFingerprintSchema[] = "radioslam.fingerprints";
// RSS (WiFi) and RSRP (LTE) readings outside this range are not radio measurements (dBm);
// the CSV readers check the same range.
constexpr double kMinRssDbm = -160.0;
constexpr double kMaxRssDbm = 0.0;

void WriteRadioScansJson(const std::string& path, const std::vector<RadioScan>& scans,
                         const Provenance& provenance) {
  Json doc = NewDocument(kFingerprintSchema, 1, provenance);
  Json list = Json::array();
  for (const RadioScan& s : scans) {
    Json rss = Json::object();
    for (const RssReading& r : s.readings) rss[r.transmitter_id] = r.rss_dbm;
    list.push_back({{"t_s", s.t_s},
                    {"technology", TechnologyName(s.technology)},
                    {"device", s.device},
                    {"rss_dbm", std::move(rss)}});
  }
  doc["scans"] = std::move(list);
  WriteJsonFile(path, doc);
}

std::vector<RadioScan> ReadRadioScansJson(const std::string& path) {
  const Json doc = ReadJsonFile(path);
  CheckSchema(doc, path, kFingerprintSchema, 1);
  const Json& list = GetArray(doc, "scans", path, "");
  std::vector<RadioScan> out;
  out.reserve(list.size());
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string where = "scans[" + std::to_string(i) + "]";
    const Json& s = list[i];
    RadioScan scan;
    scan.t_s = GetNumber(s, "t_s", path, where);
    const std::string tech = GetString(s, "technology", path, where);
    if (!ParseTechnology(tech, &scan.technology)) {
      throw InputError(path, 0, where + ".technology: '" + tech + "' is not wifi or lte");
    }
    scan.device = GetString(s, "device", path, where);
    if (!s.contains("rss_dbm") || !s.at("rss_dbm").is_object()) {
      throw InputError(path, 0, where + ".rss_dbm: expected an object of transmitter: dBm");
    }
    for (const auto& kv : s.at("rss_dbm").items()) {
      const std::string field = where + ".rss_dbm." + kv.key();
      const double rss_dbm = AsNumber(kv.value(), path, field);
      if (rss_dbm < kMinRssDbm || rss_dbm > kMaxRssDbm) {
        throw InputError(path, 0, field + ": " + kv.value().dump() + " dBm is outside [-160, 0]");
      }
      scan.readings.push_back({kv.key(), rss_dbm});
    }
    out.push_back(std::move(scan));
  }
  return out;
}

}  // namespace rs
