// The evaluate stage's library entry: trajectories vs ground truth -> metrics.json
// (radioslam.metrics v1), a markdown table shaped like the paper's Table I, and an overlay PNG.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "pipeline/core/options.h"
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

struct EvaluateInputs {
  std::string ground_truth_path;      // radioslam.trajectory JSON
  std::string campaign_summary_path;  // radioslam.campaign_summary JSON (rs-parse)
  std::vector<std::pair<std::string, std::string>> trajectories;  // name, path
  std::string walls_path;                                         // walls.csv, optional ("")
};

struct EvaluateOutputs {
  std::string metrics_path, table_path, plot_path;  // "" = not written
  std::string session_plot_path;  // the final estimate coloured by session; "" = not written
};

// Parses "name=path" (name one of TrajectoryNames()); throws InputError otherwise.
std::pair<std::string, std::string> ParseNamedPath(const std::string& text);

// Computes the metrics and writes the outputs. Throws InputError for bad inputs (unknown or
// duplicate names, missing summary keys, no poses matched to the ground truth).
void RunEvaluate(const EvaluateInputs& inputs, const EvaluateOptions& options,
                 const Provenance& provenance, const EvaluateOutputs& outputs);

}  // namespace rs
