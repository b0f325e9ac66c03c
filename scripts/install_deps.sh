#!/usr/bin/env bash
# Installs gearsim's build and test dependencies from Debian 12 packages. Idempotent.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config clang-format
  libbullet-dev libeigen3-dev libyaml-cpp-dev libcli11-dev libfmt-dev nlohmann-json3-dev
  libutfcpp-dev  # UTF-8 validation of every text that reaches a result file
  googletest libgtest-dev libbenchmark-dev
  octave octave-control  # the independent cross-check of the linear analysis (tests/octave)
  libosmesa6-dev libavcodec-dev libavformat-dev libswscale-dev libavutil-dev libpng-dev
  libfreetype-dev fonts-dejavu-core  # off-screen rendering, video, PNG, HUD text
  gnuplot-nox  # the backlash study's plots (PNG and SVG)
  slurm-wlm munge  # the job-array scripts' test on a one-node cluster (tests/slurm)
  clang libclang-rt-14-dev  # libFuzzer for the input parsers' fuzz targets (scripts/fuzz.sh)
  libmujoco-dev valgrind  # the benchmark's yardstick and its instruction counts (bench/mujoco_*)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO="sudo"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
