// rs-synthesize: a real campaign with ground truth + simulated wheel odometry and/or radio.
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/sim/synthesize.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-synthesize",
      "Adds simulated sensors to a real campaign with ground truth: wheel odometry from the\n"
      "drift model (config section synthesize.drift) and WiFi/LTE scans\n"
      "of the radio world's APs/cells, both along the ground truth. Real LiDAR scans and ground\n"
      "truth are kept. Reads a native campaign (--campaign-in) or rs-parse output (--parsed-in);\n"
      "writes a native campaign plus synthesized.json (what was synthesized, seed, inputs).",
      "synthesize",
      {{"campaign-in", "native campaign directory", false},
       {"parsed-in", "rs-parse output directory (ground_truth.json, scans.json/.ply)", false},
       {"out", "output native campaign directory", true, true},
       {"radio-world", "world YAML whose APs and cells are simulated", false}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    if (args.Has("campaign-in") == args.Has("parsed-in")) {
      throw rs::InputError("rs-synthesize", 0, "give exactly one of --campaign-in, --parsed-in");
    }
    auto options = rs::LoadStageOptions<rs::SynthesizeOptions>(spec, args);
    const bool have_world = args.Has("radio-world");
    const rs::World world = have_world ? rs::LoadWorld(args.Get("radio-world")) : rs::World{};
    options.radio = options.radio && have_world;
    std::vector<std::string> inputs;
    rs::Campaign real;
    if (args.Has("campaign-in")) {
      real = rs::ReadNativeCampaign(args.Get("campaign-in"));
      inputs = rs::NativeCampaignFiles(args.Get("campaign-in"));
    } else {
      real = rs::ReadParsedCampaign(args.Get("parsed-in"));
      inputs = rs::ParsedCampaignFiles(args.Get("parsed-in"));
    }
    if (have_world) inputs.push_back(args.Get("radio-world"));
    rs::SynthesisSummary summary;
    const rs::Campaign out = rs::Synthesize(real, options, have_world ? &world : nullptr, &summary);
    rs::WriteNativeCampaign(args.Get("out"), out);
    rs::WriteSynthesizedJson(args.Get("out") + "/synthesized.json", options, summary,
                             rs::StageProvenance(spec, args, options, inputs));
    std::string what;
    for (const std::string& s : summary.synthesized) what += (what.empty() ? "" : "+") + s;
    std::fprintf(stderr,
                 "rs-synthesize: %s: synthesized %s along %.1f m of ground truth: %zu odometry "
                 "poses, %zu WiFi + %zu LTE scans; kept %zu LiDAR scans -> %s\n",
                 out.name.c_str(), what.empty() ? "nothing" : what.c_str(),
                 rs::PathLength(out.ground_truth), summary.num_odometry, summary.num_wifi_scans,
                 summary.num_lte_scans, out.scans.size(), args.Get("out").c_str());
  });
}
