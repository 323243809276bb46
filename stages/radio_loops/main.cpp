// rs-radio-loops: radio loop closures (distance constraints) from fingerprint similarity.
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"
#include "pipeline/radio/loops.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-radio-loops",
      "Builds fingerprints with the options recorded in --model, finds pairs more than\n"
      "radio_loops.min_travel_m apart along the odometry (or in different sessions, i.e.\n"
      "segments of the odometry) with similarity above\n"
      "radio_loops.min_similarity (inverted index), and writes distance constraints\n"
      "z = mu(d|s), sigma^2 = var(d|s), or with radio_loops.likelihood within the bound\n"
      "z = a quantile of d|s (radioslam.constraints JSON with top-level stats).",
      "radio_loops",
      {{"fingerprints", "radio scans (radioslam.fingerprints JSON)"},
       {"odometry", "odometry trajectory (odometry.bin or .json from rs-parse)"},
       {"model", "distance model (radioslam.radio_model JSON from rs-train)"},
       rs::TechnologyFlag("wifi or lte (must match the model)"),
       {"out", "constraints JSON to write", true, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::radio::RadioLoopOptions>(spec, args);
    const rs::Technology tech = rs::GetTechnology(args);
    const auto model = rs::radio::ReadRadioModelJson(args.Get("model"), tech);
    if (options.likelihood == "within" && model.quantile_levels.empty()) {
      throw rs::InputError(args.Get("model"), 0,
                           "quantile_levels: missing (a radioslam.radio_model v1 file); "
                           "radio_loops.likelihood within needs a model retrained by rs-train");
    }
    const auto set = rs::radio::BuildFingerprints(rs::ReadRadioScansJson(args.Get("fingerprints")),
                                                  tech, model.fingerprint);
    std::vector<double> segment_starts_s;
    const auto odometry = rs::ReadTrajectory(args.Get("odometry"), &segment_starts_s);
    rs::radio::RadioLoopStats stats;
    const auto candidates =
        rs::radio::DetectRadioLoops(set, odometry, model, options, &stats, segment_starts_s);
    rs::radio::ConsistencyStats consistency;
    const auto consistent = rs::radio::FilterConsistent(candidates, odometry, options.consistency,
                                                        &consistency, segment_starts_s);
    rs::radio::MergeStats merge;
    const auto loops =
        rs::radio::MergeClosures(consistent, odometry, options.merge, &merge, segment_starts_s);
    rs::Json extra = rs::Json::parse(rs::radio::RadioLoopStatsJson(stats));
    extra["consistency"] = rs::Json::parse(rs::radio::ConsistencyStatsJson(consistency));
    extra["merge"] = rs::Json::parse(rs::radio::MergeStatsJson(merge));
    rs::WriteConstraintsJson(
        args.Get("out"), loops,
        rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args)), extra.dump());
    std::fprintf(stderr,
                 "rs-radio-loops: %d fingerprints, %lld examined, %lld accepted, %lld "
                 "inconsistent, %lld after merging -> %s\n",
                 stats.num_fingerprints, stats.candidates_examined, stats.accepted,
                 consistency.num_rejected, merge.num_output, args.Get("out").c_str());
  });
}
