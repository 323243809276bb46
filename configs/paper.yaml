# The paper's Radio SLAM settings (Liu et al.): offset features (dBm + 100), loop closures
# above similarity 0.7 and more than 100 m of travel apart, no thinning. On the simulated
# sample worlds these admit many wrong closures (see docs/results.md); the defaults in
# default.yaml are tuned instead. Use: make run CONFIG=configs/paper.yaml
train:
  max_path_separation_m: 15
  fingerprint:
    transform: offset
    offset_dbm: 100
radio_loops:
  min_travel_m: 100
  min_similarity: 0.7
  thin_cluster_m: 0
  max_per_node: 0
