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

namespace {

// One entry of the fingerprints' "scans" list; `i` is its index, for messages.
RadioScan ScanFromJson(const Json& s, const std::string& path, size_t i) {
  const std::string where = "scans[" + std::to_string(i) + "]";
  if (!s.is_object()) throw InputError(path, 0, where + ": expected an object");
  RadioScan scan;
  scan.t_s = GetNumber(s, "t_s", path, where);
  const std::string tech = GetString(s, "technology", path, where);
  scan.technology = TechnologyOrThrow(tech, path, 0, where + ".technology");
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
  return scan;
}

}  // namespace

std::vector<RadioScan> ReadRadioScansJson(const std::string& path) {
  // Each entry of the top-level "scans" list is converted as soon as it is parsed and then
  // dropped, so the JSON tree never holds more than one scan (as a tree, every reading costs
  // a map node: hundreds of bytes, which dominated the memory of the radio stages).
  std::vector<RadioScan> out;
  bool scans_key = false, in_list = false;
  const auto on_event = [&](int depth, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    if (depth == 1 && event == E::key) scans_key = parsed == "scans";
    if (depth == 1 && event == E::array_start) in_list = scans_key;
    if (depth == 1 && event == E::array_end) in_list = false;
    if (!in_list || depth != 2) return true;
    if (event == E::object_end || event == E::array_end || event == E::value) {
      out.push_back(ScanFromJson(parsed, path, out.size()));
      return false;  // Converted: drop it from the tree.
    }
    return true;
  };
  const Json doc = ReadJsonFile(path, on_event);
  CheckSchema(doc, path, kFingerprintSchema, 1);
  GetArray(doc, "scans", path, "");  // Present and a list (its entries were taken out).
  return out;
}

}  // namespace rs
