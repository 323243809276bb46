// One campaign from the ILC 2.0 traces of a floor: each trace's WiFi scans (device = trace),
// its PDR as odometry and its waypoints as ground truth, concatenated in time order.
//
// Odometry anchoring (Ilc20Options::anchor). Each trace's PDR starts at the origin of the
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
                             const Ilc20Options& options);

// Error of the whole campaign's odometry against every trace's waypoints after one rigid
// alignment of the campaign.
PdrError CampaignPdrError(const IlcCampaign& ilc, const std::vector<Ilc20Trace>& traces);

// The parse stage for format ilc20: reads the floor at `input`, builds the campaign and
// applies FinishCampaign.
Campaign LoadIlcCampaign(const std::string& input, const ParseOptions& options,
                         ParseCounts* counts = nullptr);

}  // namespace rs
