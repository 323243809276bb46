# `make scale` (scripts/scale.sh): WiFi Radio SLAM only, so that the simulator and the parser
# spend no time on LiDAR and LTE. Defaults of every section not listed.
simulate:
  lidar: false
  lte: false
  threads: 2   # both cores for the radio scans (identical output on any number of threads)
