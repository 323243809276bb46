// rs-radio-map: fingerprints at their optimized poses, as JSON, CSV and heatmap PNGs.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/io/formats.h"
#include "pipeline/radio/model.h"
#include "pipeline/radio/radio_map.h"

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
      "Merges the scans of one technology into fingerprints (radio_map.merge_window_s), places\n"
      "each at the --trajectory pose interpolated at its time, and writes the radio map as\n"
      "radioslam.radio_map JSON, CSV (t_s,x_m,y_m,technology,transmitter,rss_dbm) and, with\n"
      "--plot-dir, RSS heatmaps of the most seen transmitters and a coverage plot.",
      "radio_map",
      {{"fingerprints", "radio scans (radioslam.fingerprints JSON)"},
       {"trajectory", "optimized trajectory (radioslam.trajectory JSON)"},
       {"model", "distance model: use its fingerprint options instead of radio_map's", false},
       {"technology", "wifi or lte"},
       {"out-json", "radio map JSON to write", true, true},
       {"out-csv", "radio map CSV to write", true, true},
       {"plot-dir", "directory for the PNG plots", false, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::radio::RadioMapOptions>(spec, args);
    rs::Technology tech;
    if (!rs::ParseTechnology(args.Get("technology"), &tech)) {
      throw rs::InputError("--technology", 0,
                           "'" + args.Get("technology") + "' is not wifi or lte");
    }
    rs::radio::FingerprintOptions fp;
    fp.merge_window_s = options.merge_window_s;
    fp.merge_rule = options.merge_rule;
    if (!args.Get("model").empty()) {  // The model's fingerprint options win: same nodes.
      const auto model = rs::radio::ReadRadioModelJson(args.Get("model"));
      if (model.technology != tech) {
        throw rs::InputError(args.Get("model"), 0, "technology: model is not for --technology");
      }
      fp = model.fingerprint;
    }
    std::vector<std::string> inputs = {args.Get("fingerprints"), args.Get("trajectory")};
    if (!args.Get("model").empty()) inputs.push_back(args.Get("model"));
    const auto set =
        rs::radio::BuildFingerprints(rs::ReadRadioScansJson(args.Get("fingerprints")), tech, fp);
    const auto map = rs::radio::BuildRadioMap(set, rs::ReadTrajectoryJson(args.Get("trajectory")));
    rs::radio::WriteRadioMapJson(args.Get("out-json"), map,
                                 rs::StageProvenance(spec, args, options, inputs));
    rs::radio::WriteRadioMapCsv(args.Get("out-csv"), map);
    size_t plots = 0;
    if (!args.Get("plot-dir").empty()) {
      const auto written = rs::radio::SaveRadioMapPlots(args.Get("plot-dir"), map, options);
      plots = written.size();
      RemoveOldPlots(args.Get("plot-dir"), written);
    }
    std::fprintf(stderr,
                 "rs-radio-map: %zu fingerprints placed, %d outside the trajectory, %zu plots\n",
                 map.entries.size(), map.num_outside_trajectory, plots);
  });
}
