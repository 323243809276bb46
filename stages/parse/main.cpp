// rs-parse: campaign logs -> intermediate files (docs/formats.md).
#include <cstdio>
#include <filesystem>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/io/parse.h"
#include "pipeline/pdr/ilc_campaign.h"
#include "pipeline/ros/rosbag_campaign.h"

namespace {

rs::Campaign Load(const std::string& input, const rs::ParseOptions& options,
                  rs::ParseCounts* counts) {
  if (options.format == "ilc20") return rs::LoadIlcCampaign(input, options, counts);
  if (options.format == "rosbag") return rs::LoadRosbagCampaign(input, options, counts);
  return rs::LoadCampaign(input, options, counts);
}

// Removes optional outputs of an earlier parse into the same folder that this campaign does
// not have (ground truth, floor plan), so that later stages never score against stale truth.
void RemoveStaleOptionalOutputs(const std::string& out, const rs::Campaign& campaign) {
  std::vector<std::string> stale;
  if (campaign.ground_truth.empty()) stale = {"ground_truth.json", "ground_truth.tum"};
  if (campaign.walls.empty()) stale.push_back("walls.csv");
  std::error_code ec;
  for (const std::string& name : stale) std::filesystem::remove(out + "/" + name, ec);
}

}  // namespace

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-parse",
      "Reads a recorded (or simulated) campaign and writes the intermediate files:\n"
      "odometry.json/.tum, ground_truth.json/.tum (when known), fingerprints.json,\n"
      "scans.json + scans.ply and campaign.json into --out. Formats (parse.format): native\n"
      "(directory), carmen (.log / .log.gz), ilc20 (directory of traces), rosbag (ROS 1 .bag; ROS "
      "2\n"
      "bag directory with metadata.yaml, .db3 or .mcap).\n"
      "Malformed input lines are reported as file:line and exit with code 2.",
      "parse",
      {{"campaign", "campaign to read (a directory for native and ilc20, a file otherwise)"},
       {"out", "output directory", true, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::ParseOptions>(spec, args);
    const std::string input = args.Get("campaign");
    rs::ParseCounts counts;
    const rs::Campaign campaign = Load(input, options, &counts);
    rs::WriteIntermediate(
        args.Get("out"), campaign,
        rs::StageProvenance(spec, args, options, rs::CampaignInputFiles(input, options)));
    RemoveStaleOptionalOutputs(args.Get("out"), campaign);
    for (const auto& [key, n] : counts) {
      if (key.rfind(rs::kWarningPrefix, 0) == 0) {
        std::fprintf(stderr, "rs-parse: %s\n", key.c_str());
      } else {
        std::fprintf(stderr, "rs-parse: %s %lld\n", key.c_str(), n);
      }
    }
    std::fprintf(stderr, "rs-parse: %zu odometry poses, %zu radio scans, %zu LiDAR scans -> %s\n",
                 campaign.odometry.size(), campaign.radio.size(), campaign.scans.size(),
                 args.Get("out").c_str());
  });
}
