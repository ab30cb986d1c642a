#!/usr/bin/env bash
# Configures (once) and builds yardstick into build/ with Ninja. Extra arguments go to CMake.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f build/build.ninja ] || [ "$#" -gt 0 ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "$@"
fi
cmake --build build -j "${YARDSTICK_JOBS:-2}"
