# `make scale` (scripts/scale.sh): WiFi Radio SLAM only, so that the simulator and the parser
# spend no time on LiDAR and LTE. Defaults of every section not listed.
simulate:
  lidar: false
  lte: false
  threads: 2   # both cores for the radio scans (identical output on any number of threads)
# The pose graph with nodes every 3 m of path (radio closure ends anchored to them, the default
# layout): about half the nodes of the default 1 m, so a faster solve at scale; it moved the
# split building's result when tried, so it is not the default (pipeline/graph/optimize.h).
optimize:
  graph:
    node_spacing_m: 3
