# The wheeled robot's WiFi runs (../shared/datasets/robot-wifi-miyagusuku): real wheel odometry
# and WiFi, laser-localization poses as reference. The odometry starts at the origin of its
# own frame, so errors are after an SE2 alignment.
#   make run CAMPAIGN=../shared/datasets/robot-wifi-miyagusuku/b14test1 \
#     CONFIG=configs/robot-wifi.yaml LIDAR=0 TECHS=wifi
#   make run CAMPAIGNS="$(echo ../shared/datasets/robot-wifi-miyagusuku/b14test{1,2,3})" \
#     CONFIG=configs/robot-wifi.yaml LIDAR=0 TECHS=wifi OUT=out/b14-merged
evaluate:
  align: se2
