// rs-parse: campaign logs -> intermediate files (docs/formats.md).
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/io/parse.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-parse",
      "Reads a recorded (or simulated) campaign and writes the intermediate files:\n"
      "odometry.json/.tum, ground_truth.json/.tum (when known), fingerprints.json,\n"
      "scans.json + scans.ply and campaign.json into --out. Malformed input lines are\n"
      "reported as file:line and exit with code 2.",
      "parse",
      {{"campaign", "campaign to read (a directory for format 'native')"},
       {"out", "output directory", true, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::ParseOptions>(spec, args);
    const std::string input = args.Get("campaign");
    const rs::Campaign campaign = rs::LoadCampaign(input, options);
    rs::WriteIntermediate(args.Get("out"), campaign,
                          rs::StageProvenance(spec, args, options,
                                              rs::CampaignInputFiles(input, options)));
    std::fprintf(stderr, "rs-parse: %zu odometry poses, %zu radio scans, %zu LiDAR scans -> %s\n",
                 campaign.odometry.size(), campaign.radio.size(), campaign.scans.size(),
                 args.Get("out").c_str());
  });
}
