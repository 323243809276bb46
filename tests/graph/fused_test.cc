// The fused WiFi+LTE graph (section optimize_fused, issue 9): the constraint filters it
// relies on (drop_rejected, within_sources) and, on the project's small world, the two-stage
// solve from WiFi SLAM against WiFi SLAM alone.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../io/test_util.h"
#include "pipeline/core/error.h"
#include "pipeline/graph/fused.h"
#include "pipeline/graph/optimize.h"
#include "pipeline/radio/loops.h"
#include "pipeline/sim/simulate.h"

namespace rs {
namespace {

// A straight 20 m odometry at 1 m/s along x.
Trajectory Line() {
  Trajectory t;
  for (int k = 0; k <= 20; ++k) t.push_back({double(k), Se2(double(k), 0.0, 0.0)});
  return t;
}

Constraint Closure(const std::string& source, double t_i, double t_j, double d_m,
                   std::vector<std::pair<std::string, double>> attributes) {
  Constraint c;
  c.type = Constraint::Type::kDistance;
  c.source = source;
  c.t_i_s = t_i;
  c.t_j_s = t_j;
  c.distance_m = d_m;
  c.sigma_m = 1.0;
  c.attributes = std::move(attributes);
  return c;
}

OptimizeInputs LineInputs(std::vector<Constraint> constraints) {
  OptimizeInputs in;
  in.odometry = Line();
  in.odometry_source = "odometry.json";
  in.constraints = {{"closures.json", std::move(constraints)}};
  return in;
}

// drop_rejected leaves out a closure an earlier solve rejected (robust_weight < 0.5) and keeps
// the kept one; within_sources turns the LTE closure into the bound at its model_quantile_m.
TEST(FusedGraph, CarriesDecisionsAndTakesLteAsBounds) {
  const std::vector<Constraint> input = {Closure("wifi", 2, 12, 10.0, {{"robust_weight", 1.0}}),
                                         Closure("wifi", 3, 18, 2.0, {{"robust_weight", 0.0}}),
                                         Closure("lte", 5, 16, 4.0, {{"model_quantile_m", 11.5}})};
  OptimizeFusedOptions options;
  std::vector<Constraint> used;
  const OptimizeResult r = RunOptimize(LineInputs(input), options, &used);
  ASSERT_EQ(used.size(), 2u);
  EXPECT_EQ(r.build.num_distance_edges, 2);
  int lte = 0;
  for (const GraphEdge& e : r.initial_graph.edges) {
    if (e.family != "lte") continue;
    ++lte;
    EXPECT_EQ(e.form, DistanceForm::kWithin);
    EXPECT_DOUBLE_EQ(e.distance_m, 11.5);
  }
  EXPECT_EQ(lte, 1);
  // The 11 m apart LTE poses are inside the 11.5 m bound: no cost, kept by TLS at 1 sigma.
  ASSERT_EQ(r.robust.families.size(), 1u);
  EXPECT_EQ(r.robust.families[0].family, "lte");
  EXPECT_EQ(r.robust.families[0].num_kept, 1);
  // The decisions file holds one robust_weight per closure: this solve's, not the input's.
  for (const Constraint& c : ClosureDecisions(r, used, options.distance_epsilon_m)) {
    int n = 0;
    for (const auto& a : c.attributes) n += a.first == "robust_weight";
    EXPECT_EQ(n, 1);
  }
  // The plain optimize section takes every closure as written.
  used.clear();
  const OptimizeResult plain = RunOptimize(LineInputs(input), OptimizeOptions(), &used);
  EXPECT_EQ(plain.build.num_distance_edges, 3);
  for (const GraphEdge& e : plain.initial_graph.edges) EXPECT_EQ(e.form, DistanceForm::kGaussian);
}

// An LTE closure is tied when a kept WiFi closure joins the same two places: both ends within
// tie_window_m (3 m) along the path, in either order; a rejected WiFi closure ties nothing.
TEST(FusedGraph, LeavesOutLteWhereWifiTiesThePlaces) {
  const std::vector<Constraint> input = {
      Closure("wifi", 2, 12, 10.0, {{"robust_weight", 1.0}}),
      Closure("wifi", 5, 18, 13.0, {{"robust_weight", 0.0}}),
      Closure("lte", 4.5, 14.5, 4.0, {{"model_quantile_m", 11.5}}),  // tied: 2.5 m, 2.5 m
      Closure("lte", 13, 3, 4.0, {{"model_quantile_m", 11.5}}),      // tied, ends swapped
      Closure("lte", 2, 16, 4.0, {{"model_quantile_m", 11.5}}),      // 4 m from the tie's end
      Closure("lte", 5, 18, 4.0, {{"model_quantile_m", 11.5}})};     // only the rejected one
  const OptimizeInputs in = LineInputs(input);
  const std::vector<bool> tied = TiedClosures(in.constraints, in.odometry, {}, {"lte"}, 3.0);
  EXPECT_EQ(tied, (std::vector<bool>{false, false, true, true, false, false}));
  // With a 4 m window the third LTE closure is tied too; with no tied sources none is.
  EXPECT_TRUE(TiedClosures(in.constraints, in.odometry, {}, {"lte"}, 4.0)[4]);
  EXPECT_EQ(TiedClosures(in.constraints, in.odometry, {}, {}, 3.0), std::vector<bool>(6, false));
  // A session starting at t 4.2 s puts the WiFi closure's first end (t 2) and the first LTE
  // closure's (t 4.5) in different sessions: not the same place, whatever the travel says. The
  // swapped one (t 3) stays tied.
  EXPECT_EQ(TiedClosures(in.constraints, in.odometry, {4.2}, {"lte"}, 3.0),
            (std::vector<bool>{false, false, false, true, false, false}));
  // The fused section leaves the two tied ones out (and the rejected WiFi closure).
  std::vector<Constraint> used;
  const OptimizeResult r = RunOptimize(in, OptimizeFusedOptions(), &used);
  EXPECT_EQ(r.num_tied_dropped, 2);
  EXPECT_EQ(used.size(), 3u);
  EXPECT_EQ(r.build.num_distance_edges, 3);
}

TEST(FusedGraph, MissingQuantileIsAnInputError) {
  const std::vector<Constraint> input = {Closure("lte", 5, 15, 4.0, {{"similarity", 0.9}})};
  try {
    RunOptimize(LineInputs(input), OptimizeFusedOptions());
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("closures.json"), std::string::npos) << what;
    EXPECT_NE(what.find("constraints[0].attributes.model_quantile_m"), std::string::npos) << what;
  }
}

// Position rmse against the truth at the estimate's times (no alignment, as rs-evaluate).
double Rmse(const Trajectory& estimate, const Trajectory& truth) {
  double sum = 0.0;
  int n = 0;
  for (const StampedPose& p : estimate) {
    const auto t = InterpolateAt(truth, p.t_s);
    if (!t) continue;
    sum += (p.world_from_robot.translation() - t->translation()).squaredNorm();
    ++n;
  }
  return std::sqrt(sum / std::max(n, 1));
}

std::vector<Constraint> Loops(const Campaign& c, Technology tech) {
  const radio::RadioModel model =
      radio::TrainRadioModel(c.radio, c.odometry, tech, radio::TrainOptions(), "sim");
  const radio::FingerprintSet set = radio::BuildFingerprints(c.radio, tech, model.fingerprint);
  return radio::DetectRadioLoops(set, c.odometry, model, radio::RadioLoopOptions(), nullptr);
}

// The small world (seed 1, as `make run`): WiFi SLAM, then the fused graph from its
// trajectory and decisions with the LTE closures. The fused trajectory must not be worse
// than WiFi SLAM (issue 9 deliverable 5).
TEST(FusedGraph, SmallWorldNoWorseThanWifi) {
  const World world = LoadWorld(RS_SOURCE_DIR "/data/worlds/small.yaml");
  SimulateOptions sim;
  sim.lidar = false;
  const Campaign campaign = Simulate(world, sim);
  const std::string dir = TestDir();
  OptimizeInputs wifi_in;
  wifi_in.odometry = campaign.odometry;
  wifi_in.odometry_source = dir + "/odometry.json";
  wifi_in.constraints = {{dir + "/loops_wifi.json", Loops(campaign, Technology::kWifi)}};
  std::vector<Constraint> wifi_used;
  const OptimizeResult wifi = RunOptimize(wifi_in, OptimizeOptions(), &wifi_used);
  OptimizeInputs fused_in = wifi_in;
  fused_in.constraints = {{dir + "/closures_wifi.json",
                           ClosureDecisions(wifi, wifi_used, OptimizeOptions().distance_epsilon_m)},
                          {dir + "/loops_lte.json", Loops(campaign, Technology::kLte)}};
  fused_in.initial = wifi.trajectory;
  fused_in.initial_source = dir + "/traj_wifi.json";
  const OptimizeResult fused = RunOptimize(fused_in, OptimizeFusedOptions());
  const double odometry_m = Rmse(campaign.odometry, campaign.ground_truth);
  const double wifi_m = Rmse(wifi.trajectory, campaign.ground_truth);
  const double fused_m = Rmse(fused.trajectory, campaign.ground_truth);
  std::printf("small world ATE rmse: odometry %.3f m, WiFi %.3f m, fused WiFi+LTE %.3f m\n",
              odometry_m, wifi_m, fused_m);
  RecordProperty("wifi_rmse_m", std::to_string(wifi_m));
  RecordProperty("fused_rmse_m", std::to_string(fused_m));
  ASSERT_EQ(fused.robust.families.size(), 1u);
  EXPECT_GT(fused.robust.families[0].num_kept, 10);     // LTE takes part ...
  EXPECT_GT(fused.robust.families[0].num_rejected, 0);  // ... and TLS rejects some.
  EXPECT_LE(fused_m, wifi_m);
  EXPECT_LT(wifi_m, 0.6 * odometry_m);  // The radio closures correct the odometry.
}

}  // namespace
}  // namespace rs
