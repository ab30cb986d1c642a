#!/usr/bin/env bash
# Submits a sweep to Slurm (docs/design/sweeps.md, "Slurm"): a job array with one task per
# shard (`sbatch --array=0-(N-1)`, task i runs `yardstick sweep --shard i+1/N`), then a merge job
# that runs `yardstick sweep merge OUT` once every task has ended well (afterok). Tested on a
# single-node cluster by tests/slurm/slurm_sweep_test.sh.
#
#   scripts/slurm-sweep.sh CONFIG OUT [--shards N] [--cpus-per-task C] [--backend osmesa|egl] [--no-merge] [--no-plan] [-- SBATCH_ARGS...]
#
# CONFIG and OUT must be reachable from every node (a shared file system). OUT/slurm/ holds the
# job scripts and each task's log. A task that fails or is killed (time limit, node lost) keeps
# the trials it finished: resubmitting (or rerunning that one shard) resumes it. Prints
# "array job ID" and "merge job ID" and, last, `ARRAY_JOB=ID MERGE_JOB=ID` for scripts.
# YARDSTICK names the binary (default: build/yardstick of this checkout). --backend egl renders
# the trials on each node's GPU where its driver offers an EGL device (ask sbatch for one:
# `-- --gres=gpu:1`), else on llvmpipe.
set -euo pipefail

usage() {
  sed -n '7p' "$0" | sed 's/^#   /usage: /' >&2
  exit 2
}

[ $# -ge 2 ] || usage
config=$1 out=$2
shift 2
shards=4 cpus=2 merge=1 plan=1 backend=osmesa
while [ $# -gt 0 ]; do
  case "$1" in
    --shards) shards=${2:?--shards needs a number}; shift 2 ;;
    --cpus-per-task) cpus=${2:?--cpus-per-task needs a number}; shift 2 ;;
    --backend) backend=${2:?--backend needs osmesa or egl}; shift 2 ;;
    --no-merge) merge=0; shift ;;
    --no-plan) plan=0; shift ;;
    --) shift; break ;;
    *) echo "slurm-sweep: unknown argument '$1'" >&2; usage ;;
  esac
done
case "$shards" in '' | *[!0-9]* | 0) echo "slurm-sweep: --shards '$shards' must be a positive integer" >&2; exit 2 ;; esac
case "$cpus" in '' | *[!0-9]* | 0) echo "slurm-sweep: --cpus-per-task '$cpus' must be a positive integer" >&2; exit 2 ;; esac
case "$backend" in osmesa | egl) ;; *) echo "slurm-sweep: --backend '$backend' must be osmesa or egl" >&2; exit 2 ;; esac

here=$(cd "$(dirname "$0")/.." && pwd)
yardstick=${YARDSTICK:-$here/build/yardstick}
[ -x "$yardstick" ] || { echo "slurm-sweep: '$yardstick' is not an executable (build first, or set YARDSTICK)" >&2; exit 2; }
[ -f "$config" ] || { echo "slurm-sweep: sweep file '$config' not found" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "slurm-sweep: sbatch not found (is this a Slurm login node?)" >&2; exit 2; }
yardstick=$(cd "$(dirname "$yardstick")" && pwd)/$(basename "$yardstick")
config=$(cd "$(dirname "$config")" && pwd)/$(basename "$config")

# The plan first (`sweep --plan`: trials, frames, each shard's estimated wall time, from a short
# calibration here): it also refuses a bad sweep file before anything is queued, rather than
# inside every task. --no-plan skips it.
if [ "$plan" = 1 ]; then
  "$yardstick" sweep --plan --config "$config" --shards "$shards" --jobs "$cpus" --backend "$backend" || exit 2
fi
# shards/ first: a sweep writes only into a new, empty or sweep folder (one with shards/).
mkdir -p "$out/shards" "$out/slurm"
out=$(cd "$out" && pwd)
name=$(basename "$config" .yaml)

q() { printf '%q' "$1"; }
cat >"$out/slurm/shard.sbatch" <<EOF
#!/bin/bash
# Array task i of 0..$((shards - 1)): shard i+1 of $shards of $(q "$config").
exec $(q "$yardstick") sweep --config $(q "$config") --out $(q "$out") --quiet --jobs \${SLURM_CPUS_PER_TASK:-$cpus} --backend $backend \\
    --shard \$((SLURM_ARRAY_TASK_ID + 1))/$shards
EOF
cat >"$out/slurm/merge.sbatch" <<EOF
#!/bin/bash
exec $(q "$yardstick") sweep merge $(q "$out")
EOF

array_job=$(sbatch --parsable --job-name="sweep-$name" --array="0-$((shards - 1))" --cpus-per-task="$cpus" \
  --output="$out/slurm/shard-%a.log" "$@" "$out/slurm/shard.sbatch")
array_job=${array_job%%;*}
echo "array job $array_job: $shards shards of '$config' -> $out/shards/"
merge_job=""
if [ "$merge" = 1 ]; then
  merge_job=$(sbatch --parsable --job-name="sweep-$name-merge" --dependency="afterok:$array_job" \
    --kill-on-invalid-dep=yes --cpus-per-task=1 --output="$out/slurm/merge.log" "$@" "$out/slurm/merge.sbatch")
  merge_job=${merge_job%%;*}
  echo "merge job $merge_job: after every task of $array_job ends well -> $out/summary.json"
fi
echo "ARRAY_JOB=$array_job MERGE_JOB=$merge_job"
