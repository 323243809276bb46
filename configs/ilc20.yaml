# Smartphone traces of the Indoor Location Competition 2.0 (one floor of one site):
# real WiFi, pedestrian dead reckoning as odometry, waypoints as ground truth.
#   make run CAMPAIGN=../shared/datasets/ilc20-site1-F1 CONFIG=configs/ilc20.yaml LIDAR=0
parse:
  format: ilc20
radio_loops:
  min_similarity: 0.85
  # Sessions (traces) linked as before issue 10's placement: on this floor the closures at
  # s > 0.85 leave most traces in small unconnected components, and the joint solve under
  # the Gaussian distance likelihood spoils the placed ones (docs/results.md, the ILC
  # session placement study of scripts/ilc-placement.sh; the unplaced traces keep their
  # odometry guess, so with session_link none the campaign ends worse than with the gaps).
  min_travel_scope: campaign
optimize:
  graph:
    session_link: gap
  # The traces' PDR headings are compass-referenced (pipeline/pdr/ilc_campaign.h): sessions
  # share one heading frame, placement (session_link none) estimates their positions only.
  placement:
    model: translation
evaluate:
  align: se2
