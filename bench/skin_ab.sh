#!/usr/bin/env bash
# One skin against per-sphere skins on the same heap: the scenario as it is (A) and with
# `skin = WIDEST` and `skin_min = NARROWEST` set in [simulation] (B).
#   bench/skin_ab.sh SCENARIO WIDEST NARROWEST [SECONDS] [STRETCH_S]
#   bench/skin_ab.sh assets/scenarios/paper-rolling.toml 5.29e-4 1.32e-4 300 0.015
# A and B first run side by side from t = 0, one thread each, for SECONDS of wall time (default
# 300), and are stopped by SIGTERM (a checkpoint each); the simulated time each reached says
# which went further in the same time. Then each resumes from its own checkpoint for STRETCH_S
# simulated seconds (default 0.015) on 2 threads, A B A B, one at a time: sphere-steps per
# second, listed pairs and contacts per sphere of those stretches. Run it with nothing else on
# the machine. Needs a Release build in build/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
scenario=${1:?usage: skin_ab.sh SCENARIO WIDEST NARROWEST [SECONDS] [STRETCH_S]}
widest=${2:?}; narrowest=${3:?}; seconds=${4:-300}; stretch=${5:-0.015}
bin=$root/build/segheap
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# the scenarios in a copy of the assets, so that their includes resolve as shipped
cp -r "$root/assets" "$work/assets"
name=$(basename "$scenario" .toml)
cp "$scenario" "$work/assets/scenarios/$name-A.toml"
python3 - "$scenario" "$work/assets/scenarios/$name-B.toml" "$widest" "$narrowest" <<'PY'
import re, sys
src, dst, widest, narrowest = sys.argv[1:]
text = open(src).read()
head, sep, rest = text.partition("[simulation]\n")
if not sep:
    sys.exit(f"skin_ab.sh: {src}: no [simulation] table")
body, nxt, tail = rest.partition("\n[")
body = "\n".join(l for l in body.split("\n") if not re.match(r"\s*(skin|skin_min|skin_steps)\s*=", l))
open(dst, "w").write(head + sep + f"skin = {widest}\nskin_min = {narrowest}\n" + body + nxt + tail)
PY
cd "$work"
for v in A B; do
  timeout -s TERM "$seconds" "$bin" simulate "assets/scenarios/$name-$v.toml" --threads 1 --duration 1000 \
    --checkpoint-every 100000 --quiet --out "run-$v" >/dev/null 2>"run-$v.log" &
done
wait || true
# the simulated time each reached, from simulate's own line ("interrupted at t = T s; checkpoint written")
for v in A B; do
  t=$(sed -n 's/.*interrupted at t = \([0-9.e+-]*\) s.*/\1/p' "run-$v.log")
  [[ -n $t && -f run-$v/checkpoint.bin ]] || { echo "skin_ab.sh: $v left no checkpoint:" >&2; cat "run-$v.log" >&2; exit 1; }
  echo "$t" > "t-$v"
  echo "$v: t = $t s after the side-by-side stretch"
done
for round in 1 2; do
  for v in A B; do
    rm -rf "r-$v" && mkdir "r-$v" && cp "run-$v/checkpoint.bin" "r-$v/"
    until_s=$(python3 -c "print(float(open('t-$v').read()) + $stretch)")
    "$bin" simulate --resume "r-$v" --duration "$until_s" --threads 2 --quiet >/dev/null
    python3 - "$v" "r-$v/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[2]))
print(f"{sys.argv[1]}: {s['spheres']} spheres, {s['sphere_steps_per_second']:.3g} sphere-steps/s, "
      f"{s['listed_pairs_per_sphere']:.2f} listed pairs and {s['contacts_per_sphere']:.3f} contacts per sphere")
PY
  done
done
