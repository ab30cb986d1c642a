#!/usr/bin/env bash
# Installs every Debian package yardstick needs. Idempotent; safe to re-run.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

PACKAGES=(
  build-essential cmake ninja-build pkg-config git
  clang-format  # the format check (tests/tree/)
  libopencv-dev
  libeigen3-dev
  libqrencode-dev
  libosmesa6-dev
  libegl-dev libegl-mesa0  # render --backend egl: glvnd's libEGL, Mesa's surfaceless EGL on llvmpipe
  libassimp-dev
  libopenimageio-dev openimageio-tools
  libceres-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libzxing-dev
  libdeflate-dev
  libssl-dev  # libcrypto: SHA-256 of a model file against its sidecar
  # sensor.video_codec (renderer/video): libavcodec59 pulls in libx264 and libx265.
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
  libcli11-dev nlohmann-json3-dev libyaml-cpp-dev
  libtbb-dev
  libnanoflann-dev
  parallel
  slurm-wlm munge  # tests/slurm: a single-node Slurm cluster runs a sweep as a job array
  # `yardstick train` (YARDSTICK_BUILD_TRAINING, default ON): PyTorch for /usr/bin/python3.
  python3-torch python3-numpy python3-pil
  # Built-in background photos for `generate` when no --backgrounds is given.
  plasma-workspace-wallpapers mate-backgrounds
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
