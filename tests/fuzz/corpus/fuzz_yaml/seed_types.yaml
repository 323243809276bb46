parse:
  lidar_stride: 2
  min_rss_dbm: -90.5
  radio_csv: {wifi_files: [a.csv, b.csv], clock_offsets: ['p=0.5']}
  rosbag: {robot_from_laser: [0.1, 0, 0]}
n: 1
i: 2
s: x
