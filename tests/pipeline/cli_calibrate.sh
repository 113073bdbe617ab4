#!/usr/bin/env bash
# `segheap calibrate rolling` end to end on a tiny heap (800 soft 1 mm spheres in a 3-sphere-deep box): outputs,
# an unreachable target (exit 3, plot written), a reachable one, resume without rerunning,
# a changed scenario refused, an interrupted calibration resumed, bad options.
set -u
segheap=$1
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail=0
source "$here/checks.sh"

cat >tiny.toml <<'TOML'
[simulation]
duration = 0.8
time_step = "auto"
gravity = [0.0, 0.0, -9.81]
seed = 1
domain = { min = [-0.001, -0.001, -0.001], max = [0.031, 0.005, 0.04] }
max_overlap = 0.3
[[material]]
name = "grain"
density = 1000.0
shear_modulus = 1e6
poisson_ratio = 0.25
[[material]]
name = "wall"
density = 1190.0
shear_modulus = 100e6
poisson_ratio = 0.25
[[interaction]]
materials = ["grain", "grain"]
restitution = 0.3
sliding_friction = 0.6
rolling_friction = 0.05
rolling_model = "cdt"
[[interaction]]
materials = ["grain", "wall"]
restitution = 0.3
sliding_friction = 0.5
rolling_friction = 0.05
rolling_model = "cdt"
[[interaction]]
materials = ["wall", "wall"]
restitution = 0.3
sliding_friction = 0.3
[[shape]]
name = "ball"
material = "grain"
spheres = [[0.0, 0.0, 0.0, 5e-4]]
[[wall]]
type = "box"
min = [0.0, 0.0, 0.0]
max = [0.03, 0.004, 0.04]
open = ["z+"]
material = "wall"
[[factory]]
region = { type = "box", min = [0.014, 0.0005, 0.02], max = [0.016, 0.0035, 0.03] }
mix = [{ shape = "ball", count = 800 }]
rate = 4000
velocity = [0.0, 0.0, -0.2]
[stop]
settled = { kinetic_energy_per_body = 1e-9, for = 0.02, after_insertion = true }
TOML

# a target no value reaches: exit 3, said plainly, the plot and json still written
"$segheap" calibrate rolling tiny.toml --target-angle 89 --values 0,0.1,0.3 --out cal >log 2>&1
rc=$?
check "unreachable target: exit 3" '[[ $rc -eq 3 ]] || { cat log; false; }'
check "unreachable target: said with the range reached" 'grep -q "not calibrated: .*range reached" log || { cat log; false; }'
check "unreachable target: plot and json written, no include" '[[ -s cal/calibration.png && -s cal/calibration.json && ! -e cal/rolling-calibrated.toml ]]'
check "three heaps, each a simulate folder" '(( $(ls -d cal/runs/mu-*/ | wc -l) == 3 )) && [[ -s cal/runs/mu-0.1000/summary.json && -s cal/runs/mu-0.1000/scenario.toml ]]'
check "the angle grows with rolling friction" \
  '[[ $(json cal/calibration.json "int(d[\"values\"][0][\"angle\"] < d[\"values\"][2][\"angle\"] - 2)") == 1 ]] || cat cal/calibration.json'

# a target inside the range: the heaps already ran, so only the check heap runs now
target=$(json cal/calibration.json "round((d['values'][0]['angle'] + 2 * d['values'][2]['angle']) / 3, 2)")
"$segheap" calibrate rolling tiny.toml --target-angle "$target" --values 0,0.1,0.3 --out cal >log 2>&1
rc=$?
check "reachable target ($target deg): exit 0" '[[ $rc -eq 0 ]] || { cat log; false; }'
check "finished heaps are not rerun" '(( $(grep -c "done before" log) == 3 )) && ! grep -q "mu_r 0.1000: started" log'
check "calibrated value inside the range, check heap ran" \
  '[[ $(json cal/calibration.json "int(0 < d[\"mu_r\"] < 0.3 and d[\"check\"] is not None and d[\"solution\"][\"status\"] == \"found\")") == 1 ]]'
mu=$(json cal/calibration.json "d['mu_r']")
check "include file carries the calibrated value on the particle pairs" \
  '(( $(grep -c "rolling_friction = " cal/rolling-calibrated.toml) == 2 )) && grep -q "^\[\[interaction\]\]" cal/rolling-calibrated.toml'
# the include file works in place of the scenario's interactions
python3 - <<'PY'
import re
s = open("tiny.toml").read()
s = re.sub(r'\[\[interaction\]\].*?(?=\[\[shape\]\])', '', s, flags=re.S)
open("tiny-calibrated.toml", "w").write('include = ["cal/rolling-calibrated.toml"]\n' + s)
PY
"$segheap" simulate tiny-calibrated.toml --out incl --duration 0.001 --quiet >log 2>&1
check "a scenario including rolling-calibrated.toml loads and runs" '[[ -s incl/final.snap ]] || { cat log; false; }'

# the scenario changed under a finished calibration: refused, nothing rerun
sed -i 's/sliding_friction = 0.6/sliding_friction = 0.55/' tiny.toml
"$segheap" calibrate rolling tiny.toml --target-angle "$target" --values 0,0.1,0.3 --out cal >log 2>err
rc=$?
check "changed scenario refused (exit 2, one line naming the run's scenario.toml)" \
  '[[ $rc -eq 2 && $(wc -l <err) -eq 1 ]] && grep -q "scenario.toml: holds another scenario" err || { cat err; false; }'

"$segheap" calibrate rolling tiny.toml --target-angle 10 --values 0,0.3 --out cal3 >/dev/null 2>err3
check "two values are refused for a line (it needs three)" '[[ $? -eq 2 && ! -e cal3 ]] && grep -q "\-\-values" err3'

# interrupted while the heaps run: exit 1, checkpoints kept; the same command finishes them
"$segheap" calibrate rolling tiny.toml --target-angle "$target" --values 0,0.1,0.3 --out cal2 >log2 2>&1 &
pid=$!
for _ in $(seq 300); do grep -qs "^t = " cal2/runs/mu-0.0000/progress.log && break; sleep 0.1; done
kill -INT $pid
wait $pid
rc=$?
check "interrupted: exit 1, checkpoints kept" '[[ $rc -eq 1 ]] && ls cal2/runs/*/checkpoint.bin >/dev/null 2>&1 || { cat log2; ls -R cal2; false; }'
"$segheap" calibrate rolling tiny.toml --target-angle "$target" --values 0,0.1,0.3 --out cal2 >log2 2>&1
rc=$?
check "re-run resumes the interrupted heaps and finishes" \
  '[[ $rc -eq 0 || $rc -eq 3 ]] && grep -q "resumed from its checkpoint" log2 && [[ -s cal2/calibration.json ]] || { cat log2; false; }'

# calibrate clumps: the same tiny heap poured as single spheres and as three-sphere clumps
python3 - <<'PY'
s = open("tiny.toml").read()
s = s.replace('[[wall]]', '[[shape]]\nname = "tri"\nmaterial = "grain"\n'
              'spheres = [[-4e-4, 0.0, 0.0, 4e-4], [0.0, 0.0, 0.0, 4e-4], [4e-4, 0.0, 0.0, 4e-4]]\n[[wall]]', 1)
s = s.replace('count = 800', 'count = 300')
open("clumps.toml", "w").write(s)
open("two.toml", "w").write(s.replace('mix = [{ shape = "ball", count = 300 }]',
                                      'mix = [{ shape = "ball", count = 150 }, { shape = "tri", count = 150 }]'))
PY
"$segheap" calibrate clumps clumps.toml --shapes ball,tri --out clumps >log 2>&1
rc=$?
check "calibrate clumps: exit 0, json and chart" '[[ $rc -eq 0 && -s clumps/clumps.json && -s clumps/clumps.png ]] || { cat log; false; }'
check "calibrate clumps: spheres per clump and cost per shape" \
  '[[ $(json clumps/clumps.json "[(r[\"shape\"], r[\"spheres_per_clump\"], r[\"bodies\"], r[\"steps\"] > 0) for r in d[\"shapes\"]]") == "[(\x27ball\x27, 1.0, 300, True), (\x27tri\x27, 3.0, 300, True)]" ]] || cat clumps/clumps.json'
source "$here/expect_refusal.sh"
expect_refusal clumps-unknown "TAED-77" "$work/c1" calibrate clumps clumps.toml --shapes TAED-77
expect_refusal clumps-two-poured "pour one shape" "$work/c2" calibrate clumps two.toml --shapes tri
expect_refusal rolling-target "--target-angle" "$work/c3" calibrate rolling tiny.toml --target-angle 95
expect_refusal rolling-fit "--fit" "$work/c4" calibrate rolling tiny.toml --target-angle 30 --fit cubic
expect_refusal rolling-values "--values" "$work/c5" calibrate rolling tiny.toml --target-angle 30 --values 0.1,-0.2,0.3
exit $fail
