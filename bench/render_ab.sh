#!/usr/bin/env bash
# Render A/B: two or more segheap binaries render the same heap (bench/render_heap.sh's,
# ~715,000 spheres) in both views, interleaved run by run (the host is noisy), and each
# binary's seconds from the snapshot read to the files written are listed per view with
# their median.
# Usage: bench/render_ab.sh BUILD RUNS SEGHEAP_A SEGHEAP_B [...]
# (BUILD gives tests/make_heap_snapshot; a binary outside a checkout needs SEGHEAP_ASSETS)
set -euo pipefail
build=$1; runs=$2; shift 2
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
"$build/tests/make_heap_snapshot" "$dir/heap.snap" 110000 1 >/dev/null
for i in $(seq "$runs"); do
  for k in $(seq $#); do
    bin=${!k}
    for view in front mid; do
      t=$("$bin" render "$dir/heap.snap" --view "$view" --out "$dir/$view.png" | sed -n 's/.*; \([0-9.]*\) s from the read.*/\1/p')
      echo "$k $view $t"
    done
  done
done | sort -k1,1n -k2,2 -k3,3n | awk -v names="$*" '
  BEGIN { split(names, bin, " ") }
  { key = $1 " " $2; v[key, ++n[key]] = $3; order[key] = 1 }
  END {
    for (key in order) {
      split(key, p, " "); m = n[key]
      med = (m % 2) ? v[key, (m + 1) / 2] : (v[key, m / 2] + v[key, m / 2 + 1]) / 2
      line = ""; for (i = 1; i <= m; ++i) line = line " " v[key, i]
      printf "%s %s: median %.3f s, sorted:%s\n", bin[p[1]], p[2], med, line
    }
  }' | sort
