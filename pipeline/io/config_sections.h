// Every section a config file may hold, listed once. RS_CONFIG_SECTIONS(X, L) expands
// X(name, options type, summary) for each section and L(...) for those of the LiDAR stages
// (built only with RADIOSLAM_WITH_LIDAR). The io layer takes the names (an unknown section is
// an error) and never the types; the registry (pipeline/app/registry.cc) binds each name to
// its options struct; the Makefile and rs-config get the list from the registry. The order is
// the order of configs/default.yaml.
#pragma once

#define RS_CONFIG_SECTIONS(X, L)                                                          \
  X(simulate, SimulateOptions, "rs-simulate: campaign simulator")                         \
  X(synthesize, SynthesizeOptions,                                                        \
    "rs-synthesize: simulated odometry / radio on a real campaign's ground truth")        \
  X(parse, ParseStageOptions, "rs-parse: campaign logs -> intermediate files")            \
  X(train, radio::TrainOptions, "rs-train: self-trained distance model (per technology)") \
  X(radio_loops, radio::RadioLoopOptions, "rs-radio-loops: radio loop closures")          \
  X(optimize, OptimizeOptions, "rs-optimize: Radio SLAM pose graph")                      \
  X(optimize_fused, OptimizeFusedOptions,                                                 \
    "rs-optimize --section optimize_fused: the fused WiFi+LTE graph from WiFi SLAM")      \
  X(radio_map, radio::RadioMapOptions, "rs-radio-map: fingerprints at optimized poses")   \
  L(lidar_odometry, LidarOdometryOptions,                                                 \
    "rs-lidar-odometry: scan preparation, keyframes, consecutive ICP")                    \
  L(lidar_loops, LidarLoopsOptions,                                                       \
    "rs-lidar-loops: LiDAR loop closures seeded by the Radio SLAM trajectory")            \
  X(optimize_lidar, OptimizeLidarOptions,                                                 \
    "rs-optimize --section optimize_lidar: the Radio+LiDAR pose graph")                   \
  L(rasterize, RasterizeOptions, "rs-rasterize: occupancy grid and point cloud")          \
  X(evaluate, EvaluateOptions, "rs-evaluate: trajectory errors against ground truth")     \
  X(inject_outliers, InjectOutliersOptions,                                               \
    "rs-inject-outliers: labelled false closures for robustness experiments (evaluation)")
