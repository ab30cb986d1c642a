#!/usr/bin/env bash
# libFuzzer over the parsers of untrusted input (fuzz/, docs/design/reliability.md).
#
#   scripts/fuzz.sh [RUNS] [TARGET...]     RUNS per target (default 1000000); all targets if none
#
# Configures build-fuzz with clang, every library compiled with
# -fsanitize=fuzzer-no-link,address,undefined, builds ONLY the fuzz targets (and the libraries they
# link), then runs each from a scratch copy of fuzz/corpus/TARGET (the shipped seeds stay as they
# are). A finding stops that target's run and leaves crash-*/leak-*/timeout-* in build-fuzz/findings/TARGET.
# Environment: YARDSTICK_JOBS (build jobs, default 2), YARDSTICK_FUZZ_FLAGS (extra libFuzzer flags).
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-1000000}"
shift || true
all=(payload camera_yaml detections estimate_json site_map sweep_yaml scene_yaml)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

sanitize="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
if [ ! -f build-fuzz/build.ninja ]; then
  CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS="$sanitize" -DCMAKE_CXX_FLAGS="$sanitize" \
    -DYARDSTICK_BUILD_FUZZERS=ON -DYARDSTICK_BUILD_TESTS=OFF -DYARDSTICK_BUILD_BENCH=OFF \
    -DYARDSTICK_BUILD_TRAINING=OFF -DYARDSTICK_BUILD_RENDERER=ON
fi
cmake --build build-fuzz -j "${YARDSTICK_JOBS:-2}" --target "${targets[@]/%/_fuzzer}"

export YARDSTICK_DATA_DIR="$PWD"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
status=0
for target in "${targets[@]}"; do
  work="build-fuzz/corpus/$target" findings="build-fuzz/findings/$target"
  rm -rf "$work" && mkdir -p "$work" "$findings"
  cp fuzz/corpus/"$target"/* "$work"/
  start=$(date +%s)
  # -rss_limit_mb / -malloc_limit_mb: an input that makes a reader allocate gigabytes is a
  # finding (the issue's /dev/zero and 12.8 GB flights), not a reason to swap.
  if build-fuzz/fuzz/"${target}"_fuzzer -runs="$runs" -rss_limit_mb=2048 -malloc_limit_mb=1024 -timeout=10 \
      -max_len=8192 -print_final_stats=1 -artifact_prefix="$findings/" ${YARDSTICK_FUZZ_FLAGS:-} "$work" \
      > "build-fuzz/$target.log" 2>&1; then
    verdict=clean
  else
    verdict="FINDING (build-fuzz/$target.log, $findings/)"
    status=1
  fi
  seconds=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "build-fuzz/$target.log" | grep -o '[0-9]*$' || echo '?')
  echo "$target: $execs executions in ${seconds} s ($(( ${execs/\?/0} / (seconds > 0 ? seconds : 1) )) exec/s): $verdict"
done
exit $status
