// rs-optimize: odometry + constraint files -> optimized pose graph trajectory.
#include <cstdio>

#include "pipeline/app/stage.h"
#include "pipeline/core/error.h"
#include "pipeline/graph/g2o.h"
#include "pipeline/graph/optimize.h"
#include "pipeline/io/formats.h"

int main(int argc, char** argv) {
  const rs::StageSpec spec{
      "rs-optimize",
      "Builds a pose graph (nodes at constraint times and subsampled odometry; odometry,\n"
      "SE2 and radio distance edges) and solves it with Ceres (Levenberg-Marquardt).\n"
      "Writes the trajectory at node times (JSON with the solver summary, TUM) and the graph\n"
      "with its initial estimates as g2o. --section optimize_lidar selects the Radio+LiDAR\n"
      "options (same keys).",
      "optimize",
      {{"odometry", "odometry trajectory JSON"},
       {"constraints", "constraints JSON (repeatable)", false, false, true},
       {"initial", "initial trajectory JSON (default: odometry)", false},
       {"section", "config section: optimize (default) or optimize_lidar", false},
       {"out", "optimized trajectory JSON", true, true},
       {"out-tum", "optimized trajectory TUM", false, true},
       {"out-g2o", "pose graph (initial estimates) in g2o format", false, true}}};
  return rs::RunStage(spec, argc, argv, [&](const rs::Args& args) {
    const std::string section = args.Has("section") ? args.Get("section") : "optimize";
    if (section != "optimize" && section != "optimize_lidar") {
      throw rs::InputError("--section", 0, "must be optimize or optimize_lidar");
    }
    rs::OptimizeOptions options =
        section == "optimize" ? rs::LoadOptions<rs::OptimizeOptions>(args.config(), section)
                              : rs::LoadOptions<rs::OptimizeLidarOptions>(args.config(), section);
    const std::vector<std::string> constraints = args.GetAll("constraints");
    const rs::OptimizeResult result =
        rs::RunOptimize(args.Get("odometry"), constraints, args.Get("initial"), options);
    std::vector<std::string> inputs = {args.Get("odometry")};
    inputs.insert(inputs.end(), constraints.begin(), constraints.end());
    if (args.Has("initial")) inputs.push_back(args.Get("initial"));
    rs::Provenance provenance = rs::StageProvenance(spec, args, options, inputs);
    provenance.extra_json.emplace_back("optimization", rs::OptimizeSummaryJson(result));
    rs::WriteTrajectoryJson(args.Get("out"), result.trajectory, provenance);
    if (args.Has("out-tum")) rs::WriteTrajectoryTum(args.Get("out-tum"), result.trajectory);
    if (args.Has("out-g2o")) rs::WriteG2o(args.Get("out-g2o"), result.initial_graph);
    std::fprintf(
        stderr, "rs-optimize: %d nodes, %d edges, cost %.6g -> %.6g in %d iterations (%s)\n",
        result.summary.num_nodes, result.summary.num_edges, result.summary.initial_cost,
        result.summary.final_cost, result.summary.iterations, result.summary.termination.c_str());
  });
}
