// rs-evaluate: trajectories vs ground truth -> metrics.json, Table I markdown, overlay PNG.
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/eval/evaluate.h"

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
    rs::EvaluateInputs in{
        args.Get("ground-truth"), args.Get("campaign-summary"), {}, args.Get("walls")};
    for (const std::string& t : args.GetAll("trajectory")) {
      in.trajectories.push_back(rs::ParseNamedPath(t));
    }
    rs::RunEvaluate(in, options,
                    rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args)),
                    {args.Get("out-metrics"), args.Get("out-table"), args.Get("out-plot"),
                     args.Get("out-session-plot")});
    std::fprintf(stderr, "rs-evaluate: %zu trajectories -> %s\n", in.trajectories.size(),
                 args.Get("out-metrics").c_str());
  });
}
