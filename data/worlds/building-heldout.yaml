# radioslam world description (keys: see data/worlds/building.yaml).
#
# building-heldout: the building floor plan with a world no default was tuned on (issue 14
# item 9): the route driven backwards, other wheel-odometry errors (scales 0.992 / 0.9887,
# a heading bias of the other sign), a WiFi model with more shadowing and a shorter
# decorrelation distance, and every fourth access point removed (35 of 46). `make results`
# runs it with configs/heldout.yaml (simulate.seed 7; every other setting the default).
name: building-heldout
walls:
  attenuation_db: 5
  door_width_m: 1.2
  items:
    # Facade offices (their outer edges are the facade).
    - rooms: {rect: [0, 0, 96, 9], axis: x, count: 12, doors: north}
      attenuation_db: 6
    - rooms: {rect: [0, 51, 96, 60], axis: x, count: 12, doors: south, door_offset_m: 1.5}
      attenuation_db: 6
    - rooms: {rect: [0, 11.5, 9, 48.5], axis: y, count: 4, doors: east}
      attenuation_db: 6
    - rooms: {rect: [87, 11.5, 96, 48.5], axis: y, count: 4, doors: west, door_offset_m: -1}
      attenuation_db: 6
    # Facade at the corridor ends.
    - segment: [0, 9, 0, 11.5]
      attenuation_db: 10
    - segment: [96, 9, 96, 11.5]
      attenuation_db: 10
    - segment: [0, 48.5, 0, 51]
      attenuation_db: 10
    - segment: [96, 48.5, 96, 51]
      attenuation_db: 10
    # SW atrium with two rows of columns.
    - rect: [11.5, 11.5, 46.75, 28.75]
      attenuation_db: 4
    - pillars: {start: [17.5, 16], step: [6, 0], count: 5, size_m: 0.6}
    - pillars: {start: [17.5, 24], step: [6, 0], count: 5, size_m: 0.6}
    - rect: [36, 12.5, 40, 13.5]          # reception desk
      attenuation_db: 1
    # NW lab: three rooms with doors to both corridors, benches inside.
    - rooms: {rect: [11.5, 31.25, 46.75, 48.5], axis: x, count: 3, doors: south}
    - rect: [13, 34, 15, 44]
      attenuation_db: 2
    - rect: [20, 36, 23, 37.5]
      attenuation_db: 2
    - rect: [25, 42, 27, 47]
      attenuation_db: 2
    - rect: [31.5, 33, 34, 34.5]
      attenuation_db: 2
    - rect: [43, 36, 45.5, 40]
      attenuation_db: 2
    - rect: [36, 45, 39, 47.5]
      attenuation_db: 2
    # NE open-plan office: columns and cubicle screens.
    - rect: [49.25, 31.25, 84.5, 48.5]
      attenuation_db: 4
    - pillars: {start: [53, 36], step: [6, 0], count: 6, size_m: 0.5}
    - pillars: {start: [53, 44], step: [6, 0], count: 6, size_m: 0.5}
    - polyline: [[51, 32.5], [51, 34.5], [55, 34.5]]
      attenuation_db: 1
    - polyline: [[60, 32.5], [60, 34], [63, 34], [63, 32.5]]
      attenuation_db: 1
    - polyline: [[69, 34.5], [73, 34.5], [73, 32.5]]
      attenuation_db: 1
    - segment: [79, 32.5, 79, 35]
      attenuation_db: 1
    - polyline: [[51, 47.2], [51, 45.5], [54, 45.5]]
      attenuation_db: 1
    - polyline: [[58, 47.2], [58, 46], [64, 46]]
      attenuation_db: 1
    - polyline: [[70, 46], [75, 46], [75, 47.2]]
      attenuation_db: 1
    - segment: [80, 45.5, 83, 45.5]
      attenuation_db: 1
    # SE block: two rows of rooms back to back.
    - rooms: {rect: [49.25, 11.5, 84.5, 20], axis: x, count: 4, doors: south}
    - rooms: {rect: [49.25, 20.25, 84.5, 28.75], axis: x, count: 4, doors: north}
    - rect: [64.5, 13, 66, 18.5]
      attenuation_db: 2
    - rect: [73, 21.5, 76, 23]
      attenuation_db: 2
    # Furniture in facade offices that the route visits.
    - rect: [21.5, 1, 23.5, 3]
      attenuation_db: 1
    - rect: [56.5, 0.8, 58, 3.5]
      attenuation_db: 1
    - rect: [26, 57, 28.5, 59]
      attenuation_db: 1
    - rect: [73, 57.5, 75.5, 59.2]
      attenuation_db: 1
    - rect: [1, 36, 2.5, 40]
      attenuation_db: 1
    - rect: [93.5, 21, 95, 25]
      attenuation_db: 1
  doors: [[11.5, 20, 2.5], [46.75, 20, 2.5], [26.5, 28.75, 2.5], [26.5, 11.5, 2.5],
          [17.375, 48.5], [40.875, 48.5],
          [49.25, 40, 2], [84.5, 40, 2], [57, 31.25, 2], [76, 31.25, 2], [66.5, 48.5, 2]]
places:
  C_SW: [10.25, 10.25]
  C_SE: [85.75, 10.25]
  C_NE: [85.75, 49.75]
  C_NW: [10.25, 49.75]
  X_S: [48, 10.25]
  X_N: [48, 49.75]
  X_W: [10.25, 30]
  X_E: [85.75, 30]
  X_C: [48, 30]
  ATR_W: [10.25, 20]
  ATR_E: [48, 20]
  ATR_S: [26.5, 10.25]
  ATR_N: [26.5, 30]
  LAB1_S: [17.375, 30]
  LAB1_N: [17.375, 49.75]
  LAB3_S: [40.875, 30]
  LAB3_N: [40.875, 49.75]
  OFF_W: [48, 40]
  OFF_E: [85.75, 40]
  OFF_S1: [57, 30]
  OFF_S2: [76, 30]
  OFF_N: [66.5, 49.75]
  R_S20: [20, 10.25]
  R_S60: [60, 10.25]
  R_N29: [29.5, 49.75]
  R_N77: [77.5, 49.75]
  R_W34: [10.25, 34.625]
  R_E24: [85.75, 24.375]
  R_SE2: [62.469, 10.25]
  R_SE3: [71.281, 30]
route:
  speed_m_s: 0.4
  turn_radius_m: 0.6
  turn_rate_rad_s: 0.5
  waypoints: [
    # The building route driven backwards (every loop in the other direction).
    C_SW, X_S, ATR_S, ATR_N, X_C, OFF_W, [57, 40], OFF_S1, X_E, OFF_E, OFF_W, X_C, X_S, C_SE,
    X_E, C_NE, X_N, R_N29, [29.5, 55.5], [27, 55.5], [29.5, 55.5], R_N29, C_NW, R_W34,
    [4.5, 34.625], [4.5, 32], [4.5, 34.625], R_W34, X_W, C_SW, X_S, C_SE, R_E24,
    [91.5, 24.375], [91.5, 27], [91.5, 24.375], R_E24, X_E, OFF_S2, [76, 40], [66.5, 40],
    OFF_N, R_N77, [77.5, 55.5], [75, 55.5], [77.5, 55.5], R_N77, C_NE, OFF_E, OFF_W, X_C, X_N,
    LAB3_N, LAB3_S, LAB1_S, LAB1_N, C_NW, X_W, ATR_N, ATR_S, X_S, R_S60, [60, 4], [62.5, 4],
    [60, 4], R_S60, R_SE2, [62.469, 15.5], [60.5, 16], [62.469, 15.5], R_SE2, C_SE, X_E, R_SE3,
    [71.281, 24], [73, 24.5], [71.281, 24], R_SE3, X_C, ATR_E, ATR_W, C_SW, X_W, C_NW, X_N,
    C_NE, X_E, C_SE, X_S, R_S20, [20, 4.5], [17, 4.5], [20, 4.5], R_S20, C_SW]
odometry:
  wheel_base_m: 0.5
  left_scale: 0.992
  right_scale: 0.9887
  wheel_noise_m_per_sqrt_m: 0.003
  heading_bias_rad_s: -0.0002
  heading_bias_walk_rad_s_per_sqrt_s: 0.000003
  heading_noise_rad_per_sqrt_s: 0.001
wifi:
  p0_dbm: -40
  path_loss_exponent: 2.5
  shadowing_sigma_db: 5
  shadowing_decorrelation_m: 4
  noise_sigma_db: 2
  threshold_dbm: -95
  miss_probability: 0.03
  miss_ramp_db: 6
  max_wall_loss_db: 30
  devices:
    - {name: phone-w1, period_s: 2.0, jitter_s: 0.3, offset_s: 0.3}
    - {name: phone-w2, period_s: 2.5, jitter_s: 0.4, offset_s: 1.1, bias_db: -3}
  aps:
    - {id: 257, position: [2.2, 6.5]}
    - {id: 258, position: [13.8, 2.5]}
    - {id: 259, position: [18.2, 2.5]}
    - {id: 261, position: [34.2, 2.5]}
    - {id: 262, position: [45.8, 2.5], p0_dbm: -44}
    - {id: 263, position: [50.2, 6.5]}
    - {id: 265, position: [66.2, 2.5]}
    - {id: 266, position: [77.8, 6.5]}
    - {id: 267, position: [82.2, 2.5]}
    - {id: 269, position: [6, 53.5]}
    - {id: 270, position: [10, 57.5], p0_dbm: -42, path_loss_exponent: 2.6}
    - {id: 271, position: [22, 57.5]}
    - {id: 273, position: [38, 57.5]}
    - {id: 274, position: [42, 57.5]}
    - {id: 275, position: [54, 53.5]}
    - {id: 277, position: [70, 57.5]}
    - {id: 278, position: [74, 53.5]}
    - {id: 279, position: [86, 57.5]}
    - {id: 281, position: [2.5, 18.125]}
    - {id: 282, position: [93.5, 14.125]}
    - {id: 283, position: [4.5, 27.375]}
    - {id: 285, position: [2.5, 36.625]}
    - {id: 286, position: [93.5, 32.625]}
    - {id: 287, position: [4.5, 45.875]}
    - {id: 289, position: [20, 14]}
    - {id: 290, position: [38, 26]}
    - {id: 291, position: [30, 19], p0_dbm: -34}
    - {id: 293, position: [30, 35]}
    - {id: 294, position: [43, 44]}
    - {id: 295, position: [55, 46]}
    - {id: 297, position: [78, 45]}
    - {id: 298, position: [70, 40], shadowing_sigma_db: 6}
    - {id: 299, position: [54, 14]}
    - {id: 301, position: [60, 26]}
    - {id: 302, position: [80, 24]}
lte:
  p0_dbm: 0
  path_loss_exponent: 2.6
  shadowing_sigma_db: 6
  shadowing_decorrelation_m: 10
  noise_sigma_db: 2.5
  threshold_dbm: -125
  wall_attenuation_scale: 0.5
  penetration_loss_db: 12
  max_wall_loss_db: 20
  devices:   # five phones, one band each
    - {name: phone-l1, earfcn: 1300, period_s: 1.5, jitter_s: 0.2, offset_s: 0.5}
    - {name: phone-l2, earfcn: 1850, period_s: 1.5, jitter_s: 0.2, offset_s: 0.8}
    - {name: phone-l3, earfcn: 3050, period_s: 1.5, jitter_s: 0.2, offset_s: 0.2}
    - {name: phone-l4, earfcn: 6300, period_s: 2.0, jitter_s: 0.2, offset_s: 1.0}
    - {name: phone-l5, earfcn: 500, period_s: 2.0, jitter_s: 0.2, offset_s: 1.4}
  cells:
    - {pci: 17, position: [-350, 120], earfcns: [1300, 1850, 6300]}
    - {pci: 102, position: [420, -260], earfcns: [1300, 3050, 500]}
    - {pci: 233, position: [60, 780], earfcns: [1300, 1850, 3050]}
    - {pci: 310, position: [-600, -500], earfcns: [3050, 6300, 500]}
    - {pci: 41, position: [900, 300], earfcns: [1300, 1850, 500], p0_dbm: -5}
    - {pci: 388, position: [250, 450], earfcns: [1850, 6300], p0_dbm: -14}
    - {pci: 456, position: [-200, -350], earfcns: [3050, 6300, 500]}
    - {pci: 77, position: [1100, -700], earfcns: [1300, 3050], p0_dbm: 0}
lidar:
  rate_hz: 2
  fov_deg: 270
  beams: 1081
  range_min_m: 0.06
  range_max_m: 20
  range_noise_m: 0.02
  dropout_probability: 0.01
  robot_from_sensor: [0.2, 0, 0]
