#!/usr/bin/env bash
# The test suite under the sanitizers (docs/design/reliability.md). Outside .ci/run: each mode is
# a full extra build.
#
#   scripts/sanitize.sh asan [TARGET...]   build-asan, -fsanitize=address,undefined: the whole suite,
#                                          or only the named test targets and their tests
#   scripts/sanitize.sh tsan [TARGET...]   build-tsan, -fsanitize=thread: the threaded parts
#                                          (ParallelFor, the estimator, the front half, the render
#                                          pipeline) with scripts/tsan.supp for uninstrumented TBB
#                                          and llvmpipe
#
# Environment: YARDSTICK_JOBS (build and ctest jobs, default 2). Any report fails the run: ASan and
# UBSan halt on the first error, TSan exits 66 through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-}"
shift || true
jobs="${YARDSTICK_JOBS:-2}"
case "$mode" in
  asan)
    folder=build-asan
    flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
    default_targets=()  # everything
    export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1"
    # Mesa's OSMesa leaks its context state at exit: every render would exit 1 without this.
    export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
    ;;
  tsan)
    folder=build-tsan
    flags="-fsanitize=thread -fno-omit-frame-pointer"
    default_targets=(core_test estimator_test detector_test detect_all_test renderer_run_folder_test)
    export TSAN_OPTIONS="suppressions=$PWD/scripts/tsan.supp halt_on_error=1 second_deadlock_stack=1"
    ;;
  *)
    echo "usage: scripts/sanitize.sh asan|tsan [TARGET...]" >&2
    exit 2
    ;;
esac
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${default_targets[@]}")

if [ ! -f "$folder/build.ninja" ]; then
  cmake -S . -B "$folder" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags"
fi
start=$(date +%s)
if [ ${#targets[@]} -eq 0 ]; then
  cmake --build "$folder" -j "$jobs"
  built=$(date +%s)
  # gcc 12 writes each source file's path as given on the compile line (absolute, from Ninja) into
  # UBSan's location data, and -ffile-prefix-map does not reach it: the installed sanitizer binary
  # holds the source path by construction. That property is the release build's (CI checks it).
  ctest --test-dir "$folder" -j "$jobs" --output-on-failure \
    --exclude-regex '^InstallCliTest\.BinaryCarriesNoSourcePath$'
else
  cmake --build "$folder" -j "$jobs" --target "${targets[@]}"
  built=$(date +%s)
  # Each named test executable whole, as ctest would run its tests (YARDSTICK_DATA_DIR finds
  # scenes/ and models/); core_test under TSan only for its ParallelFor tests (the threaded part).
  for target in "${targets[@]}"; do
    exe=$(find "$folder/tests" -name "$target" -type f -perm -u+x | head -1)
    filter=()
    [ "$mode" = tsan ] && [ "$target" = core_test ] && filter=(--gtest_filter='*ParallelFor*')
    echo "== $target ${filter[*]}"
    YARDSTICK_DATA_DIR="$PWD" "$exe" "${filter[@]}" --gtest_brief=1
  done
fi
echo "$mode: build $(( built - start )) s, tests $(( $(date +%s) - built )) s"
