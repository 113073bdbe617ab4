#!/usr/bin/env bash
# The engine's rate against the size of the state, one chart: build/bench/bench_scaling at 1
# and at 2 threads (spheres and five-sphere clumps, 2,000 to 700,000 spheres), then
# sphere-steps per second against spheres on a log axis.
#   bench/scaling.sh [OUT_DIR]          (default build/bench/scaling: 1.csv, 2.csv, scaling.png)
#   CSV_1=a.csv CSV_2=b.csv bench/scaling.sh OUT_DIR     draws from earlier runs instead
# Needs an otherwise idle machine (a Release build in build/, gnuplot).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-$root/build/bench/scaling}
mkdir -p "$out"
for t in 1 2; do
  var=CSV_$t
  if [[ -n ${!var:-} ]]; then cp "${!var}" "$out/$t.csv"; else "$root/build/bench/bench_scaling" "$t" "$out/$t.csv"; fi
done
# one data block per series (kind, threads): spheres, sphere-steps/s
for t in 1 2; do
  for kind in spheres clumps; do
    awk -F, -v k="$kind" 'NR > 1 && $1 == k { print $2, $4 }' "$out/$t.csv" >"$out/$kind-$t.dat"
  done
done
# (run in the output folder: no path is written into the gnuplot script)
(cd "$out" && gnuplot) <<GP
set terminal pngcairo size 900,560 font "DejaVu Sans,11"
set output "scaling.png"
set title "segheap: rate against the size of the state (bed at rest, 300 steps per size)"
set logscale x
set xlabel "spheres"
set ylabel "sphere-steps per second"
set format x "%.0s%c"
set yrange [0:*]
set key bottom left
set grid
plot "spheres-1.dat" using 1:2 with linespoints lw 2 title "spheres, 1 thread", \
     "spheres-2.dat" using 1:2 with linespoints lw 2 title "spheres, 2 threads", \
     "clumps-1.dat" using 1:2 with linespoints lw 2 dt 2 title "5-sphere clumps, 1 thread", \
     "clumps-2.dat" using 1:2 with linespoints lw 2 dt 2 title "5-sphere clumps, 2 threads"
GP
echo "$out/scaling.png"
