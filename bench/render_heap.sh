#!/usr/bin/env bash
# Render benchmark: the front and mid views of ~110,000 clumps (~715,000 spheres)
# at 10 px/mm (1910 x 2000 px), snapshot read to PNG written, by `segheap render` — whose
# own line splits the time into read, project, cull, draw, read-back and encode.
# Usage: bench/render_heap.sh [BUILD=build] [RUNS=3]
set -euo pipefail
build=${1:-build}; runs=${2:-3}
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
"$build/tests/make_heap_snapshot" "$dir/heap.snap" 110000 1
for view in front mid; do
  for i in $(seq "$runs"); do
    start=$(date +%s.%N)
    "$build/segheap" render "$dir/heap.snap" --view "$view" --out "$dir/$view.png" | sed -n 1,2p
    end=$(date +%s.%N)
    printf '%s run %d: %.3f s wall (process start to exit)\n' "$view" "$i" "$(echo "$end - $start" | bc)"
  done
done
