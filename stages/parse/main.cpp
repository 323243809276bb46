// rs-parse: campaign logs -> intermediate files (docs/formats.md).
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/io/parse.h"
#include "pipeline/pdr/ilc_campaign.h"
#include "pipeline/ros/rosbag_campaign.h"

namespace {

rs::Campaign Load(const std::string& input, const rs::ParseStageOptions& options,
                  rs::ParseCounts* counts) {
  if (options.read.format == "ilc20") return rs::LoadIlcCampaign(input, options, counts);
  if (options.read.format == "rosbag") return rs::LoadRosbagCampaign(input, options.read, counts);
  return rs::LoadCampaign(input, options.read, counts);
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

// The inputs: every --campaign, then the lines of every --campaign-list (one path per line,
// relative to the list's folder; blank and '#' lines skipped).
std::vector<std::string> Inputs(const rs::Args& args) {
  std::vector<std::string> inputs = args.GetAll("campaign");
  for (const std::string& list : args.GetAll("campaign-list")) {
    std::ifstream in(list);
    if (!in) throw rs::InputError(list, 0, "cannot open campaign list");
    std::string line;
    for (int line_no = 1; std::getline(in, line); ++line_no) {
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
      if (line.empty() || line[0] == '#') continue;
      const std::filesystem::path p(line);
      inputs.push_back(p.is_absolute() ? line
                                       : (std::filesystem::path(list).parent_path() / p).string());
      if (!std::filesystem::exists(inputs.back())) {
        throw rs::InputError(list, line_no, "'" + inputs.back() + "': no such campaign");
      }
    }
  }
  if (inputs.empty()) throw rs::InputError("--campaign", 0, "no campaign given");
  return inputs;
}

// Name of an input campaign: its own name, else its folder (or file) name.
std::string NameOf(const std::string& input, const rs::Campaign& c) {
  if (!c.name.empty()) return c.name;
  const std::filesystem::path p(input);
  return p.filename().empty() ? p.parent_path().filename().string() : p.filename().string();
}

}  // namespace

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-parse",
      "Reads a recorded (or simulated) campaign and writes the intermediate files:\n"
      "odometry.json/.tum/.bin, ground_truth.json/.tum (when known), fingerprints.json,\n"
      "scans.json + scans.ply and campaign.json into --out. Formats (parse.format): native\n"
      "(directory), carmen (.log / .log.gz), ilc20 (directory of traces), rosbag (ROS 1 .bag; ROS "
      "2\n"
      "bag directory with metadata.yaml, .db3 or .mcap).\n"
      "Several campaigns (--campaign repeated, or --campaign-list) are merged as the sessions\n"
      "of one, in start-time order; one starting before the previous ends is shifted in time\n"
      "(campaign.json sessions[].time_offset_s).\n"
      "Malformed input lines are reported as file:line and exit with code 2.",
      "parse",
      {{"campaign",
        "campaign to read (a directory for native and ilc20, a file otherwise); repeatable: "
        "several are merged as sessions",
        false, false, true},
       {"campaign-list", "file listing campaigns to merge, one path per line", false, false, true},
       {"out", "output directory", true, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::ParseStageOptions>(spec, args);
    const std::vector<std::string> inputs = Inputs(args);
    rs::ParseCounts counts;
    std::vector<rs::Campaign> campaigns;
    std::vector<std::string> names, files = args.GetAll("campaign-list");
    for (const std::string& input : inputs) {
      campaigns.push_back(Load(input, options, &counts));
      names.push_back(NameOf(input, campaigns.back()));
      for (const std::string& f : rs::CampaignInputFiles(input, options.read)) files.push_back(f);
    }
    const rs::Campaign campaign = rs::MergeCampaigns(std::move(campaigns), names, 1.0, &counts);
    rs::WriteIntermediate(args.Get("out"), campaign,
                          rs::StageProvenance(spec, args, options, files));
    RemoveStaleOptionalOutputs(args.Get("out"), campaign);
    for (const auto& [key, n] : counts) {
      if (key.rfind(rs::kWarningPrefix, 0) == 0) {
        std::fprintf(stderr, "rs-parse: %s\n", key.c_str());
      } else {
        std::fprintf(stderr, "rs-parse: %s %lld\n", key.c_str(), n);
      }
    }
    if (inputs.size() > 1) {
      std::fprintf(stderr, "rs-parse: %zu campaigns merged into %zu sessions\n", inputs.size(),
                   rs::NumSessions(campaign));
    }
    std::fprintf(stderr, "rs-parse: %zu odometry poses, %zu radio scans, %zu LiDAR scans -> %s\n",
                 campaign.odometry.size(), campaign.radio.size(), campaign.scans.size(),
                 args.Get("out").c_str());
  });
}
