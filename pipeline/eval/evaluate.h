// The evaluate stage's library entry: trajectories vs ground truth -> the errors, as
// metrics.json (radioslam.metrics v1) and a markdown table shaped like the paper's Table I.
// The stage main reads the inputs and writes those and the overlay PNGs (overlay.h).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pipeline/core/options.h"
#include "pipeline/core/types.h"
#include "pipeline/eval/overlay.h"
#include "pipeline/eval/trajectory_error.h"
#include "pipeline/io/json_util.h"
#include "pipeline/io/provenance.h"

namespace rs {

struct EvaluateOptions {
  double max_time_difference_s = 0.05;  // association tolerance (s); evo's default is 0.01
  // "none": compare in the ground-truth frame (simulated campaigns: odometry starts at the true
  // pose and the graph fixes it); "se2": Umeyama alignment without scale first.
  std::string align = "none";
  double rpe_delta = 10.0;               // RPE pair spacing, in rpe_delta_unit
  std::string rpe_delta_unit = "m";      // "m" (path length) or "frames"
  std::string table_statistic = "rmse";  // ATE statistic in the table: rmse | mean | median
  // A session (multi-session campaigns) counts as within this distance of the truth when its
  // mean position error after the campaign's alignment is at most this (m).
  double session_within_m = 10.0;
  int plot_width_px = 1000;
  int plot_height_px = 800;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// Trajectory names the table knows, in column order: odometry, wifi, lte, fused (WiFi+LTE), lidar.
const std::vector<std::string>& TrajectoryNames();

// radioslam.campaign_summary v1 (rs-parse's campaign.json): what the table reports.
struct CampaignSummary {
  std::string name;  // "" when the summary has none
  double duration_s = 0.0, ground_truth_length_m = 0.0, odometry_length_m = 0.0;
  double transmitters_per_scan[2] = {0.0, 0.0};  // wifi, lte
  double num_transmitters[2] = {0.0, 0.0};       // wifi, lte
  std::vector<std::string> session_names;        // From "sessions" (optional); empty = one session.
  std::vector<double> session_starts_s;          // t_start_s of each session after the first.
};

// Reads and checks a campaign summary; InputError naming the file and the field.
CampaignSummary ReadCampaignSummary(const std::string& path);

// One estimate to evaluate: its table name (one of TrajectoryNames()), where it came from (a
// path, named in errors) and its poses.
struct EstimateInput {
  std::string name;
  std::string source;
  Trajectory trajectory;
};

struct EvaluateInputs {
  Trajectory ground_truth;
  std::string ground_truth_source;  // named in errors
  CampaignSummary summary;
  std::vector<EstimateInput> trajectories;  // any order, each name once
};

// The errors of one estimate against the ground truth.
struct TrajectoryEvaluation {
  std::string name;
  int num_poses = 0;
  AteResult ate;
  RpeResult rpe;
  std::vector<SessionError> sessions;  // Empty for a single-session campaign.
  Trajectory aligned;                  // The estimate in the ground truth's frame (ate's fit).
};

struct EvaluateResult {
  CampaignSummary summary;
  // In the order of TrajectoryNames(), whatever the input order.
  std::vector<TrajectoryEvaluation> trajectories;
};

// Parses "name=path" (name one of TrajectoryNames()); throws InputError otherwise.
std::pair<std::string, std::string> ParseNamedPath(const std::string& text);

// ATE, RPE and per-session errors of every estimate. Throws InputError for bad inputs (unknown
// or duplicate names, an empty ground truth, no pose matched to the ground truth).
EvaluateResult RunEvaluate(const EvaluateInputs& inputs, const EvaluateOptions& options);

// radioslam.metrics v1 of a result, with its provenance.
Json MetricsJson(const EvaluateResult& result, const EvaluateOptions& options,
                 const Provenance& provenance);

// The markdown table shaped like the paper's Table I, then one row per trajectory.
std::string TableMarkdown(const EvaluateResult& result, const EvaluateOptions& options);

// The overlay's tracks: the aligned estimates, in the result's order.
std::vector<OverlayTrack> OverlayTracks(const EvaluateResult& result);

}  // namespace rs
