#!/usr/bin/env bash
# The test command: installs what is missing, builds if needed, runs every test.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir build -j "${YARDSTICK_JOBS:-2}" --output-on-failure
