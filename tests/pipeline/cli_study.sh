#!/usr/bin/env bash
# `segheap study` end to end on the shipped tiny study (assets/studies/tiny.toml): two models,
# the rolling one calibrated to the clumped heap's angle, views, layers, baselines, compare,
# maps and findings; a re-run resumes without running a heap; a changed study is refused;
# heaps given as snapshots, an experiment photo analysed with --unmix, a grey one with a
# grey-level profile and a JPEG of a see-through species with --transparent; bad study files are one-line errors with nothing run.
set -u
segheap=$1 root=$2
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail=0
source "$here/checks.sh"

"$segheap" study "$root/assets/studies/tiny.toml" --out st >log 2>&1
rc=$?
check "tiny study: exit 0" '[[ $rc -eq 0 ]] || { tail -20 log; false; }'
check "tiny study: outputs" '[[ -s st/study.json && -s st/maps.png && -s st/comparison/cov.png && -s st/calibration/ROLLING/calibration.json \
  && -s st/CLUMPED/front-view/result.json && -s st/ROLLING/layers/result.json && -s st/runs/ROLLING/final.snap ]]'
check "tiny study: both models measured, every part with its baseline" \
  '[[ $(json st/study.json "all(m[\"angle_of_repose\"][\"mean\"] > 0 and all(len(m[p][\"species\"]) == 2 and all(s[\"cov\"] > 0 for s in m[p][\"species\"]) and all(s[\"cov\"] > 0 for s in m[p][\"baseline\"][\"species\"]) for p in (\"front_view\", \"front_layer\", \"middle_layer\")) for m in d[\"models\"])") == True ]] || cat st/study.json'
check "tiny study: the rolling model calibrated to the clumped angle" \
  '[[ $(json st/study.json "[m for m in d[\"models\"] if m[\"name\"] == \"ROLLING\"][0][\"calibration\"][\"target_angle\"] == [m for m in d[\"models\"] if m[\"name\"] == \"CLUMPED\"][0][\"angle_of_repose\"][\"mean\"]") == True ]]'
check "tiny study: findings table printed and stored" \
  'grep -q "ROLLING / CLUMPED front-view CoV" log && [[ $(json st/study.json "len(d[\"findings\"]) >= 10 and all(\"beyond_scatter\" in f for f in d[\"findings\"])") == True ]]'
cp st/study.json first.json

"$segheap" study "$root/assets/studies/tiny.toml" --out st >log 2>&1
check "re-run: no heap is run again, same figures" \
  '[[ $? -eq 0 ]] && ! grep -q ": started in" log && (( $(grep -c "done before" log) == 6 )) && [[ "$(json st/study.json "d[\"findings\"]")" == "$(json first.json "d[\"findings\"]")" ]] || { cat log; false; }'

# the same study at another scale changes every heap: refused, nothing rerun
"$segheap" study "$root/assets/studies/tiny.toml" --out st --scale 0.9 --quiet >/dev/null 2>err
check "changed study refused (exit 2, one line)" '[[ $? -eq 2 && $(wc -l <err) -eq 1 ]] && grep -q "holds another scenario" err || { cat err; false; }'

# models given by heaps formed elsewhere: the tiny study's own final snapshots, analysed as they
# are (nothing run) with the same settings, give the same figures; a summary.json beside
# final.snap gives the cost
cp "$root/assets/studies/tiny.toml" tiny.toml
sed -e '/^scenario = /d' -e '/^calibrate = /d' tiny.toml | awk '
  /^name = "CLUMPED"/ { print; print "snapshot = \"st/runs/CLUMPED/final.snap\""; next }
  /^name = "ROLLING"/ { print; print "snapshot = [\"st/runs/ROLLING/final.snap\"]"; print "reference = \"CLUMPED\""; next }
  { print }' >heaps.toml
"$segheap" study heaps.toml --out sh >log2 2>&1
check "study of snapshots: exit 0, no heap run" '[[ $? -eq 0 ]] && ! grep -q "started in" log2 && [[ ! -e sh/runs ]] || { cat log2 heaps.toml; false; }'
check "study of snapshots: the same CoVs and angles as the study that formed them" \
  '[[ "$(json sh/study.json "[(m[\"angle_of_repose\"], m[\"front_view\"], m[\"front_layer\"], m[\"middle_layer\"]) for m in d[\"models\"]]")" == "$(json st/study.json "[(m[\"angle_of_repose\"], m[\"front_view\"], m[\"front_layer\"], m[\"middle_layer\"]) for m in d[\"models\"]]")" ]]'
check "study of snapshots: the reference gives the ratio findings; the cost read from summary.json" \
  'grep -q "ROLLING / CLUMPED front-view CoV" log2 && [[ $(json sh/study.json "all(m[\"wall_seconds\"] > 0 and m[\"scenario\"] is None for m in d[\"models\"])") == True ]]'

# an experiment photo (a photo-style render of the clumped heap, through its truth corners),
# analysed with --unmix shares as the study file asks: in study.json, compared, and in the findings
"$segheap" render st/runs/CLUMPED/final.snap --style photo --px-per-mm 20 --out lab.png --quiet
corners=$(json lab.truth.json "';'.join('%g,%g' % tuple(c) for c in d['corners_px'])")
box=$(json lab.truth.json "', '.join('%g' % v for v in d['box_mm'])")
{ cat heaps.toml; printf '\n[experiment]\nphoto = "lab.png"\ncorners = "%s"\nbox_mm = [%s]\nunmix = "shares"\n' "$corners" "$box"; } >exp.toml
"$segheap" study exp.toml --out se >log3 2>&1
check "study with an experiment photo: exit 0, analysed with --unmix shares, in the findings" \
  '[[ $? -eq 0 && -s se/experiment/result.json ]] && [[ $(json se/experiment/result.json "d[\"unmix\"][\"mode\"]") == shares ]] &&
   [[ $(json se/study.json "d[\"experiment\"] is not None and any(\"experiment CoV\" in f[\"claim\"] for f in d[\"findings\"])") == True ]] || { tail -20 log3; false; }'

# a grey camera's photo with the grey-level profile the study file names: split at its own level
"$segheap" render st/runs/CLUMPED/final.snap --style photo --grey --px-per-mm 20 --out lab-grey.png --quiet
{ cat heaps.toml; printf '\n[experiment]\nphoto = "lab-grey.png"\ncorners = "%s"\nbox_mm = [%s]\nprofile = "%s"\ngrey_threshold = "auto"\n' \
    "$corners" "$box" "$root/assets/profiles/bp-taed-grey.toml"; } >exp-grey.toml
"$segheap" study exp-grey.toml --out sg >log4 2>&1
check "study with a grey experiment photo: its profile, split at the photo's own grey level" \
  '[[ $? -eq 0 ]] && [[ $(json sg/experiment/result.json "d[\"grey_split\"][\"light\"] == \"BP\" and \"grey\" in d[\"profile\"][\"name\"].lower()") == True ]] || { tail -20 log4; false; }'

# the experiment's glare reference reaches analyse (the grey photo stands in for its own empty
# box here: this checks the key's way through, not the veil, which cli_photo_faults tests)
{ cat heaps.toml; printf '\n[experiment]\nphoto = "lab-grey.png"\ncorners = "%s"\nbox_mm = [%s]\nprofile = "%s"\ngrey_threshold = 128\nglare_reference = "lab-grey.png"\n' \
    "$corners" "$box" "$root/assets/profiles/bp-taed-grey.toml"; } >exp-glare.toml
"$segheap" study exp-glare.toml --out sgl >log6 2>&1
check "study with an experiment's glare reference: analyse reads the veil from it" \
  '[[ $? -eq 0 ]] && [[ $(json sgl/experiment/result.json "\"lab-grey.png\" in d[\"glare\"][\"veil_from\"]") == True ]] || { tail -20 log6; false; }'

# a see-through species photographed as a camera's JPEG: split as analyse --transparent splits it,
# the photo's colour upsampled guided by its brightness
"$segheap" render st/runs/CLUMPED/final.snap --style photo --px-per-mm 20 --transparent TAED=0.3 --out lab-see.jpg --quiet
see_corners=$(json lab-see.truth.json "';'.join('%g,%g' % tuple(c) for c in d['corners_px'])")
{ cat heaps.toml; printf '\n[experiment]\nphoto = "lab-see.jpg"\ncorners = "%s"\nbox_mm = [%s]\nunmix = "shares"\ntransparent = "TAED"\n' \
    "$see_corners" "$box"; } >exp-see.toml
"$segheap" study exp-see.toml --out sv >log5 2>&1
check "study with a see-through species in a JPEG: split, its colour upsampled guided" \
  '[[ $? -eq 0 ]] && [[ $(json sv/experiment/result.json "d[\"transparent\"][\"species\"] == \"TAED\" and d[\"jpeg_colour\"][\"upsampling\"] == \"guided\"") == True ]] || { tail -20 log5; false; }'

source "$here/expect_refusal.sh"
cp "$root"/assets/studies/tiny-*.toml .
study() { printf 'name = "t"\n%s\n[[model]]\nname = "A"\nscenario = "tiny-clumped.toml"\n[[model]]\nname = "B"\nscenario = "%s"\n%s\n' "$1" "$2" "$3" >"$4"; }
study "" tiny-rolling.toml 'calibrate = { target = "C" }' bad-target.toml
study "" tiny-rolling.toml 'calibrate = { target = "B" }' self-target.toml
study "" nope.toml "" missing.toml
study "scale = 0" tiny-rolling.toml "" scale0.toml
study "scale = 1.5" tiny-rolling.toml "" scale2.toml
study "replicas = 0" tiny-rolling.toml "" replicas.toml
study "colour = 1" tiny-rolling.toml "" unknown.toml
study "" tiny-rolling.toml 'calibrate = { target = "A", values = [0.1, 1.5, 0.3] }' values.toml
printf 'name = "t"\n[[model]]\nname = "A"\nscenario = "tiny-clumped.toml"\nsnapshot = "x.snap"\n' >both.toml
printf 'name = "t"\n[[model]]\nname = "A"\nsnapshot = ["st/runs/CLUMPED/final.snap", "gone.snap"]\n' >nosnap.toml
printf 'name = "t"\n[[model]]\nname = "A"\nsnapshot = "st/runs/CLUMPED/final.snap"\ncalibrate = { target = 30 }\n' >snapcal.toml
printf 'name = "t"\n[[model]]\nname = "A"\nsnapshot = "st/runs/CLUMPED/final.snap"\nreference = "Z"\n' >badref.toml
{ cat heaps.toml; printf '\n[experiment]\nphoto = "lab.png"\ncorners = "0,10;10,10;10,0;0,0"\nbox_mm = [10, 10]\nunmix = 1\n'; } >badunmix.toml
expect_refusal study-scenario-and-snapshot "not both" "$work/o11" study both.toml
expect_refusal study-missing-snapshot "no such snapshot file 'gone.snap'" "$work/o12" study nosnap.toml
expect_refusal study-snapshot-calibrated "cannot be calibrated" "$work/o13" study snapcal.toml
expect_refusal study-bad-reference "reference names no other model ('Z')" "$work/o14" study badref.toml
expect_refusal study-bad-unmix 'experiment.unmix: expected true, false, "labels" or "shares"' "$work/o15" study badunmix.toml
{ cat heaps.toml; printf '\n[experiment]\nphoto = "lab.png"\ncorners = "0,10;10,10;10,0;0,0"\nbox_mm = [10, 10]\ngrey_threshold = 300\n'; } >badgrey.toml
{ cat heaps.toml; printf '\n[experiment]\nphoto = "lab.png"\ncorners = "0,10;10,10;10,0;0,0"\nbox_mm = [10, 10]\nprofile = "none.toml"\n'; } >badprofile.toml
expect_refusal study-bad-grey "experiment.grey_threshold: expected auto, profile or a grey level 0-254, got '300'" "$work/o16" study badgrey.toml
expect_refusal study-bad-profile "experiment.profile: no such profile 'none.toml'" "$work/o17" study badprofile.toml
{ cat heaps.toml; printf '\n[experiment]\nphoto = "lab.png"\ncorners = "0,10;10,10;10,0;0,0"\nbox_mm = [10, 10]\ntransparent = "TAED=1.5"\n'; } >badsee.toml
{ cat heaps.toml; printf '\n[experiment]\nphoto = "lab.png"\ncorners = "0,10;10,10;10,0;0,0"\nbox_mm = [10, 10]\njpeg_colour = "fancy"\n'; } >badjpeg.toml
expect_refusal study-bad-transparent "experiment.transparent: the share in NAME=SHARE must lie between 0 and 1, got 'TAED=1.5'" "$work/o18" study badsee.toml
{ cat heaps.toml; printf '\n[experiment]\nphoto = "lab.png"\ncorners = "0,10;10,10;10,0;0,0"\nbox_mm = [10, 10]\nglare_reference = "none.png"\n'; } >badglare.toml
expect_refusal study-bad-glare-reference "experiment.glare_reference: no such image 'none.png'" "$work/o20" study badglare.toml
expect_refusal study-bad-jpeg-colour 'experiment.jpeg_colour: expected "guided" or "libjpeg"' "$work/o19" study badjpeg.toml
expect_refusal study-unknown-target "names no model" "$work/o1" study bad-target.toml
expect_refusal study-self-target "is itself" "$work/o2" study self-target.toml
expect_refusal study-missing-scenario "no such scenario file 'nope.toml'" "$work/o3" study missing.toml
expect_refusal study-scale-zero "missing.toml\|scale" "$work/o4" study scale0.toml
expect_refusal study-scale-big "scale: must be in (0, 1]" "$work/o5" study scale2.toml
expect_refusal study-replicas "replicas" "$work/o6" study replicas.toml
expect_refusal study-unknown-key "colour: unknown key" "$work/o7" study unknown.toml
expect_refusal study-values "calibrate.values: rolling friction values must be in" "$work/o10" study values.toml
expect_refusal study-option-scale "--scale" "$work/o8" study "$root/assets/studies/tiny.toml" --scale 0
expect_refusal study-option-replicas "--replicas" "$work/o9" study "$root/assets/studies/tiny.toml" --replicas 0
# the shipped full-scale rolling heap, analysed by its study file with the paper's settings:
# segregated beyond counting noise at the front (front view and layer), less in the middle
"$segheap" study "$root/assets/studies/paper-rolling-heap.toml" --out full --quiet >full.log 2>&1 || { cat full.log; fail=1; }
python3 - full/study.json <<'PY' || fail=1
import json, sys
m = json.load(open(sys.argv[1]))["models"][0]
assert m["name"] == "ROLLING" and m["replicas"] == 1, m["name"]
for part in ("front_view", "front_layer", "middle_layer"):
    got = {s["name"]: s["cov"] for s in m[part]["species"]}
    rnd = {s["name"]: s["cov"] for s in m[part]["baseline"]["species"]}
    assert set(got) == {"TAED", "BP"}, got
    for sp in got:
        if part != "middle_layer":
            assert got[sp] > 1.5 * rnd[sp], (part, sp, got[sp], rnd[sp])
front = {s["name"]: s["cov"] for s in m["front_layer"]["species"]}
middle = {s["name"]: s["cov"] for s in m["middle_layer"]["species"]}
assert all(middle[sp] < 0.8 * front[sp] for sp in front), (front, middle)
assert 25 < m["angle_of_repose"]["mean"] < 36, m["angle_of_repose"]
PY
exit $fail
