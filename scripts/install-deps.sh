#!/usr/bin/env bash
# Installs radioslam's build and test dependencies from Debian 12 packages.
# Idempotent: exits at once when every package is already installed.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libceres-dev libyaml-cpp-dev nlohmann-json3-dev
  libpcl-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  zlib1g-dev python3
  # `make scale`: GNU time for the peak RSS of each stage.
  time
  # ROS 2 bags: sqlite3 storage, zstd / lz4 compressed MCAP chunks.
  libsqlite3-dev libzstd-dev liblz4-dev
  # Optional ROS1 bag reading (RADIOSLAM_WITH_ROS, auto-enabled when these are installed).
  librosbag-storage-dev libnav-msgs-dev libsensor-msgs-dev libtf2-msgs-dev
)

# Not installed here: chromium, for the headless-browser check of report.html (ctest
# report_browser skips with a message without it): apt-get install chromium.
# `make fuzz` only (scripts/install-deps.sh --fuzz): clang with libFuzzer and the sanitizers.
if [ "${1:-}" = "--fuzz" ]; then
  PACKAGES=(clang libclang-rt-14-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  SUDO="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
