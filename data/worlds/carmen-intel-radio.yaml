# Radio world for rs-synthesize on the CARMEN intel-corrected log (Intel Research Lab, whose ground
# truth spans x -9.2..16.5 m, y -22.1..3.9 m). Format: see data/worlds/small.yaml. Only the
# odometry, wifi and lte sections matter to rs-synthesize; the APs and cells are invented (the
# logs have no radio), placed in and around the Intel lab's extent.
#   walls  the building outline only (bounding box of the trajectory plus 2 m): APs inside
#          are never attenuated, LTE cells outside lose the outline's attenuation once. The
#          real interior walls are unknown. (The world format needs at least one wall.)
#   route  required by the world format; unused by rs-synthesize (it drives the real truth).
#   lidar  unused by rs-synthesize (the real LiDAR is kept).
name: carmen-intel-radio
walls:
  attenuation_db: 8
  items:
    - rect: [-11.5, -24.5, 18.5, 6]
route:
  waypoints: [[0, 0], [5, 0]]
odometry:                     # the drift of data/worlds/small.yaml
  wheel_base_m: 0.5
  left_scale: 1.010
  right_scale: 1.0110
  wheel_noise_m_per_sqrt_m: 0.002
  heading_bias_rad_s: 0.0006
  heading_bias_walk_rad_s_per_sqrt_s: 0.000003
  heading_noise_rad_per_sqrt_s: 0.001
wifi:
  p0_dbm: -38
  path_loss_exponent: 2.8     # no explicit interior walls: a steeper path loss stands in
  shadowing_sigma_db: 5
  shadowing_decorrelation_m: 5
  noise_sigma_db: 2
  threshold_dbm: -95
  miss_probability: 0.03
  miss_ramp_db: 6
  devices:
    - {name: phone-w1, period_s: 2.0, jitter_s: 0.3, offset_s: 0.3}
    - {name: phone-w2, period_s: 2.5, jitter_s: 0.4, offset_s: 1.1, bias_db: -3}
  aps:                        # a 4 x 4 grid over the lab, 8.5 m x 8.5 m spacing, staggered
    - {id: 513, position: [-8, -20]}
    - {id: 514, position: [0, -21]}
    - {id: 515, position: [8, -20]}
    - {id: 516, position: [15, -21]}
    - {id: 517, position: [-7, -12]}
    - {id: 518, position: [1, -13]}
    - {id: 519, position: [9, -12]}
    - {id: 520, position: [16, -13]}
    - {id: 521, position: [-8, -5]}
    - {id: 522, position: [0, -4]}
    - {id: 523, position: [8, -5]}
    - {id: 524, position: [15, -4]}
    - {id: 525, position: [-7, 3]}
    - {id: 526, position: [1, 2], p0_dbm: -42}
    - {id: 527, position: [9, 3]}
    - {id: 528, position: [16, 2], p0_dbm: -45}
lte:
  p0_dbm: -6
  path_loss_exponent: 2.6
  devices:
    - {name: phone-l1, earfcn: 1300, period_s: 1.5, jitter_s: 0.2, offset_s: 0.5}
  cells:
    - {pci: 17, position: [-350, 120], earfcns: [1300]}
    - {pci: 102, position: [420, -260], earfcns: [1300]}
    - {pci: 233, position: [60, 780], earfcns: [1300]}
    - {pci: 41, position: [900, 300], earfcns: [1300], p0_dbm: -5}
