#!/usr/bin/env bash
# layers -> render -> analyse -> compare on a heap-shaped snapshot, then bad input.
set -u
segheap=$1 make_snapshot=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
"$make_snapshot" "$work/heap.snap" 20000 3 >/dev/null || { echo "FAIL: make snapshot"; exit 1; }
"$segheap" layers "$work/heap.snap" --out "$work/layers" >"$work/log" || { echo "FAIL layers"; cat "$work/log"; exit 1; }
for f in result.json result_front.json result_middle.json bins.csv map_front_TAED.png map_middle_BP.png; do
  [[ -s $work/layers/$f ]] || { echo "FAIL layers: no $f"; fail=1; }
done
grep -q '"baseline"' "$work/layers/result_front.json" && echo "ok   layers" || { echo "FAIL layers: no baseline"; fail=1; }
"$segheap" render "$work/heap.snap" --out "$work/front.png" --quiet &&
  "$segheap" analyse "$work/front.png" --out "$work/front" >/dev/null || { echo "FAIL render/analyse"; fail=1; }
if "$segheap" compare "$work/front/result.json" "$work/layers/result.json" --label "render front" --label "front layer" \
     --label "middle layer" --out "$work/cmp" >"$work/log"; then
  [[ -s $work/cmp/cov.png && -s $work/cmp/comparison.csv && -s $work/cmp/comparison.json ]] &&
    grep -q "middle layer / front layer" "$work/log" && echo "ok   compare" || { echo "FAIL compare outputs"; cat "$work/log"; fail=1; }
else
  echo "FAIL compare"; cat "$work/log"; fail=1
fi
expect() {  # expect NAME PATTERN OUT COMMAND ARGS...
  local name=$1 pattern=$2 out=$3
  shift 3
  "$segheap" "$@" --out "$out" >"$work/stdout" 2>"$work/stderr"
  local rc=$? lines
  lines=$(wc -l <"$work/stderr")
  if [[ $rc -ne 2 ]]; then echo "FAIL $name: exit $rc, expected 2"; fail=1; fi
  if [[ $lines -ne 1 ]]; then echo "FAIL $name: $lines stderr lines"; cat "$work/stderr"; fail=1; fi
  if ! grep -q -- "$pattern" "$work/stderr"; then echo "FAIL $name: stderr lacks '$pattern'"; cat "$work/stderr"; fail=1; fi
  if [[ -e $out ]]; then echo "FAIL $name: left $out behind"; fail=1; fi
  echo "ok   $name: $(cat "$work/stderr")"
}
echo '{"tool": "something else"}' >"$work/other.json"
expect layer-syntax  "--layer"        "$work/o1" layers "$work/heap.snap" --layer front
expect layer-empty   "holds no body"  "$work/o2" layers "$work/heap.snap" --layer deep:30:40
expect bins          "--min-coverage" "$work/o3" layers "$work/heap.snap" --bin-mm 80
expect draw          "--baseline-draw" "$work/o4" layers "$work/heap.snap" --baseline-draw poisson
expect foreign       "other.json"     "$work/o5" compare "$work/other.json"
expect missing       "no such result" "$work/o6" compare "$work/nope.json"
expect labels        "--label"        "$work/o7" compare "$work/layers/result.json" --label one
expect experiment    "--experiment"   "$work/o8" compare "$work/layers/result.json" --experiment photo
exit $fail
