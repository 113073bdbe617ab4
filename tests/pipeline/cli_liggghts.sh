#!/usr/bin/env bash
# LIGGGHTS round trip: export a small two-species pour (tests/scenarios/liggghts-pour.toml),
# run the deck with `mpirun -np 2 liggghts`, import its dumps and render and analyse the
# result as any segheap run; and a clump deck's settled stop against segheap's. Skipped
# (exit 77) when liggghts or mpirun is not installed; scripts/install-deps.sh installs both.
set -u
segheap=$1 src=$2
if ! command -v liggghts >/dev/null || ! command -v mpirun >/dev/null; then
  echo "SKIP: liggghts or mpirun not installed (apt-get install liggghts mpi-default-bin)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
check() {  # check NAME CONDITION-COMMAND...
  local name=$1
  shift
  if "$@"; then echo "ok   $name"; else echo "FAIL $name"; fail=1; fi
}

"$segheap" export liggghts "$src/tests/scenarios/liggghts-pour.toml" --out "$work/deck" >"$work/export.log" ||
  { echo "FAIL export"; cat "$work/export.log"; exit 1; }
check "export wrote the deck, the map and the box mesh" test -s "$work/deck/in.segheap" -a -s "$work/deck/segheap-map.json" -a -s "$work/deck/wall1-box_faces.stl"
check "deck header names segheap and the scenario" grep -q "exported by segheap .* from .*liggghts-pour.toml" "$work/deck/in.segheap"

(cd "$work/deck" && mpirun --allow-run-as-root --oversubscribe -np 2 liggghts -in in.segheap -log log.txt >screen.txt 2>&1)
rc=$?
if [[ $rc -ne 0 || ! -s $work/deck/post/final.liggghts ]]; then
  echo "FAIL liggghts run (exit $rc)"; grep -m3 ERROR "$work/deck/screen.txt"; exit 1
fi
echo "ok   liggghts on 2 ranks: $(grep -m1 '^Loop time' "$work/deck/log.txt")"

"$segheap" import liggghts "$work/deck/post/final.liggghts" --out "$work/final.snap" >"$work/import.log" ||
  { echo "FAIL import"; cat "$work/import.log"; exit 1; }
echo "ok   import: $(cat "$work/import.log")"
check "every inserted clump came back as a body (240 of 240)" grep -q " 240 bodies from 1560 spheres" "$work/import.log"
# the periodic dumps import too, one step picked out of several files (step 0 is before insertion)
mid=$(ls "$work"/deck/post/dump.*.liggghts | sed 's/.*dump\.\([0-9]*\)\.liggghts/\1/' | sort -n | sed -n 2p)
"$segheap" import liggghts "$work"/deck/post/dump.*.liggghts --step "$mid" --out "$work/mid.snap" >"$work/import-mid.log" 2>&1
check "import of step $mid out of 3 dump files" grep -q "step $mid (t = 0.04 s) of 3 in the dumps, 240 bodies" "$work/import-mid.log"

"$segheap" repose "$work/final.snap" --json >"$work/repose.json" || { echo "FAIL repose"; fail=1; }
python3 - "$work/repose.json" <<'PY' || fail=1
import json, sys
r = json.load(open(sys.argv[1]))
# the bed LIGGGHTS formed: 240 clumps in a 12 x 6 mm box stack ~4-6 mm high (the walls held them)
ok = 3.0 < r["peak_height_mm"] < 8.0
print(("ok  " if ok else "FAIL") + f" bed from LIGGGHTS: top {r['peak_height_mm']:.2f} mm")
sys.exit(0 if ok else 1)
PY

"$segheap" render "$work/final.snap" --view front --px-per-mm 40 --out "$work/front.png" >"$work/render.log" ||
  { echo "FAIL render"; cat "$work/render.log"; exit 1; }
"$segheap" analyse "$work/front.png" --bin-mm 2 --min-coverage 0.5 --out "$work/an" >"$work/analyse.log" ||
  { echo "FAIL analyse"; cat "$work/analyse.log"; exit 1; }
python3 - "$work/an/result.json" <<'PY' || fail=1
import json, sys
r = json.load(open(sys.argv[1]))
names = [s["name"] for s in r["species"]]
means = [s["mean"] for s in r["species"]]
ok = names == ["TAED", "BP"] and r["bins_used"] >= 6 and abs(sum(means) - 1) < 1e-9 and all(0.1 < m < 0.9 for m in means)
print(("ok  " if ok else "FAIL") + f" render -> analyse: species {names}, means {[round(m, 3) for m in means]}, {r['bins_used']} bins")
sys.exit(0 if ok else 1)
PY

"$segheap" layers "$work/final.snap" --bin-mm 2 --layer front:0:3 --layer back:3:6 --min-coverage 0.5 --out "$work/layers" \
  >"$work/layers.log" 2>&1 || { echo "FAIL layers"; cat "$work/layers.log"; fail=1; }
python3 - "$work/layers/result.json" <<'PY' || fail=1
import json, sys
r = json.load(open(sys.argv[1]))
layers = r["layers"] if "layers" in r else [r]
n = sum(l["bodies_in_layer"] for l in layers)
ok = n == 240
print(("ok  " if ok else "FAIL") + f" layers on the imported snapshot: {n} bodies in the two layers (240 expected)")
sys.exit(0 if ok else 1)
PY

# a clump deck that stops by `settled` stops when the bodies have come to rest, as segheap's own
# run of the same scenario does (the deck once measured its bodies with ke/atom, which reads 0
# for multisphere atoms, and stopped with clumps still falling)
sed -e "s|\"materials/|\"$src/assets/materials/|g" -e "s|file = \"clumps/|file = \"$src/assets/clumps/|" \
    -e 's/^duration = .*/duration = 0.3/' "$src/tests/scenarios/liggghts-pour.toml" >"$work/settle.toml"
printf '\n[stop]\nsettled = { kinetic_energy_per_body = 1e-9, after_insertion = true }\n' >>"$work/settle.toml"
"$segheap" simulate "$work/settle.toml" --out "$work/settle-seg" --quiet --threads 1 &&
  "$segheap" export liggghts "$work/settle.toml" --out "$work/settle-deck" >/dev/null &&
  (cd "$work/settle-deck" && mpirun --allow-run-as-root --oversubscribe -np 2 liggghts -in in.segheap -log log.txt >screen.txt 2>&1) ||
  { echo "FAIL settled runs"; fail=1; }
python3 - "$work/settle-seg/summary.json" "$work/settle-deck/log.txt" <<'PY' || fail=1
import json, re, sys
s = json.load(open(sys.argv[1]))
dt = s["time_step"]
rows = [l.split() for l in open(sys.argv[2]) if re.match(r"^\s+\d+\s+\d+\s+[-0-9.e+]+\s+[-0-9.e+]+\s+[-0-9.e+]+\s*$", l)]
step, ke = int(rows[-1][0]), (float(rows[-1][2]) + float(rows[-1][3])) / 240
t_lig, t_seg = step * dt, s["simulated_s"]
ok = s["stop_reason"] == "settled" and ke < 1e-9 and 0.6 < t_lig / t_seg < 1.4
print(("ok  " if ok else "FAIL") + f" settled stop: LIGGGHTS at {t_lig:.3f} s ({ke:.2g} J per body), segheap at {t_seg:.3f} s")
sys.exit(0 if ok else 1)
PY

# a dump that does not fit the map is refused with one line
source "$(dirname "$0")/expect_refusal.sh"
sed 's/^\([0-9]* \)1 /\17 /' "$work/deck/post/final.liggghts" >"$work/deck/post/badtype.liggghts"
expect_refusal "atom type not in the map" "has type 7" "$work/bad.snap" import liggghts "$work/deck/post/badtype.liggghts"
head -c 2000 "$work/deck/post/final.liggghts" >"$work/deck/post/cut.liggghts"
expect_refusal "truncated dump" "cut.liggghts" "$work/bad.snap" import liggghts "$work/deck/post/cut.liggghts"
awk 'prev == "ITEM: NUMBER OF ATOMS" { $0 = "1000000000000" } { prev = $0; print }' "$work/deck/post/final.liggghts" >"$work/deck/post/huge.liggghts"
expect_refusal "dump claiming 10^12 atoms" "huge.liggghts:9: claims 1000000000000 atoms, more rows than" "$work/bad.snap" import liggghts "$work/deck/post/huge.liggghts"
expect_refusal "device as a dump" "/dev/zero: is not a regular file" "$work/bad.snap" import liggghts /dev/zero --map "$work/deck/segheap-map.json"
exit $fail
