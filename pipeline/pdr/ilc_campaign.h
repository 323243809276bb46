// One campaign from the ILC 2.0 traces of a floor: each trace's WiFi scans (device = trace),
// its PDR as odometry and its waypoints as ground truth, concatenated in time order.
//
// Odometry anchoring (IlcCampaignOptions::anchor). Each trace's PDR starts at the origin of the
// rotation vector's ENU frame with an absolute (compass) heading, so all traces share one
// orientation; only positions need placing:
//   "chain"           trace k starts where trace k-1's odometry ended, as if the walker had
//                     not moved in between. Uses no ground truth; the evaluation aligns the
//                     whole campaign with one rigid transform, so the ATE is fair, but the
//                     gaps between traces (often short, sometimes not) add error.
//   "first_waypoint"  trace k starts at its first waypoint, rotated into the floor frame by
//                     a single rotation fitted to all traces (Kabsch). Uses ground truth:
//                     only for judging PDR itself, not for SLAM.
// Ground truth: at each waypoint and each odometry time inside the trace's waypoint span,
// position interpolated linearly between waypoints, heading along the waypoint segment.
#pragma once

#include <string>
#include <vector>

#include "pipeline/io/campaign.h"
#include "pipeline/io/ilc20.h"
#include "pipeline/io/parse.h"
#include "pipeline/pdr/pdr.h"

namespace rs {

// Options of the campaign assembly (config group parse.ilc20, beside the reader's
// wifi_max_age_s, pipeline/io/ilc20.h).
struct IlcCampaignOptions {
  // How each trace's odometry segment is placed (see the file comment):
  //   "chain": a trace starts where the previous trace's odometry ended (no ground truth);
  //   "first_waypoint": a trace starts at its first waypoint (uses one ground-truth
  //                     position per trace).
  std::string anchor = "chain";
  PdrOptions pdr;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// The parse stage's options (config section "parse"): the readers' (ParseOptions, used by the
// io and ros layers) and the ILC campaign assembly's, which the io layer cannot hold (it may
// not include pdr). Visited as one section: parse.ilc20 holds wifi_max_age_s, anchor, pdr.*.
struct ParseStageOptions {
  ParseOptions read;
  IlcCampaignOptions ilc20;

  void Visit(FieldVisitor& v);
  void Check() const;
};

// Position error of an estimate against waypoints after the best rigid 2D alignment.
struct PdrError {
  int num_poses = 0;
  double mean_m = 0.0;
  double rmse_m = 0.0;
  double max_m = 0.0;
  double length_m = 0.0;        // Path length of the estimate.
  double truth_length_m = 0.0;  // Path length of the waypoints.
};

// Error of one trace's odometry against its waypoints, each trace aligned on its own.
PdrError TracePdrError(const Trajectory& odometry, const std::vector<Waypoint>& waypoints);

struct IlcCampaign {
  Campaign campaign;
  std::vector<Trajectory> odometry_per_trace;  // Anchored segments, as in campaign.odometry.
  std::vector<PdrResult> pdr;                  // Raw PDR per trace (ENU frame, origin).
};

IlcCampaign BuildIlcCampaign(const std::vector<Ilc20Trace>& traces, const std::string& name,
                             const IlcCampaignOptions& options);

// Error of the whole campaign's odometry against every trace's waypoints after one rigid
// alignment of the campaign.
PdrError CampaignPdrError(const IlcCampaign& ilc, const std::vector<Ilc20Trace>& traces);

// The parse stage for format ilc20: reads the floor at `input`, builds the campaign and
// applies FinishCampaign.
Campaign LoadIlcCampaign(const std::string& input, const ParseStageOptions& options,
                         ParseCounts* counts = nullptr);

}  // namespace rs
