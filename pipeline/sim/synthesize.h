// Synthesized sensors on a real trajectory (issue #5 item 4): a real campaign with ground truth
// (e.g. a CARMEN "corrected" log: real LiDAR and scan-matched poses, but no raw odometry and no
// radio) gets what it lacks from the simulator's models, run along its ground truth:
//   odometry  the wheel-odometry drift model (pipeline/sim/odometry.h), replacing the real one
//   radio     WiFi / LTE scans of a radio world's APs and cells (pipeline/sim/radio_model.h):
//             path loss + correlated shadowing + noise, plus wall losses when walls are used
// Real LiDAR scans and ground truth are kept untouched. Seeded and deterministic.
#pragma once

#include <string>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/io/campaign.h"
#include "pipeline/io/provenance.h"
#include "pipeline/sim/world.h"

namespace rs {

// The wheel-odometry drift of data/worlds/small.yaml (1 % / 1.1 % wheel scale errors,
// 0.0006 rad/s heading bias with a random walk).
OdometryParams SmallWorldDrift();

struct SynthesizeOptions {
  int seed = 1;          // Master seed of the odometry and radio random streams (>= 0).
  bool odometry = true;  // Replace the odometry by simulated wheel odometry along the truth.
  bool radio = true;     // Add WiFi / LTE scans of the radio world (when one is given).
  bool walls = true;     // Apply the radio world's wall losses (false: free-space model).
  // Resample the ground truth to this rate (Hz) before synthesis, by SE2 interpolation
  // between consecutive real poses at most max_interpolation_gap_s and
  // max_interpolation_step_m apart; the real poses are kept. The synthesized odometry and radio are
  // generated along, and scored against, this truth. Real corrected logs have one pose per scan
  // (0.3-3 s apart). 0 = keep the real poses.
  double ground_truth_rate_hz = 10.0;
  // Gaps between real poses longer than this (s) are not interpolated (the corrected CARMEN
  // logs keep a pose per ~1 m of motion, so a slow stretch can be tens of seconds) ...
  double max_interpolation_gap_s = 60.0;
  // ... nor gaps over which the robot moved farther than this (m).
  double max_interpolation_step_m = 2.0;
  // Wheel-odometry drift model; the defaults are the drift of data/worlds/small.yaml.
  OdometryParams drift = SmallWorldDrift();

  void Visit(FieldVisitor& v);
  void Check() const;
};

// What Synthesize did, for the provenance file.
struct SynthesisSummary {
  std::vector<std::string> synthesized;      // "odometry", "wifi", "lte".
  std::vector<std::string> kept;             // "ground_truth", "scans", "radio", "odometry".
  size_t num_ground_truth_real = 0;          // Real poses kept.
  size_t num_ground_truth_interpolated = 0;  // Poses added by resampling.
  size_t num_odometry = 0;
  size_t num_wifi_scans = 0;
  size_t num_lte_scans = 0;
  std::string radio_world;  // World name ("" without a world).
};

// Real poses plus interpolated ones on the grid t0 + k / rate_hz strictly inside every gap of
// at most max_gap_s and max_step_m (geodesic SE2 interpolation, as InterpolateAt).
Trajectory ResampleTrajectory(const Trajectory& real, double rate_hz, double max_gap_s,
                              double max_step_m);

// Keeps real.scans, the real poses of real.ground_truth (resampled, see the options),
// real.robot_from_lidar and real.walls; replaces the odometry (options.odometry) and adds radio
// scans from `radio_world` (options.radio; the real radio scans are kept too). Throws InputError
// when the ground truth is empty or radio is requested without a world.
Campaign Synthesize(const Campaign& real, const SynthesizeOptions& options,
                    const World* radio_world, SynthesisSummary* summary = nullptr);

// Rebuilds a campaign from rs-parse intermediate files in `dir`: ground_truth.json,
// odometry.json (optional), fingerprints.json (optional), scans.json + scans.ply (optional),
// campaign.json (name, optional). Laser ranges are rebuilt from the points: range = |p| at its
// beam index, beams without a point are 0 (no return).
Campaign ReadParsedCampaign(const std::string& dir);

// The files of an rs-parse output directory that exist, for input hashes.
std::vector<std::string> ParsedCampaignFiles(const std::string& dir);

// Writes `synthesized.json` (schema radioslam.synthesized v1): what was synthesized and kept,
// the seed, the drift model and counts, with the provenance (input hashes).
void WriteSynthesizedJson(const std::string& path, const SynthesizeOptions& options,
                          const SynthesisSummary& summary, const Provenance& provenance);

}  // namespace rs
