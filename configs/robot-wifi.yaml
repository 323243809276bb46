# The wheeled robot's WiFi runs (../shared/datasets/robot-wifi-miyagusuku): real wheel odometry
# and WiFi, laser-localization poses as reference. The odometry starts at the origin of its
# own frame, so errors are after an SE2 alignment.
#   make run CAMPAIGN=../shared/datasets/robot-wifi-miyagusuku/b14test1 \
#     CONFIG=configs/robot-wifi.yaml LIDAR=0 TECHS=wifi
#   make run CAMPAIGNS="$(echo ../shared/datasets/robot-wifi-miyagusuku/b14test{1,2,3})" \
#     CONFIG=configs/robot-wifi.yaml LIDAR=0 TECHS=wifi OUT=out/b14-merged
evaluate:
  align: se2
# The runs are 96-142 m long (campaign.json), so the paper's 100 m separation (set for long
# routes) leaves no closure within b14test2 and b14test3: their WiFi SLAM is their odometry.
# 30 m, about a quarter of the shortest run and beyond the model's 25 m training band
# (train.max_path_separation_m), keeps closures from being neighbours along the path. Judged
# on all three runs, alone and merged (make results: docs/results.md, the robot's runs).
radio_loops:
  min_travel_m: 30
