// The parse stage's library entry: read a campaign in one of the supported input formats
// and write the intermediate files (docs/formats.md).
#pragma once

#include <string>

#include "pipeline/core/options.h"
#include "pipeline/io/campaign.h"
#include "pipeline/io/provenance.h"

namespace rs {

struct ParseOptions {
  // Input format. "native": a radioslam campaign directory (docs/formats.md).
  std::string format = "native";
  // Readings weaker than this are dropped, as a phone's detection threshold would (dBm).
  double min_rss_dbm = -100.0;
  // Keep every n-th LiDAR scan (1 keeps all).
  int lidar_stride = 1;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// Reads the campaign at `input` and applies the options' filters.
Campaign LoadCampaign(const std::string& input, const ParseOptions& options);

// Input files of a campaign, for provenance hashes.
std::vector<std::string> CampaignInputFiles(const std::string& input, const ParseOptions& options);

// Writes the intermediate files into `out_dir`:
//   odometry.json/.tum, ground_truth.json/.tum (when known), fingerprints.json,
//   scans.json + scans.ply, campaign.json (summary).
void WriteIntermediate(const std::string& out_dir, const Campaign& campaign,
                       const Provenance& provenance);

}  // namespace rs
