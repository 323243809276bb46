#include "pipeline/radio/radio_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "pipeline/core/trajectory.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/json_util.h"

namespace rs::radio {

void RadioMapOptions::Visit(FieldVisitor& v) {
  v.Field("num_heatmaps", &num_heatmaps, "heatmaps of the most seen transmitters to write");
  v.Field("cell_m", &cell_m, "heatmap cell size (m)");
  v.Field("kernel_sigma_m", &kernel_sigma_m, "Gaussian kernel sigma of RSS interpolation (m)");
  v.Field("max_range_m", &max_range_m,
          "cells farther than this from any observation are empty (m)");
  v.Field("margin_m", &margin_m, "margin around the fingerprint locations (m)");
  v.Field("coverage_cell_m", &coverage_cell_m, "coverage plot cell size (m)");
  v.Field("session_end_snap_s", &session_end_snap_s,
          "a fingerprint in a session gap this close (s) to a session's end is placed at that "
          "end pose; farther: left out");
}

void RadioMapOptions::Check() const {
  Require(num_heatmaps >= 0 && num_heatmaps <= 100, "num_heatmaps", "must be in [0, 100]");
  Require(cell_m >= 0.05 && cell_m <= 100.0, "cell_m", "must be in [0.05, 100]");
  Require(kernel_sigma_m > 0.0 && kernel_sigma_m <= 100.0, "kernel_sigma_m", "must be in (0, 100]");
  Require(max_range_m > 0.0 && max_range_m <= 1000.0, "max_range_m", "must be in (0, 1000]");
  Require(margin_m >= 0.0 && margin_m <= 1000.0, "margin_m", "must be in [0, 1000]");
  Require(coverage_cell_m >= 0.05 && coverage_cell_m <= 100.0, "coverage_cell_m",
          "must be in [0.05, 100]");
  Require(std::isfinite(session_end_snap_s) && session_end_snap_s >= 0.0, "session_end_snap_s",
          "must be finite and >= 0");
}

RadioMap BuildRadioMap(const FingerprintSet& set, const Trajectory& trajectory,
                       const std::vector<double>& segment_starts_s, double session_end_snap_s) {
  RadioMap map;
  map.technology = set.technology;
  map.transmitters = set.transmitters;
  for (const Fingerprint& fp : set.fingerprints) {
    const std::optional<Se2> pose =
        PoseInSessions(trajectory, fp.t_s, segment_starts_s, session_end_snap_s);
    if (!pose) {
      ++map.num_outside_trajectory;
      continue;
    }
    map.entries.push_back({fp.t_s, *pose, fp.ids, fp.rss_dbm});
  }
  return map;
}

void WriteRadioMapJson(const std::string& path, const RadioMap& map, const Provenance& provenance) {
  Json doc = NewDocument("radioslam.radio_map", 1, provenance);
  doc["technology"] = TechnologyName(map.technology);
  doc["num_outside_trajectory"] = map.num_outside_trajectory;
  Json list = Json::array();
  for (const RadioMapEntry& e : map.entries) {
    Json rss = Json::object();
    for (size_t k = 0; k < e.ids.size(); ++k) {
      rss[map.transmitters.names[e.ids[k]]] = e.rss_dbm[k];
    }
    list.push_back({{"t_s", e.t_s},
                    {"x_m", e.world_from_robot.x()},
                    {"y_m", e.world_from_robot.y()},
                    {"theta_rad", e.world_from_robot.theta()},
                    {"rss_dbm", std::move(rss)}});
  }
  doc["fingerprints"] = std::move(list);
  WriteJsonFile(path, doc);
}

namespace {
std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
}  // namespace

void WriteRadioMapCsv(const std::string& path, const RadioMap& map) {
  std::ostringstream out;
  out << "t_s,x_m,y_m,technology,transmitter,rss_dbm\n";
  const char* tech = TechnologyName(map.technology);
  char buf[128];
  for (const RadioMapEntry& e : map.entries) {
    for (size_t k = 0; k < e.ids.size(); ++k) {
      std::snprintf(buf, sizeof(buf), "%.6f,%.4f,%.4f,%s,", e.t_s, e.world_from_robot.x(),
                    e.world_from_robot.y(), tech);
      out << buf << CsvField(map.transmitters.names[e.ids[k]]);
      std::snprintf(buf, sizeof(buf), ",%.2f\n", e.rss_dbm[k]);
      out << buf;
    }
  }
  WriteTextAtomically(path, out.str());
}

std::vector<int> RankTransmitters(const RadioMap& map, int count) {
  const size_t n = map.transmitters.names.size();
  std::vector<int> seen(n, 0);
  std::vector<double> sum_dbm(n, 0.0);
  for (const RadioMapEntry& e : map.entries) {
    for (size_t k = 0; k < e.ids.size(); ++k) {
      ++seen[e.ids[k]];
      sum_dbm[e.ids[k]] += e.rss_dbm[k];
    }
  }
  std::vector<int> order;
  for (size_t id = 0; id < n; ++id) {
    if (seen[id] > 0) order.push_back(static_cast<int>(id));
  }
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (seen[a] != seen[b]) return seen[a] > seen[b];
    const double ma = sum_dbm[a] / seen[a], mb = sum_dbm[b] / seen[b];
    if (ma != mb) return ma > mb;
    return a < b;  // Ids follow sorted names.
  });
  if (static_cast<int>(order.size()) > count) order.resize(count);
  return order;
}

}  // namespace rs::radio
