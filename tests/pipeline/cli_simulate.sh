#!/usr/bin/env bash
# `segheap simulate` and `segheap shape info` as a user runs them: outputs, exit codes 2 and 3.
set -u
segheap=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$segheap" simulate "$root/assets/scenarios/validation/drop.toml" --duration 0.02 --out "$work/run" --quiet ||
  fail "simulate exited $?"
[[ $(wc -l <"$work/run/final.csv") -eq 4 ]] || fail "final.csv should hold a header and 3 bodies"
head -1 "$work/run/final.csv" | grep -qx "id,shape,material,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz" || fail "final.csv header"
python3 - "$work/run" <<'PY' || fail "summary/vtk check"
import json, sys, glob, xml.etree.ElementTree as ET
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
for k in ("steps", "time_step", "wall_seconds", "bodies", "spheres", "sphere_steps_per_second", "bodies_lost",
          "contacts_per_sphere", "listed_pairs_per_sphere",
          "final_kinetic_energy", "final_max_body_speed"):
    assert k in s, k
assert s["bodies"] == 3 and s["spheres"] == 8, s
# the fastest body's speed, as final.csv gives the velocities
import csv, math
fastest = max(math.sqrt(float(r["vx"]) ** 2 + float(r["vy"]) ** 2 + float(r["vz"]) ** 2) for r in csv.DictReader(open(d + "/final.csv")))
assert fastest > 0 and abs(s["final_max_body_speed"] - fastest) <= 1e-6 * fastest, (s["final_max_body_speed"], fastest)
pvd = ET.parse(d + "/vtk/spheres.pvd").getroot()
files = [e.get("file") for e in pvd.iter("DataSet")]
assert len(files) >= 2, files
for f in files:
    piece = ET.parse(d + "/vtk/" + f).getroot().find("PolyData/Piece")
    assert piece.get("NumberOfPoints") == "8"
assert len(glob.glob(d + "/snapshots/*.snap")) == len(files)
PY

# a bad scenario: exit 2, one line naming file, line and key
sed 's/^duration = 0.3/duration = 0.3\nspeed = 2/' "$root/assets/scenarios/validation/drop.toml" >"$work/bad.toml"
"$segheap" simulate "$work/bad.toml" --out "$work/bad" 2>"$work/err"
rc=$?
[[ $rc -eq 2 ]] || fail "bad scenario exited $rc"
[[ $(wc -l <"$work/err") -eq 1 ]] && grep -q "bad.toml:5: simulation.speed: unknown key" "$work/err" || fail "$(cat "$work/err")"

# an unstable run: exit 3, one line naming the body and the time
sed 's/^time_step = "auto"/time_step = 2e-4/' "$root/assets/scenarios/validation/drop.toml" >"$work/unstable.toml"
"$segheap" simulate "$work/unstable.toml" --out "$work/unstable" --quiet 2>"$work/err"
rc=$?
[[ $rc -eq 3 ]] || fail "unstable run exited $rc: $(cat "$work/err")"
grep -q "run failed: body [0-9]* .* at t = " "$work/err" || fail "$(cat "$work/err")"

# shape info: the union of two overlapping spheres
printf 'name = "pair"\nspheres = [[0.0, 0.0, 0.0, 1.0e-3], [1.2e-3, 0.0, 0.0, 1.0e-3]]\n' >"$work/pair.toml"
"$segheap" shape info "$work/pair.toml" >"$work/info" || fail "shape info exited $?"
grep -q "union volume" "$work/info" && grep -q "principal inertia" "$work/info" || fail "$(cat "$work/info")"
"$segheap" shape info "$work/missing.toml" 2>/dev/null
[[ $? -eq 2 ]] || fail "shape info on a missing file should exit 2"
# /dev/zero or a folder as a scenario or an include: refused at once, never read (exit 2)
printf 'include = ["/dev/zero"]\n' >"$work/zero.toml"
cat "$root/assets/scenarios/validation/drop.toml" >>"$work/zero.toml"
for bad in /dev/zero "$work" "$work/zero.toml"; do
  timeout 20 "$segheap" simulate "$bad" --out "$work/never" --quiet 2>"$work/err"
  rc=$?
  [[ $rc -eq 2 && $(wc -l <"$work/err") -eq 1 ]] && grep -q "is not a regular file" "$work/err" && [[ ! -e $work/never ]] ||
    fail "simulate $bad: exit $rc, $(cat "$work/err")"
done

# two runs into one folder at once: the second is refused while the first goes on
"$segheap" simulate "$root/assets/scenarios/validation/pour.toml" --duration 0.1 --out "$work/busy" --quiet &
first=$!
for _ in $(seq 100); do [[ -e $work/busy/.segheap.lock ]] && break; sleep 0.05; done
"$segheap" simulate "$root/assets/scenarios/validation/pour.toml" --duration 0.05 --out "$work/busy" --quiet 2>"$work/err"
rc=$?
wait $first || fail "the first of two runs into one folder exited $?"
[[ $rc -eq 2 ]] && grep -q "another segheap command is writing in this folder" "$work/err" || fail "second run into a busy folder: exit $rc, $(cat "$work/err")"
[[ -s $work/busy/final.csv ]] || fail "the first run's results are missing"

# an output name taken by a folder: refused before the run (exit 2, one line), nothing written
mkdir -p "$work/taken/final.csv"
"$segheap" simulate "$root/assets/scenarios/validation/drop.toml" --duration 0.02 --out "$work/taken" --quiet 2>"$work/taken.err"
rc=$?
[[ $rc -eq 2 && $(wc -l <"$work/taken.err") -eq 1 ]] && grep -q "final.csv: is a folder" "$work/taken.err" || fail "folder as final.csv: exit $rc, $(cat "$work/taken.err")"
[[ $(ls -A "$work/taken") == final.csv ]] || fail "folder as final.csv: left $(ls -A "$work/taken")"
mkdir -p "$work/taken-render/front.json"
"$segheap" render "$work/run/final.snap" --out "$work/taken-render/front.png" --quiet 2>"$work/render.err"
rc=$?
[[ $rc -eq 2 ]] && grep -q "front.json: is a folder" "$work/render.err" && [[ ! -e $work/taken-render/front.png ]] ||
  fail "folder as the render's sidecar: exit $rc, $(cat "$work/render.err")"
echo "simulate ok"
