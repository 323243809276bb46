# Smartphone traces of the Indoor Location Competition 2.0 (one floor of one site):
# real WiFi, pedestrian dead reckoning as odometry, waypoints as ground truth.
#   make run CAMPAIGN=../shared/datasets/ilc20-site1-F1 CONFIG=configs/ilc20.yaml LIDAR=0
parse:
  format: ilc20
radio_loops:
  min_similarity: 0.85
optimize:
  # The traces' PDR headings are compass-referenced (pipeline/pdr/ilc_campaign.h): sessions
  # share one heading frame, placement estimates their positions only.
  placement:
    model: translation
evaluate:
  align: se2
