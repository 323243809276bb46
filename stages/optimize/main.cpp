// rs-optimize: odometry + constraint files -> optimized pose graph trajectory; or, with --g2o,
// a standard g2o pose graph -> the optimized g2o graph.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/graph/g2o.h"
#include "pipeline/graph/optimize.h"
#include "pipeline/io/formats.h"

namespace {

void Require(const rs::Args& args, const char* flag, const char* mode) {
  if (!args.Has(flag)) {
    throw rs::InputError(std::string("--") + flag, 0, std::string("required ") + mode);
  }
}

void Warn(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    std::fprintf(stderr, "rs-optimize: warning: %s\n", w.c_str());
}

// --g2o FILE --out-g2o OUT: a standard g2o graph solved and written back.
rs::OptimizeResult SolveG2o(const rs::StageSpec& spec, const rs::Args& args,
                            rs::OptimizeOptions& options) {
  Require(args, "out-g2o", "with --g2o");
  for (const char* f :
       {"odometry", "constraints", "initial", "out-g2o-optimized", "out-closures"}) {
    if (args.Has(f)) throw rs::InputError(std::string("--") + f, 0, "not allowed with --g2o");
  }
  rs::OptimizeResult result = rs::RunOptimizeG2o(rs::ReadG2o(args.Get("g2o")), options);
  const std::string failure = rs::OptimizeFailure(result);
  if (!failure.empty()) throw std::runtime_error("optimization failed: " + failure);
  Warn(result.warnings);
  rs::Provenance provenance = rs::StageProvenance(spec, args, options, {args.Get("g2o")});
  const std::string summary = rs::OptimizeSummaryJson(result);
  provenance.extra_json.emplace_back("optimization", summary);
  if (args.Has("out")) rs::WriteTrajectoryJson(args.Get("out"), result.trajectory, provenance);
  if (args.Has("out-tum")) rs::WriteTrajectoryTum(args.Get("out-tum"), result.trajectory);
  rs::WriteG2o(args.Get("out-g2o"), result.solved_graph, rs::G2oIds::kTimes,
               "optimized by rs-optimize from " + args.Get("g2o") + "\noptimization " + summary);
  return result;
}

// --odometry, every --constraints file and the optional --initial.
rs::OptimizeInputs ReadInputs(const rs::Args& args) {
  rs::OptimizeInputs in;
  in.odometry_source = args.Get("odometry");
  in.odometry = rs::ReadTrajectory(in.odometry_source, &in.segment_starts_s, &in.session_names);
  for (const std::string& p : args.GetAll("constraints")) {
    in.constraints.push_back({p, rs::ReadConstraintsJson(p)});
  }
  if (!args.Get("initial").empty()) {
    in.initial_source = args.Get("initial");
    in.initial = rs::ReadTrajectoryJson(in.initial_source);
  }
  return in;
}

// Odometry + constraint files: the pose graph built, solved and written.
rs::OptimizeResult SolveCampaign(const rs::StageSpec& spec, const rs::Args& args,
                                 rs::OptimizeOptions& options) {
  Require(args, "odometry", "without --g2o");
  Require(args, "out", "without --g2o");
  std::vector<rs::Constraint> used;
  rs::OptimizeResult result = rs::RunOptimize(ReadInputs(args), options, &used);
  const std::string failure = rs::OptimizeFailure(result);
  if (!failure.empty()) throw std::runtime_error("optimization failed: " + failure);
  Warn(result.warnings);
  rs::Provenance provenance =
      rs::StageProvenance(spec, args, options, rs::StageInputFiles(spec, args));
  const std::string summary = rs::OptimizeSummaryJson(result);
  provenance.extra_json.emplace_back("optimization", summary);
  // The trajectory keeps the odometry's sessions (each pose labelled by time).
  rs::WriteTrajectoryJson(args.Get("out"), result.trajectory, provenance,
                          result.trajectory_session_starts_s, result.trajectory_session_names);
  if (args.Has("out-tum")) rs::WriteTrajectoryTum(args.Get("out-tum"), result.trajectory);
  if (args.Has("out-g2o")) rs::WriteG2o(args.Get("out-g2o"), result.initial_graph);
  if (args.Has("out-g2o-optimized")) {
    rs::WriteG2o(args.Get("out-g2o-optimized"), result.solved_graph, rs::G2oIds::kNodeIndex,
                 "optimized estimates; optimization " + summary);
  }
  if (args.Has("out-closures")) {
    rs::WriteConstraintsJson(args.Get("out-closures"),
                             rs::ClosureDecisions(result, used, options.distance_epsilon_m),
                             provenance);
  }
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-optimize",
      "Builds a pose graph (nodes at constraint times and subsampled odometry; odometry,\n"
      "SE2 and radio distance edges) and solves it with Ceres (orientation-first initial guess\n"
      "when it is better, Levenberg-Marquardt; dog-leg after its cap if fallback_iterations;\n"
      "a cap is a warning; steps by sparse Cholesky, or with linear_solver cgnr_chain by\n"
      "conjugate gradients preconditioned by the odometry chain's factor). Writes the\n"
      "trajectory at node times and at the odometry poses between them (the odometry moved by\n"
      "the nodes' corrections, interpolated; JSON with the solver summary, TUM), the graph with\n"
      "its initial estimates and the optimized graph as g2o. --section optimize_lidar selects the\n"
      "Radio+LiDAR options, --section optimize_fused those of the fused WiFi+LTE graph (same\n"
      "keys). Families with a 'gnc' loss are re-weighted by graduated\n"
      "non-convexity (truncated least squares); --out-closures lists every input constraint\n"
      "with its final weight and residual. Exits 1 and writes nothing when Ceres fails or a\n"
      "cost or pose is not finite. With --g2o FILE it solves a standard g2o graph instead\n"
      "and writes the optimized graph to --out-g2o (original vertex ids; robust losses only for\n"
      "entries naming the families g2o / g2o-distance).",
      "optimize",
      {{"odometry", "odometry trajectory, odometry.bin or JSON (not with --g2o)", false},
       {"constraints", "constraints JSON (repeatable)", false, false, true},
       {"initial", "initial trajectory JSON (default: odometry)", false},
       {"g2o", "solve this g2o pose graph instead of odometry + constraints", false},
       rs::ValueFlag("section", "SECTION",
                     "config section: optimize (default), optimize_fused or optimize_lidar"),
       {"out", "optimized trajectory JSON (required without --g2o)", false, true},
       {"out-tum", "optimized trajectory TUM", false, true},
       {"out-g2o", "pose graph in g2o: initial estimates; with --g2o the optimized graph", false,
        true},
       {"out-g2o-optimized", "pose graph with the optimized estimates in g2o", false, true},
       {"out-closures",
        "constraints JSON: the input constraints with robust_weight and whitened_residual", false,
        true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    const std::string section = args.Has("section") ? args.Get("section") : "optimize";
    if (section != "optimize" && section != "optimize_fused" && section != "optimize_lidar") {
      throw rs::InputError("--section", 0, "must be optimize, optimize_fused or optimize_lidar");
    }
    rs::OptimizeOptions options;
    if (section == "optimize")
      options = rs::LoadOptions<rs::OptimizeOptions>(args.config(), section);
    if (section == "optimize_fused") {
      options = rs::LoadOptions<rs::OptimizeFusedOptions>(args.config(), section);
    }
    if (section == "optimize_lidar") {
      options = rs::LoadOptions<rs::OptimizeLidarOptions>(args.config(), section);
    }
    const rs::OptimizeResult result =
        args.Has("g2o") ? SolveG2o(spec, args, options) : SolveCampaign(spec, args, options);
    Warn(result.summary.warnings);
    std::fprintf(stderr,
                 "rs-optimize: %d nodes, %d edges, cost %.6g -> %.6g in %d iterations (%s, %s "
                 "initial estimate, %s)\n",
                 result.summary.num_nodes, result.summary.num_edges, result.summary.initial_cost,
                 result.summary.final_cost, result.summary.iterations,
                 result.summary.strategy.c_str(), result.summary.initialization.c_str(),
                 result.summary.termination.c_str());
  });
}
