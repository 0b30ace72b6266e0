#!/usr/bin/env bash
# Installs the Debian 12 packages lidarvo builds with. Idempotent: does nothing (in well under a
# second) when everything is there; otherwise one apt-get update + install of what is missing.
set -euo pipefail
packages=(
  cmake g++ make
  libopencv-core-dev libopencv-imgproc-dev libopencv-features2d-dev libopencv-video-dev
  libopencv-imgcodecs-dev libopencv-calib3d-dev
  libeigen3-dev libyaml-cpp-dev libboost-dev libboost-filesystem-dev libspdlog-dev
  libgtest-dev libgmock-dev libbenchmark-dev liblz4-dev libbz2-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
