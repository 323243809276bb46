# radioslam world description (read by rs-simulate --world). All lengths in metres, angles in
# radians unless the key says _deg, powers in dBm, losses in dB. Unknown keys are errors.
#
# name: <string>                          campaign name (required)
# walls:                                  floor plan (also written to walls.csv)
#   attenuation_db: 5                     default WiFi loss of one wall crossing
#   door_width_m: 1.0                     default door width
#   items:                                list; each item has exactly one shape key:
#     - segment: [x0, y0, x1, y1]
#     - rect: [x0, y0, x1, y1]            closed rectangle (4 walls)
#     - polyline: [[x, y], ...]           open chain   | polygon: [[x, y], ...] closed chain
#     - pillar: [cx, cy, size]            square column
#     - pillars: {start: [x, y], step: [dx, dy], count: N, size_m: 0.4}   a row of columns
#     - rooms: {rect: [x0, y0, x1, y1], axis: x|y, count: N, doors: none|south|north|west|east,
#               door_offset_m: 0, door_width_m: <walls.door_width_m>}
#               the rectangle split evenly into N rooms along axis, one door per room
#       attenuation_db: <walls.attenuation_db>   optional per-item override
#   doors: [[x, y], [x, y, width_m], ...] gaps cut into every wall within 0.15 m of the point
# places: {NAME: [x, y], ...}             named points for route.waypoints
# route:
#   speed_m_s: 0.4, turn_radius_m: 0.5 (corner arcs), turn_rate_rad_s: 0.5 (in-place turns),
#   max_arc_turn_rad: 2.0 (sharper corners rotate in place), rate_hz: 10 (ground truth and
#   odometry), clearance_m: 0.25 (every leg must stay this far from every wall)
#   waypoints: [NAME or [x, y], ...]      driven in order (>= 2)
# odometry:                               differential drive wheel odometry
#   wheel_base_m: 0.5, left_scale: 1.0, right_scale: 1.0 (encoder / true distance),
#   wheel_noise_m_per_sqrt_m: 0.005, heading_bias_rad_s: 0 (gyro-like),
#   heading_bias_walk_rad_s_per_sqrt_s: 0, heading_noise_rad_per_sqrt_s: 0
# wifi:     RSS = p0 - 10 n log10(d) - min(max_wall_loss_db, wall_attenuation_scale * sum walls)
#                 - penetration_loss_db + shadowing(x) + device bias + N(0, noise_sigma_db^2)
#   p0_dbm: -40, path_loss_exponent: 2.5, shadowing_sigma_db: 4, shadowing_decorrelation_m: 6,
#   noise_sigma_db: 2, threshold_dbm: -95, miss_probability: 0.03, miss_ramp_db: 6 (misses
#   rise quadratically to 1 at the threshold), max_wall_loss_db: 30, wall_attenuation_scale: 1,
#   penetration_loss_db: 0
#   devices: [{name, period_s: 2, jitter_s: 0.3, offset_s: 0, bias_db: 0}, ...]
#   aps: [{id: 0..65535 (BSSID 02:00:00:00:hh:ll), position: [x, y], p0_dbm,
#          path_loss_exponent, shadowing_sigma_db (defaults: the wifi values)}, ...]
# lte:      same model keys as wifi; defaults p0_dbm -10, path_loss_exponent 3.0,
#   shadowing_sigma_db 6, shadowing_decorrelation_m 10, noise_sigma_db 2.5, threshold_dbm -125,
#   wall_attenuation_scale 0.5, penetration_loss_db 12, max_wall_loss_db 20 (optional section)
#   devices: [{name, earfcn (the one band it scans), period_s, jitter_s, offset_s, bias_db}]
#   cells: [{pci: 0..503, position: [x, y], earfcns: [..] (one cell per band), p0_dbm,
#            path_loss_exponent, shadowing_sigma_db}]
# lidar:    rate_hz: 2, fov_deg: 270, beams: 1081, range_min_m: 0.06, range_max_m: 20,
#   range_noise_m: 0.02, dropout_probability: 0.01, robot_from_sensor: [0.2, 0, 0]
#
# small: a 32 m x 20 m office floor. Four rooms south and four north of a corridor ring, a
# two-room lab in the middle with doors to both corridors, a pillar hall at each end.
# Route: one loop of the ring, room visits, a figure through the lab, a second loop.
name: small
walls:
  attenuation_db: 5
  door_width_m: 1.0
  items:
    - rooms: {rect: [0, 0, 32, 5], axis: x, count: 4, doors: north}
      attenuation_db: 6
    - rooms: {rect: [0, 15, 32, 20], axis: x, count: 4, doors: south, door_offset_m: -1.5}
      attenuation_db: 6
    - rooms: {rect: [5, 7.5, 27, 12.5], axis: x, count: 2, doors: south}
    - segment: [0, 5, 0, 15]
      attenuation_db: 10
    - segment: [32, 5, 32, 15]
      attenuation_db: 10
    - pillar: [1.5, 10, 0.6]
    - pillar: [30.5, 10, 0.6]
    - rect: [6, 11.4, 8.5, 12.0]         # cabinets in the lab
      attenuation_db: 2
    - rect: [23, 8.0, 25.5, 9.2]         # lab bench
      attenuation_db: 2
    - rect: [1, 0.6, 2.2, 2.6]           # desks in the south rooms
      attenuation_db: 1
    - rect: [17.5, 2.5, 19.5, 4.0]
      attenuation_db: 1
    - rect: [29.5, 17.5, 31.5, 19.3]     # shelf in a north room
      attenuation_db: 1
  doors: [[10.5, 12.5], [21.5, 12.5]]
places:
  SW: [3.2, 6.25]
  SE: [28.8, 6.25]
  NE: [28.8, 13.75]
  NW: [3.2, 13.75]
  S1: [4, 6.25]
  S2: [12, 6.25]
  S4: [28, 6.25]
  N1: [2.5, 13.75]
  N3: [18.5, 13.75]
  LS1: [10.5, 6.25]
  LN1: [10.5, 13.75]
  LS2: [21.5, 6.25]
  LN2: [21.5, 13.75]
route:
  speed_m_s: 0.4
  waypoints: [SW, SE, NE, NW, SW,                                  # loop 1 (67 m)
              S1, [4, 2.5], [6, 2.5], [4, 2.5], S1,                # south room 1
              S2, [12, 2.5], [14.5, 3.2], [12, 2.5], S2,           # south room 2
              LS2, [21.5, 10], LN2, N3, [18.5, 17.5], [16.5, 17.5], [18.5, 17.5], N3,
              LN1, [10.5, 10], LS1, S2, S4, [28, 2.5], [26, 2.5], [28, 2.5], S4, SE,
              NE, [26.5, 13.75], [26.5, 17.5], [28.5, 17.5], [26.5, 17.5],
              [26.5, 13.75], NW, SW]
odometry:
  wheel_base_m: 0.5
  left_scale: 1.010
  right_scale: 1.0110
  wheel_noise_m_per_sqrt_m: 0.002
  heading_bias_rad_s: 0.0006
  heading_bias_walk_rad_s_per_sqrt_s: 0.000003
  heading_noise_rad_per_sqrt_s: 0.001
wifi:
  p0_dbm: -38
  path_loss_exponent: 2.3
  shadowing_sigma_db: 4
  shadowing_decorrelation_m: 5
  noise_sigma_db: 2
  threshold_dbm: -95
  miss_probability: 0.03
  miss_ramp_db: 6
  devices:
    - {name: phone-w1, period_s: 2.0, jitter_s: 0.3, offset_s: 0.3}
    - {name: phone-w2, period_s: 2.5, jitter_s: 0.4, offset_s: 1.1, bias_db: -3}
  aps:
    - {id: 257, position: [4, 2.5]}
    - {id: 258, position: [20, 1]}
    - {id: 259, position: [30, 3]}
    - {id: 260, position: [13, 18.5]}
    - {id: 261, position: [26, 16]}
    - {id: 262, position: [1, 18]}
    - {id: 263, position: [9, 9]}
    - {id: 264, position: [23, 11], p0_dbm: -42}
    - {id: 265, position: [16, 6.5], p0_dbm: -45}
    - {id: 266, position: [30.5, 11]}
lte:
  p0_dbm: -6
  path_loss_exponent: 2.6
  devices:
    - {name: phone-l1, earfcn: 1300, period_s: 1.5, jitter_s: 0.2, offset_s: 0.5}
    - {name: phone-l2, earfcn: 3050, period_s: 1.5, jitter_s: 0.2, offset_s: 0.9}
  cells:
    - {pci: 17, position: [-350, 120], earfcns: [1300, 3050]}
    - {pci: 102, position: [420, -260], earfcns: [1300, 3050]}
    - {pci: 233, position: [60, 780], earfcns: [1300]}
    - {pci: 310, position: [-600, -500], earfcns: [3050]}
    - {pci: 41, position: [900, 300], earfcns: [1300, 3050], p0_dbm: -5}
lidar:
  rate_hz: 2
  fov_deg: 270
  beams: 1081
  range_min_m: 0.06
  range_max_m: 20
  range_noise_m: 0.02
  dropout_probability: 0.01
  robot_from_sensor: [0.2, 0, 0]
