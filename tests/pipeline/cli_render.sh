#!/usr/bin/env bash
# `segheap render` end to end: a simulated snapshot drawn in each view, the sidecar read by
# `segheap analyse` with nothing typed, and bad input refused with one line, exit 2 and no
# files left behind.
set -u
segheap=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
"$segheap" simulate "$src/assets/scenarios/validation/drop.toml" --out "$work/run" --quiet >/dev/null ||
  { echo "FAIL: simulate"; exit 1; }
for view in front mid back; do
  if ! "$segheap" render "$work/run/final.snap" --view $view --px-per-mm 40 --out "$work/$view.png" >"$work/log"; then
    echo "FAIL render $view"; cat "$work/log"; fail=1; continue
  fi
  [[ -s $work/$view.png && -s $work/$view.json ]] || { echo "FAIL render $view: no image or sidecar"; fail=1; }
  grep -q "\"view\": \"$view\"" "$work/$view.json" || { echo "FAIL $view sidecar names no view"; fail=1; }
  echo "ok   render $view: $(head -1 "$work/log")"
done
# the sidecar carries the calibration and colours: analyse needs nothing else
if "$segheap" analyse "$work/front.png" --bin-mm 1 --min-coverage 0.5 --out "$work/an" >"$work/log" 2>&1; then
  grep -q '"method": "sidecar"' "$work/an/result.json" && echo "ok   analyse a render via its sidecar" ||
    { echo "FAIL analyse did not use the sidecar"; fail=1; }
else
  echo "FAIL analyse of a render"; cat "$work/log"; fail=1
fi
"$segheap" render "$work/run/final.snap" --style photo --px-per-mm 40 --truth-bin-mm 0.25 --out "$work/photo.jpg" >/dev/null &&
  [[ -s $work/photo.jpg && -s $work/photo.truth.json && ! -e $work/photo.json ]] && echo "ok   photo style with truth" ||
  { echo "FAIL photo style"; fail=1; }

# --corners auto finds a tilted photo's box (its truth file carries the corners) within 2 px
source "$(dirname "$0")/expect_refusal.sh"
if "$segheap" render "$work/run/final.snap" --style photo --perspective 0.03 --px-per-mm 40 --truth-bin-mm 0.25 \
     --out "$work/tilted.jpg" >/dev/null &&
   box=$(python3 -c "import json,sys; print('%g,%g' % tuple(json.load(open(sys.argv[1]))['box_mm']))" "$work/tilted.truth.json") &&
   "$segheap" analyse "$work/tilted.jpg" --corners auto --box-mm "$box" --bin-mm 1 --min-coverage 0.5 --out "$work/tilted" \
     >"$work/log" 2>&1; then
  python3 - "$work" <<'PY' && grep -q "reuse: --corners" "$work/log" && [[ -s $work/tilted/corners.png ]] &&
import json, math, sys
w = sys.argv[1]
truth = json.load(open(w + "/tilted.truth.json"))["corners_px"]
found = json.load(open(w + "/tilted/result.json"))["calibration"]["corners_found"]["corners_px"]
worst = max(math.dist(a, b) for a, b in zip(truth, found))
print("ok   --corners auto on a tilted photo render: worst corner %.2f px from the truth" % worst)
sys.exit(0 if worst < 2 else 1)
PY
    true || { echo "FAIL --corners auto: corners off, or not printed, or no corners.png"; cat "$work/log"; fail=1; }
else
  echo "FAIL --corners auto on a photo render"; cat "$work/log"; fail=1
fi
# an image that is all interior (no walls to see) is refused, not guessed
cp "$work/front.png" "$work/nobox.png"
expect_refusal "corners auto without a box" "--corners" "$work/nobox" analyse "$work/nobox.png" --corners auto --box-mm 20,20

expect() {  # expect NAME PATTERN OUT ARGS...: `segheap render ARGS` must refuse
  local name=$1 pattern=$2 out=$3
  shift 3
  expect_refusal "$name" "$pattern" "$out" render "$@"
}
head -c 300 "$work/run/final.snap" >"$work/cut.snap"
expect missing   "no such snapshot"   "$work/x.png" "$work/nope.snap"
expect truncated "cut.snap"           "$work/x.png" "$work/cut.snap"
expect view      "--view"             "$work/x.png" "$work/run/final.snap" --view side
expect style     "--style"            "$work/x.png" "$work/run/final.snap" --style cartoon
expect ext       "--out"              "$work/x.bmp" "$work/run/final.snap"
expect scale     "--px-per-mm"        "$work/x.png" "$work/run/final.snap" --px-per-mm 0
expect huge      "--px-per-mm"        "$work/x.png" "$work/run/final.snap" --px-per-mm 5000
expect truth     "--truth-bin-mm"     "$work/x.jpg" "$work/run/final.snap" --style photo --px-per-mm 20 --truth-bin-mm 50
[[ -e $work/x.json || -e $work/x.truth.json ]] && { echo "FAIL: a sidecar or truth file was left behind"; fail=1; }
exit $fail
