# CARMEN corrected logs (../shared/datasets/carmen-corrected/*.log.gz): real LiDAR and
# scan-matched poses (the ground truth), no raw odometry, no radio. rs-parse with this config
# turns a log into intermediate files; rs-synthesize then adds simulated wheel odometry and
# WiFi/LTE scans along the ground truth (data/worlds/carmen-intel-radio.yaml), giving a native
# campaign the default pipeline runs on:
#   rs-parse --campaign intel-corrected.log.gz --config configs/carmen.yaml --out /tmp/intel/parsed
#   rs-synthesize --parsed-in /tmp/intel/parsed --radio-world data/worlds/carmen-intel-radio.yaml \
#     --out /tmp/intel/campaign
#   make pipeline CAMPAIGN=/tmp/intel/campaign OUT=/tmp/intel/out
parse:
  format: carmen
  carmen:
    # intel-corrected marks "no return" with 81.83 m, aces-corrected with 50 m.
    range_max_m: 49.9
    odometry: odom
    ground_truth: laser
