// rs-radio-map: fingerprints at their optimized poses, as JSON, CSV and heatmap PNGs.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/io/formats.h"
#include "pipeline/radio/model.h"
#include "pipeline/radio/radio_map.h"
#include "pipeline/radio/radio_plots.h"

namespace {

// Removes the plots (PNG) and heatmap grids (PGM + YAML) of an earlier run in `dir` that this
// run did not write (fewer heatmaps).
void RemoveOldPlots(const std::string& dir, const std::vector<std::string>& written) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> keep;
  for (const std::string& w : written) keep.push_back(fs::path(w).lexically_normal());
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const fs::path p = e.path().lexically_normal();
    const bool plot =
        p.extension() == ".png" || p.extension() == ".pgm" || p.extension() == ".yaml";
    if (plot && std::find(keep.begin(), keep.end(), p) == keep.end()) {
      fs::remove(p, ec);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-radio-map",
      "Merges the scans of one technology into fingerprints as --model records them (the\n"
      "pose-graph nodes of Radio SLAM), places each at the --trajectory pose interpolated at\n"
      "its time (never across a session gap: radio_map.session_end_snap_s), and writes the\n"
      "radio map as\n"
      "radioslam.radio_map JSON, CSV (t_s,x_m,y_m,technology,transmitter,rss_dbm) and, with\n"
      "--plot-dir, RSS heatmaps of the most seen transmitters and a coverage plot (with\n"
      "--map-grid map.yaml also each heatmap resampled onto that occupancy map's grid).",
      "radio_map",
      {{"fingerprints", "radio scans (radioslam.fingerprints JSON)"},
       {"trajectory", "optimized trajectory (radioslam.trajectory JSON)"},
       {"model", "distance model of rs-train: its fingerprint options merge the scans"},
       rs::TechnologyFlag(),
       {"out-json", "radio map JSON to write", true, true},
       {"out-csv", "radio map CSV to write", true, true},
       {"plot-dir", "directory for the PNG plots", false, true},
       {"map-grid", "map.yaml of rs-rasterize: heatmaps also on its grid (with --plot-dir)",
        false}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::radio::RadioMapOptions>(spec, args);
    const rs::Technology tech = rs::GetTechnology(args);
    const auto model = rs::radio::ReadRadioModelJson(args.Get("model"), tech);
    const auto set = rs::radio::BuildFingerprints(rs::ReadRadioScansJson(args.Get("fingerprints")),
                                                  tech, model.fingerprint);
    std::optional<rs::MapServerGrid> grid;  // Read before anything is written.
    if (!args.Get("map-grid").empty()) grid = rs::ReadMapServerGrid(args.Get("map-grid"));
    std::vector<double> segment_starts_s;  // Nothing is interpolated across a session gap.
    const auto trajectory = rs::ReadTrajectoryJson(args.Get("trajectory"), &segment_starts_s);
    const auto map =
        rs::radio::BuildRadioMap(set, trajectory, segment_starts_s, options.session_end_snap_s);
    rs::radio::WriteRadioMapJson(
        args.Get("out-json"), map,
        rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args)));
    rs::radio::WriteRadioMapCsv(args.Get("out-csv"), map);
    size_t plots = 0;
    if (!args.Get("plot-dir").empty()) {
      const auto written =
          rs::radio::SaveRadioMapPlots(args.Get("plot-dir"), map, options, grid ? &*grid : nullptr);
      plots = written.size();
      RemoveOldPlots(args.Get("plot-dir"), written);
    }
    std::fprintf(stderr,
                 "rs-radio-map: %zu fingerprints placed, %d outside the trajectory, %zu plots\n",
                 map.entries.size(), map.num_outside_trajectory, plots);
  });
}
