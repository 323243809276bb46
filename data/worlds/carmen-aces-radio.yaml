# Radio world for rs-synthesize on the CARMEN aces-corrected log (ACES building, Austin),
# whose ground truth spans x -21.1..23.9 m, y -40.0..0.2 m. Format: see data/worlds/small.yaml.
# Only the odometry, wifi and lte sections matter to rs-synthesize; the APs and cells are
# invented (the log has no radio), placed in and around the floor's extent.
#   walls  the building outline only (bounding box of the trajectory plus 2.5 m): APs inside
#          are never attenuated, LTE cells outside lose the outline's attenuation once. The
#          real interior walls are unknown. (The world format needs at least one wall.)
#   route  required by the world format; unused by rs-synthesize (it drives the real truth).
#   lidar  unused by rs-synthesize (the real LiDAR is kept).
# Compared with carmen-intel-radio.yaml: the floor is 45 m x 40 m rather than 26 m x 26 m, so
# the AP grid is 6 x 5 (same ~8.5 m spacing), and two LTE phones scan two bands of eight
# cells (the intel world's four cells on one band are nearly constant across a floor this
# size).
name: carmen-aces-radio
walls:
  attenuation_db: 8
  items:
    - rect: [-23.5, -42.5, 26.5, 2.5]
route:
  waypoints: [[0, -10], [5, -10]]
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
  aps:                        # a 6 x 5 grid over the floor, ~8.5 m spacing, staggered
    - {id: 600, position: [-19, -38]}
    - {id: 601, position: [-10.5, -37]}
    - {id: 602, position: [-2, -38]}
    - {id: 603, position: [6.5, -37], p0_dbm: -42}
    - {id: 604, position: [15, -38]}
    - {id: 605, position: [23, -37], p0_dbm: -45}
    - {id: 606, position: [-19, -29.5]}
    - {id: 607, position: [-10.5, -28.5]}
    - {id: 608, position: [-2, -29.5]}
    - {id: 609, position: [6.5, -28.5]}
    - {id: 610, position: [15, -29.5], p0_dbm: -42}
    - {id: 611, position: [23, -28.5]}
    - {id: 612, position: [-19, -21]}
    - {id: 613, position: [-10.5, -20]}
    - {id: 614, position: [-2, -21]}
    - {id: 615, position: [6.5, -20]}
    - {id: 616, position: [15, -21], p0_dbm: -45}
    - {id: 617, position: [23, -20], p0_dbm: -42}
    - {id: 618, position: [-19, -12.5]}
    - {id: 619, position: [-10.5, -11.5]}
    - {id: 620, position: [-2, -12.5]}
    - {id: 621, position: [6.5, -11.5]}
    - {id: 622, position: [15, -12.5]}
    - {id: 623, position: [23, -11.5]}
    - {id: 624, position: [-19, -4], p0_dbm: -42}
    - {id: 625, position: [-10.5, -3]}
    - {id: 626, position: [-2, -4]}
    - {id: 627, position: [6.5, -3], p0_dbm: -45}
    - {id: 628, position: [15, -4]}
    - {id: 629, position: [23, -3]}
lte:
  p0_dbm: -6
  path_loss_exponent: 2.6
  devices:
    - {name: phone-l1, earfcn: 1300, period_s: 1.5, jitter_s: 0.2, offset_s: 0.5}
    - {name: phone-l2, earfcn: 1850, period_s: 1.5, jitter_s: 0.2, offset_s: 0.8}
  cells:
    - {pci: 17, position: [-350, 120], earfcns: [1300, 1850]}
    - {pci: 102, position: [420, -260], earfcns: [1300]}
    - {pci: 233, position: [60, 780], earfcns: [1300, 1850]}
    - {pci: 41, position: [900, 300], earfcns: [1300], p0_dbm: -5}
    - {pci: 310, position: [-600, -500], earfcns: [1850]}
    - {pci: 388, position: [250, 450], earfcns: [1850], p0_dbm: -14}
    - {pci: 456, position: [-200, -350], earfcns: [1300, 1850]}
    - {pci: 77, position: [180, -220], earfcns: [1850], p0_dbm: -12}
