// rs-evaluate: trajectories vs ground truth -> metrics.json, Table I markdown, overlay PNG.
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/eval/evaluate.h"
#include "pipeline/eval/overlay.h"
#include "pipeline/io/atomic_file.h"
#include "pipeline/io/campaign.h"
#include "pipeline/io/formats.h"

namespace {

// The ground truth, the campaign summary and every --trajectory NAME=PATH.
rs::EvaluateInputs ReadInputs(const rs::Args& args) {
  rs::EvaluateInputs in;
  in.ground_truth_source = args.Get("ground-truth");
  in.ground_truth = rs::ReadTrajectoryJson(in.ground_truth_source);
  in.summary = rs::ReadCampaignSummary(args.Get("campaign-summary"));
  for (const std::string& t : args.GetAll("trajectory")) {
    const auto [name, path] = rs::ParseNamedPath(t);
    in.trajectories.push_back({name, path, rs::ReadTrajectoryJson(path)});
  }
  return in;
}

// The overlay of every estimate and, with --out-session-plot, the last one by session.
void SavePlots(const rs::Args& args, const rs::EvaluateResult& r, const rs::Trajectory& gt,
               const rs::EvaluateOptions& o) {
  const std::vector<rs::Segment> walls =
      args.Has("walls") ? rs::ReadWallsCsv(args.Get("walls")) : std::vector<rs::Segment>{};
  const std::string of = r.summary.name.empty() ? "" : ": " + r.summary.name;
  const std::vector<rs::OverlayTrack> tracks = rs::OverlayTracks(r);
  rs::SaveOverlayPng(args.Get("out-plot"), gt, tracks, walls, "Trajectories" + of, o.plot_width_px,
                     o.plot_height_px);
  if (!args.Has("out-session-plot") || tracks.empty()) return;
  const rs::OverlayTrack& last = tracks.back();  // The final estimate of the run.
  rs::SaveSessionOverlayPng(args.Get("out-session-plot"), gt, last.trajectory,
                            r.summary.session_starts_s, r.summary.session_names, walls,
                            "Sessions of " + last.name + of, o.plot_width_px, o.plot_height_px);
}

}  // namespace

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-evaluate",
      "Computes ATE (evo-style nearest-timestamp association, optional SE2 alignment) and RPE\n"
      "of each --trajectory NAME=PATH (NAME: odometry, wifi, lte, fused, lidar) against the\n"
      "ground truth; writes metrics.json (radioslam.metrics v1), a markdown table like the "
      "paper's\n"
      "Table I (with the campaign.json summary of rs-parse) and a trajectory overlay PNG.",
      "evaluate",
      {{"ground-truth", "ground-truth trajectory JSON"},
       {"campaign-summary", "campaign.json written by rs-parse"},
       {"trajectory", "NAME=PATH, repeatable (odometry, wifi, lte, fused, lidar)", true, false,
        true},
       {"walls", "walls.csv floor plan drawn under the overlay", false},
       {"out-metrics", "metrics JSON", true, true},
       {"out-table", "markdown table", true, true},
       {"out-plot", "overlay PNG", true, true},
       {"out-session-plot", "the final trajectory coloured by session (PNG)", false, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::EvaluateOptions>(spec, args);
    const rs::EvaluateInputs in = ReadInputs(args);
    const rs::EvaluateResult result = rs::RunEvaluate(in, options);
    const rs::Provenance provenance =
        rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args));
    rs::WriteJsonFile(args.Get("out-metrics"), rs::MetricsJson(result, options, provenance), true);
    rs::WriteTextAtomically(args.Get("out-table"), rs::TableMarkdown(result, options));
    SavePlots(args, result, in.ground_truth, options);
    std::fprintf(stderr, "rs-evaluate: %zu trajectories -> %s\n", in.trajectories.size(),
                 args.Get("out-metrics").c_str());
  });
}
