// rs-inject-outliers: evaluation tool; adds labelled false closures to a constraints file, or
// scores a robust method's rejections (rs-optimize --out-closures) against labels and truth.
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/eval/outliers.h"
#include "pipeline/io/formats.h"
#include "pipeline/io/json_util.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-inject-outliers",
      "Evaluation tool (no SLAM stage). With --out: copies the constraints of --constraints\n"
      "and adds false closures at inject_outliers.rate (share of the output) between\n"
      "closure endpoint times more than min_true_distance_m apart in --ground-truth, each\n"
      "copied from a real closure and labelled injected_outlier = 1. With --score: reads\n"
      "rs-optimize --out-closures output as --constraints and writes precision and recall\n"
      "of its rejections (robust_weight < 0.5) against the labels and the truth.",
      "inject_outliers",
      {{"constraints", "constraints JSON (radioslam.constraints)"},
       {"ground-truth", "ground-truth trajectory JSON"},
       {"out", "constraints JSON with the injected closures", false, true},
       {"score", "rejection scores JSON (instead of --out)", false, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::InjectOutliersOptions>(spec, args);
    if (args.Has("out") == args.Has("score")) {
      throw rs::InputError("--out", 0, "give exactly one of --out and --score");
    }
    const auto closures = rs::ReadConstraintsJson(args.Get("constraints"));
    const auto truth = rs::ReadTrajectoryJson(args.Get("ground-truth"));
    const rs::Provenance provenance =
        rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args));
    if (args.Has("out")) {
      if (options.rate > 0.0 && closures.empty()) {
        throw rs::InputError(args.Get("constraints"), 0, "constraints: no closure to copy");
      }
      const auto out = rs::InjectOutliers(closures, truth, options);
      rs::WriteConstraintsJson(args.Get("out"), out, provenance);
      std::fprintf(stderr, "rs-inject-outliers: %zu closures + %zu injected -> %s\n",
                   closures.size(), out.size() - closures.size(), args.Get("out").c_str());
      return;
    }
    const rs::RejectionScore s = rs::ScoreRejection(closures, truth, options.min_true_distance_m);
    rs::Json doc = rs::NewDocument("radioslam.rejection_score", 1, provenance);
    doc["num_closures"] = s.num_closures;
    doc["num_rejected"] = s.num_rejected;
    doc["num_injected"] = s.num_injected;
    doc["injected_rejected"] = s.injected_rejected;
    doc["num_false_truth"] = s.num_false_truth;
    doc["false_truth_rejected"] = s.false_truth_rejected;
    doc["precision_labels"] = s.precision_labels;
    doc["recall_labels"] = s.recall_labels;
    doc["precision_truth"] = s.precision_truth;
    doc["recall_truth"] = s.recall_truth;
    rs::WriteJsonFile(args.Get("score"), doc, true);
  });
}
