#!/usr/bin/env bash
# Two or more builds of segheap on the same stretch of a run, alternately: each resumes a fresh
# copy of one checkpoint folder to the same simulated time, and prints its wall time (the
# checkpoint's read included), its sphere-steps per second (summary.json: the steps alone) and
# the checksum of its last snapshot (the same checksum: the same bytes).
#   bench/resume_ab.sh RUN_DIR UNTIL_S THREADS BUILD_BINARY...
#   bench/resume_ab.sh out/paper-rolling-copy 1.315 2 /tmp/old/segheap build/segheap /tmp/old/segheap build/segheap
# RUN_DIR is a run's output folder holding checkpoint.bin (copy it first if the run goes on).
set -euo pipefail
src=${1:?usage: resume_ab.sh RUN_DIR UNTIL_S THREADS BINARY...}
until_s=${2:?}; threads=${3:?}; shift 3
[[ -f $src/checkpoint.bin ]] || { echo "resume_ab.sh: $src/checkpoint.bin: no checkpoint there" >&2; exit 2; }
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
for bin in "$@"; do
  rm -rf "$work/run" && mkdir "$work/run" && cp "$src/checkpoint.bin" "$work/run/"
  start=$(date +%s.%N)
  SEGHEAP_ASSETS=${SEGHEAP_ASSETS:-$root/assets} "$bin" simulate --resume "$work/run" --duration "$until_s" --threads "$threads" --quiet >/dev/null
  end=$(date +%s.%N)
  last=$(ls "$work/run/snapshots" | tail -1)
  rate=$(python3 -c "import json, sys; print('%.4g' % json.load(open(sys.argv[1]))['sphere_steps_per_second'])" "$work/run/summary.json")
  printf '%s: %.3f s, %s sphere-steps/s, last snapshot %s\n' "$bin" "$(echo "$end - $start" | bc)" "$rate" "$(md5sum < "$work/run/snapshots/$last" | cut -c1-12)"
done
