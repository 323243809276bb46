# The paper's Radio SLAM settings (Liu et al.): offset features (dBm + 100), loop closures
# above similarity 0.7 and more than 100 m of travel apart, no thinning. On the simulated
# sample worlds these admit many wrong closures (see docs/results.md); the defaults in
# default.yaml are tuned instead. Use: make run CONFIG=configs/paper.yaml
# Departures from the paper that remain here (defaults of every section not listed):
# - the back-end rejects closures by GNC-TLS (optimize.robust_losses "wifi:gnc:3"; the paper
#   uses plain Levenberg-Marquardt), and admits them by graduated admission in similarity
#   bands of the model's bin width, 0.05 (optimize.gnc.admission_step): GNC on the closures
#   above 0.95 first, each lower band decided once at the estimate of the bands above. Below
#   0.9 most accepted closures are false and consistent with each other (they come in runs
#   along both passes), so all at once they outvote the true ones;
# - closures whose ends share a 10 m x 10 m cell of (travel at one end, travel at the other)
#   are merged into one with their combined information (radio_loops.merge.cell_m; no closure
#   is dropped, the least-squares weight of each place pair is kept). Without it the building
#   world's closures make one GNC solve take minutes (docs/results.md: counts before and after
#   merging);
# - the distance model is trained on pairs less than max_path_separation_m apart along the
#   odometry, and the pose graph has nodes at closure times plus odometry subsampled every
#   optimize.graph.node_spacing_m (1 m here, with a node at every closure end).
# Many false closures remain: trained on pairs < 15 m apart, the model cannot see the far
# pairs that pass 0.7 (docs/results.md gives the accepted closures' true distances).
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
  max_model_sigma_m: 0  # no model-spread gate (radio_loops.max_model_sigma_m; not in the paper)
  merge:
    cell_m: 10
optimize:
  graph:
    distance_ends: nodes  # a node at every closure end, as in the paper (default: anchored)
    node_spacing_m: 1
  gnc:
    admission_step: 0.05
