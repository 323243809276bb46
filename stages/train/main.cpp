// rs-train: self-trained distance model mu(d|s), var(d|s) from fingerprints and odometry.
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/io/formats.h"
#include "pipeline/radio/model.h"
#include "pipeline/radio/radio_plots.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-train",
      "Merges the radio scans of one technology into fingerprints, labels every pair whose\n"
      "odometry path separation is below train.max_path_separation_m with its odometry\n"
      "distance, bins the pairs by similarity and fits a monotone distance model\n"
      "(radioslam.radio_model JSON) and, with --plot, a PNG of the model.",
      "train",
      {{"fingerprints", "radio scans (radioslam.fingerprints JSON)"},
       {"odometry", "odometry trajectory (odometry.bin or .json from rs-parse)"},
       rs::TechnologyFlag(),
       {"out", "model JSON to write", true, true},
       {"plot", "model PNG to write", false, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::radio::TrainOptions>(spec, args);
    const rs::Technology tech = rs::GetTechnology(args);
    const auto scans = rs::ReadRadioScansJson(args.Get("fingerprints"));
    std::vector<double> segment_starts_s;  // Pairs across them have no odometry label.
    const auto odometry = rs::ReadTrajectory(args.Get("odometry"), &segment_starts_s);
    const auto model = rs::radio::TrainRadioModel(scans, odometry, tech, options,
                                                  args.Get("fingerprints"), segment_starts_s);
    rs::radio::WriteRadioModelJson(
        args.Get("out"), model,
        rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args)));
    if (args.Has("plot") && !args.Get("plot").empty()) {
      rs::radio::SaveModelPlot(args.Get("plot"), model);
    }
    std::fprintf(stderr, "rs-train: %s: %d fingerprints, %lld pairs, %zu knots -> %s\n",
                 rs::TechnologyName(tech), model.num_fingerprints, model.num_pairs,
                 model.lookup.size(), args.Get("out").c_str());
  });
}
