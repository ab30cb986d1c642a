#!/usr/bin/env bash
# Nightly regression: renders the paper scene, runs the ablation (EPnP and IPPE), and checks
# every figure against eval/baselines/paper_yard.json. Exit 1 on a regression.
# Usage: scripts/nightly.sh [OUT_DIR]    (rewrite the baseline on purpose with
#        build/yardstick check --report OUT_DIR/report --baseline eval/baselines/paper_yard.json --update-baseline)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/nightly}
scripts/build.sh
build/yardstick render --scene scenes/paper_yard.yaml --out "$out/run" --frames 300 --seed 3 --overwrite --quiet
# paper_yard is an exact world: no survey tolerance in the best row's covariance.
build/yardstick eval ablation --run "$out/run" --out "$out/report" --pnp epnp,ippe --reference-sd 0,0,0,0,0 --overwrite --quiet
build/yardstick check --report "$out/report" --baseline eval/baselines/paper_yard.json
