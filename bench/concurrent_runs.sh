#!/usr/bin/env bash
# Several runs of one scenario at once, each asking for every core (the default), as users run
# calibrations side by side with other work: the wall time of each run, with the thread
# governor on (the default: fewer threads while that is faster) and off
# (SEGHEAP_ADAPT_THREADS=0, the team always at full size), against one run alone.
#   bench/concurrent_runs.sh [SCENARIO] [DURATION_S] [MAX_RUNS]
# Defaults: bench/scenarios/clumps.toml (400 five-sphere clumps), 0.1 s, 3 runs at most.
# Needs an otherwise idle machine; a Release build in build/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scenario=${1:-$root/bench/scenarios/clumps.toml}
duration=${2:-0.1}
max=${3:-3}
bin=$root/build/segheap
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# k runs at once; prints their wall times (s) and the threads each used on average
batch() {
  local k=$1 adapt=$2 pids=() i
  for ((i = 1; i <= k; i++)); do
    SEGHEAP_ADAPT_THREADS=$adapt "$bin" simulate "$scenario" --duration "$duration" --quiet --out "$work/r$i" &
    pids+=($!)
  done
  wait "${pids[@]}"
  python3 - "$work" "$k" <<'PY'
import json, sys
work, k = sys.argv[1], int(sys.argv[2])
s = [json.load(open(f"{work}/r{i}/summary.json")) for i in range(1, k + 1)]
print(" ".join(f"{x['wall_seconds']:.2f}" for x in s), "|", " ".join(f"{x.get('mean_threads', x['threads']):.2f}" for x in s))
PY
}

echo "scenario $(basename "$scenario"), --duration $duration, $(nproc) cores"
printf "%-5s %-34s %-34s\n" runs "governor on: wall s each | threads" "governor off: wall s each | threads"
for ((k = 1; k <= max; k++)); do
  on=$(batch "$k" 1)
  off=$(batch "$k" 0)
  printf "%-5s %-34s %-34s\n" "$k" "$on" "$off"
done
