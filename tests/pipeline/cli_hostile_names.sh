#!/usr/bin/env bash
# Names from files and options that a shell or gnuplot would run (material names, layer
# names, labels, the output folder) go through simulate, layers, render, analyse, compare and
# export liggghts as text: every command succeeds, every chart is drawn, nothing runs.
set -u
segheap=$1
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1  # a relative `touch CANARY` that ran would land here or in an output folder
fail=0
source "$here/checks.sh"

cat >hostile.toml <<'TOML'
[simulation]
duration = 0.04
time_step = "auto"
gravity = [0.0, 0.0, -9.81]
seed = 1
domain = { min = [-0.001, -0.001, -0.001], max = [0.021, 0.011, 0.031] }

[[material]]
name = '`touch CANARY` $(touch CANARY) "; system("touch CANARY"); "'
density = 1000.0
shear_modulus = 10e6
poisson_ratio = 0.25

[[material]]
name = "'; system('touch CANARY'); ' @x 100% \\\nshell touch CANARY &"
density = 1000.0
shear_modulus = 10e6
poisson_ratio = 0.25

[[material]]
name = "wall"
density = 1190.0
shear_modulus = 100e6
poisson_ratio = 0.25

[[interaction]]
materials = ['`touch CANARY` $(touch CANARY) "; system("touch CANARY"); "', '`touch CANARY` $(touch CANARY) "; system("touch CANARY"); "']
restitution = 0.3
sliding_friction = 0.5
[[interaction]]
materials = ['`touch CANARY` $(touch CANARY) "; system("touch CANARY"); "', "'; system('touch CANARY'); ' @x 100% \\\nshell touch CANARY &"]
restitution = 0.3
sliding_friction = 0.5
[[interaction]]
materials = ["'; system('touch CANARY'); ' @x 100% \\\nshell touch CANARY &", "'; system('touch CANARY'); ' @x 100% \\\nshell touch CANARY &"]
restitution = 0.3
sliding_friction = 0.5
[[interaction]]
materials = ['`touch CANARY` $(touch CANARY) "; system("touch CANARY"); "', "wall"]
restitution = 0.3
sliding_friction = 0.5
[[interaction]]
materials = ["'; system('touch CANARY'); ' @x 100% \\\nshell touch CANARY &", "wall"]
restitution = 0.3
sliding_friction = 0.5

[[interaction]]
materials = ["wall", "wall"]
restitution = 0.3
sliding_friction = 0.5

[[shape]]
name = '`touch CANARY`'
material = '`touch CANARY` $(touch CANARY) "; system("touch CANARY"); "'
spheres = [[0.0, 0.0, 0.0, 5.0e-4]]
[[shape]]
name = "$(touch CANARY)\nshell touch CANARY"
material = "'; system('touch CANARY'); ' @x 100% \\\nshell touch CANARY &"
spheres = [[0.0, 0.0, 0.0, 5.0e-4]]

[[wall]]
type = "box"
min = [0.0, 0.0, 0.0]
max = [0.02, 0.01, 0.03]
open = ["z+"]
material = "wall"

[[factory]]
region = { type = "box", min = [0.001, 0.001, 0.001], max = [0.019, 0.009, 0.012] }
mix = [{ shape = '`touch CANARY`', count = 250 }, { shape = "$(touch CANARY)\nshell touch CANARY", count = 250 }]
rate = "once"
TOML

out='out $(touch CANARY) `touch CANARY` "q" '"'s'"
"$segheap" simulate hostile.toml --out "$out/run" --quiet >log 2>&1
check simulate '[[ -s "$out/run/final.snap" ]] || { cat log; false; }'
"$segheap" layers "$out/run/final.snap" --bin-mm 2 --min-coverage 0.5 --layer '`touch CANARY`:0:5' \
  --layer '$(touch CANARY) "; system("touch CANARY"); ":5:10' --out "$out/layers" >log 2>&1
check "layers draws its maps" '(( $(ls "$out/layers"/map_*.png 2>/dev/null | wc -l) == 4 )) || { cat log; ls "$out/layers"; false; }'
"$segheap" render "$out/run/final.snap" --px-per-mm 20 --out "$out/front.png" --quiet >log 2>&1 &&
  "$segheap" analyse "$out/front.png" --bin-mm 2 --min-coverage 0.5 --out "$out/front" >log 2>&1
check "render, analyse" '[[ -s "$out/front/result.json" ]] || { cat log; false; }'
"$segheap" compare "$out/front/result.json" "$out/layers/result.json" --label "\`touch CANARY\`" \
  --label '"; system("touch CANARY"); "' --label "'; system('touch CANARY'); '" --out "$out/cmp" >log 2>&1
check "compare draws its chart" '[[ -s "$out/cmp/cov.png" ]] || { cat log; false; }'
"$segheap" export liggghts hostile.toml --out "$out/deck" >log 2>&1
# every line that carries a name is a comment: no command of the deck holds text of a name
check "export liggghts keeps names in comments" \
  '[[ -s "$out/deck/in.segheap" ]] && ! sed "s/#.*//" "$out/deck/in.segheap" | grep -q CANARY && ! grep -q "&\$" "$out/deck/in.segheap" || { cat log; grep -n CANARY "$out/deck/in.segheap"; false; }'
check "nothing ran" '[[ -z $(find "$work" -name "CANARY*") ]] || { find "$work" -name "CANARY*"; false; }'
exit $fail
