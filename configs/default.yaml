# radioslam default configuration: every key of every stage, with its default value.
# A config file has one top-level section per stage; a stage reads only its own section,
# and an unknown section or key is an error (exit code 2, with file and line).
# Copy this file, change what you need, and pass it as `make run CONFIG=my.yaml`
# or to a single stage as `--config my.yaml`.

parse:
  # Input format. native: a radioslam campaign directory (docs/formats.md).
  format: native
  # Readings weaker than this are dropped, as a phone's detection threshold would [dBm].
  min_rss_dbm: -100
  # Keep every n-th LiDAR scan (1 keeps all).
  lidar_stride: 1
