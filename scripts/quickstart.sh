#!/usr/bin/env bash
# The main job on the embedded default scene: installs dependencies, builds, renders a short
# paper_yard flight, runs the paper's ablation on it and prints the table. Also makes a small
# segmentation training set.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=out/quickstart
build/yardstick generate --out "$out/dataset" --count 60 --seed 0 --overwrite
build/yardstick render --scene scenes/paper_yard.yaml --out "$out/run" --frames 150 --seed 3 --overwrite
build/yardstick eval ablation --run "$out/run" --out "$out/report" --overwrite
echo
echo "training set: $out/dataset   run folder: $out/run   ablation report: $out/report/ablation.md"
