# ROS bags (ROS 1 .bag; ROS 2 bag directories with metadata.yaml and .db3 or .mcap storage).
# rs-parse takes odometry from nav_msgs/Odometry on /odom, or, when the bag has no such topic,
# from the odom -> base_link transforms on /tf; the laser mount from /tf_static; LaserScan or
# MultiEchoLaserScan on /scan. Radio CSV logs beside the bag (or inside the bag directory)
# are listed under radio_csv. A topic the bag lacks is an error (exit 2) that lists the
# bag's topics and types. Example (README, "ROS bags"):
#   rs-parse --campaign recording/ --config configs/rosbag.yaml --out out/recording/parsed
parse:
  format: rosbag
  rosbag:
    odometry_topic: /odom
    odometry_source: auto
    scan_topic: /scan
    ground_truth_topic: ""
    base_frame: ""
    odom_frame: odom
    tf_topic: /tf
    tf_static_topic: /tf_static
    laser_mount: auto
    robot_from_laser: [0.0, 0.0, 0.0]
    multi_echo: first
    time_source: header
  radio_csv:
    wifi_files: []
