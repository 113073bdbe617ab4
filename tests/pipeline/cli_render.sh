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

source "$(dirname "$0")/expect_refusal.sh"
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
