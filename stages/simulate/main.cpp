// rs-simulate: world description -> simulated native campaign with ground truth.
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/core/trajectory.h"
#include "pipeline/sim/simulate.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-simulate",
      "Simulates a campaign in a world described by a YAML file (data/worlds/*.yaml):\n"
      "ground truth along the route, drifting wheel odometry, WiFi and LTE scans of\n"
      "several phones, and 2D LiDAR scans. Writes a native campaign directory to --out\n"
      "(campaign.yaml, odometry.csv, wifi.csv, lte.csv, lidar.txt, ground_truth.csv,\n"
      "walls.csv). Deterministic for a given simulate.seed.",
      "simulate",
      {{"world", "world description YAML"}, {"out", "output campaign directory", true, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    auto options = rs::LoadStageOptions<rs::SimulateOptions>(spec, args);
    const rs::World world = rs::LoadWorld(args.Get("world"));
    // The native format has no provenance slot; the world and options fully determine it.
    const rs::Provenance provenance =
        rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args));
    const rs::Campaign campaign = rs::Simulate(world, options);
    rs::WriteNativeCampaign(args.Get("out"), campaign);
    std::fprintf(stderr,
                 "rs-simulate: world %s (sha256 %.12s): %.1f m route, %.1f s, %zu odometry poses,"
                 " %zu radio scans, %zu LiDAR scans -> %s\n",
                 world.name.c_str(), provenance.inputs.front().sha256.c_str(),
                 rs::PathLength(campaign.ground_truth),
                 campaign.ground_truth.back().t_s - campaign.ground_truth.front().t_s,
                 campaign.odometry.size(), campaign.radio.size(), campaign.scans.size(),
                 args.Get("out").c_str());
  });
}
