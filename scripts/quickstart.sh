#!/usr/bin/env bash
# The main job on the embedded defaults: installs dependencies, builds, then makes a small
# segmentation training set and says where it went.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=out/quickstart
build/yardstick generate --out "$out/dataset" --count 60 --seed 0 --overwrite
echo "training set: $out/dataset (train/val/test with images/, masks/, annotations.json; manifest.json)"
