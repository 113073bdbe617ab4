#!/usr/bin/env bash
# The sphere model's angle of repose against heap size in the paper's 191 x 16 mm box:
# assets/scenarios/paper-rolling.toml (funnel, Table 1 materials, Table 3 rolling friction)
# with TAED-1 spheres only and N bodies, one heap per N, run one after the other at the
# given thread count. Prints one table row per heap (flanks, peak height, steps, wall time).
#   bench/repose_vs_size.sh OUT_DIR [THREADS] [N ...]      (default: 2 threads, 2000 8000 32000)
# Resumable: a heap whose folder holds summary.json is not run again; an interrupted one
# continues from its checkpoint.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:?usage: repose_vs_size.sh OUT_DIR [THREADS] [N ...]}
threads=${2:-2}
shift $(( $# >= 2 ? 2 : $# ))
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(2000 8000 32000)
segheap=${SEGHEAP:-$root/build/segheap}
mkdir -p "$out"

for n in "${sizes[@]}"; do
  run="$out/TAED-$n"
  scenario="$out/TAED-$n.toml"
  # one species, N bodies; everything else as the paper's rolling heap
  sed -e "s|^mix = .*|mix = [{ shape = \"TAED-1\", count = $n }]|" \
      -e '/^\[\[shape\]\]$/{N;/bp-1/d;}' \
      -e "s|^directory = .*|directory = \"$run\"|" \
      -e "s|^checkpoint_every = .*|checkpoint_every = 120|" \
      "$root/assets/scenarios/paper-rolling.toml" > "$scenario"
  if [ -f "$run/summary.json" ]; then :
  elif [ -f "$run/checkpoint.bin" ]; then
    "$segheap" simulate --resume "$run" --threads "$threads" --quiet
  else
    "$segheap" simulate "$scenario" --out "$run" --threads "$threads" --quiet
  fi
done

printf '| bodies | left | right | mean | peak mm | steps | wall s |\n| --- | --- | --- | --- | --- | --- | --- |\n'
for n in "${sizes[@]}"; do
  run="$out/TAED-$n"
  python3 - "$run" "$n" <<'EOF'
import json, sys, os
run, n = sys.argv[1], sys.argv[2]
s = json.load(open(os.path.join(run, "summary.json")))
a = s.get("angle_of_repose") or {}
ang = lambda k: (a.get(k) or {}).get("angle_deg")
l, r = ang("left"), ang("right")
both = [v for v in (l, r) if v is not None]
f = lambda v: "-" if v is None else "%.1f" % v
print("| %s | %s | %s | %s | %s | %d | %.0f |" % (n, f(l), f(r), f(sum(both) / len(both) if both else None),
      f(a.get("peak_height_mm")), s["steps"], s["wall_seconds"]))
EOF
done
