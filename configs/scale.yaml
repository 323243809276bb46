# `make scale` (scripts/scale.sh): WiFi Radio SLAM only, so that the simulator and the parser
# spend no time on LiDAR and LTE. Defaults of every section not listed.
simulate:
  lidar: false
  lte: false
  threads: 2   # both cores for the radio scans (identical output on any number of threads)
# The pose graph with nodes every 3 m of path (radio closure ends anchored to them, the default
# layout): at the route driven 4 times rs-optimize takes 16 s of CPU against 31 s at the
# default 1 m (issue 15, by hand); it costs +3.6 % mean ATE on the split building, so it is
# not the default (pipeline/graph/optimize.h).
optimize:
  graph:
    node_spacing_m: 3
