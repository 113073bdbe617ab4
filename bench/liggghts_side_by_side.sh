#!/usr/bin/env bash
# segheap and LIGGGHTS on the same work, one after the other in this shell session:
#   bench/liggghts_side_by_side.sh spheres|clumps THREADS_AND_RANKS [EXTRA LIGGGHTS ARGS...]
#   SCENARIO=bench/scenarios/spheres8000.toml bench/liggghts_side_by_side.sh spheres 2 -var n 8000
# Prints each engine's sphere-steps per second, the ratio, and the physical end state of
# both (bed height = highest sphere top, kinetic energy), which must agree before the
# speeds mean anything. Needs `apt-get install -y liggghts` and a Release build in build/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
case=${1:?usage: liggghts_side_by_side.sh spheres|clumps N}
n=${2:-1}
shift 2 || true
deck=$root/../shared/peers/liggghts/in.$case
scenario=${SCENARIO:-$root/bench/scenarios/$case.toml}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# LIGGGHTS, keeping its log and last dump
cp "$deck" "$work/" && mkdir -p "$work/post"
(cd "$work" && if [[ $n == 1 ]]; then liggghts -in "in.$case" "$@" -log log.txt >screen.txt 2>&1
  else mpirun --allow-run-as-root --oversubscribe -np "$n" liggghts -in "in.$case" "$@" -log log.txt >screen.txt 2>&1; fi)
line=$(grep -m1 '^Loop time of' "$work/log.txt")
l_loop=$(awk '{print $4}' <<<"$line"); l_steps=$(awk '{print $9}' <<<"$line"); l_atoms=$(awk '{print $12}' <<<"$line")
l_rate=$(awk -v a="$l_atoms" -v s="$l_steps" -v t="$l_loop" 'BEGIN{printf "%.4g", a*s/t}')

# segheap
"$root/build/segheap" simulate "$scenario" --threads "$n" --quiet --out "$work/segheap"
python3 - "$work" "$l_rate" "$n" "$case" <<'PY'
import glob, json, math, re, sys
work, l_rate, n, case = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4]
s = json.load(open(work + "/segheap/summary.json"))
# LIGGGHTS: the last custom/vtk dump (legacy ASCII): points and the radius field
print(f"{case}, {n} thread(s)/rank(s): segheap {s['sphere_steps_per_second']:.4g} sphere-steps/s, "
      f"LIGGGHTS {l_rate:.4g}; ratio segheap/LIGGGHTS = {s['sphere_steps_per_second'] / l_rate:.2f}", flush=True)
dumps = sorted((f for f in glob.glob(work + "/post/*.vtk") if re.search(r"_(\d+)\.vtk$", f) and "boundingBox" not in f),
               key=lambda f: int(re.findall(r"_(\d+)\.vtk$", f)[0]))
l_top = float("nan")
try:
    # legacy ASCII: "POINTS n float" then xyz; field data "radius 1 n double" then values
    text = open(dumps[-1]).read().split()
    i = text.index("POINTS"); npts = int(text[i + 1]); xyz = list(map(float, text[i + 3:i + 3 + 3 * npts]))
    j = text.index("radius")
    rad = list(map(float, text[j + 4:j + 4 + npts]))
    l_top = max(xyz[3 * a + 2] + rad[a] for a in range(npts))
except (ValueError, IndexError):
    pass
# segheap: from the final snapshot's VTK (sphere centres and radii)
vtps = sorted(glob.glob(work + "/segheap/vtk/*.vtp"))
t = open(vtps[-1]).read()
pts = list(map(float, t.split("<Points>")[1].split(">", 2)[1].split("<")[0].split()))
rads = list(map(float, t.split('Name="radius" format="ascii">')[1].split("<")[0].split()))
s_top = max(pts[3 * a + 2] + rads[a] for a in range(len(rads)))
print(f"  end state: bed top segheap {s_top * 1e3:.2f} mm, LIGGGHTS {l_top * 1e3:.2f} mm; "
      f"segheap final kinetic energy {s['final_kinetic_energy']:.3g} J")
PY
