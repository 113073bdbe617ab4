#!/usr/bin/env bash
# segheap report: a page from analyse (species named like markup), layers and compare
# folders, opened in headless Chromium (report_browser.py: no request, no console message,
# images decode, CoV cells equal result.json, names shown as text, screenshot not blank);
# the pages analyse and compare leave in their folders; bad folders refused.
set -u
segheap=$1 make_snapshot=$2 src=$3
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
source "$here/checks.sh"
source "$here/expect_refusal.sh"
shots=${SEGHEAP_REPORT_SHOTS:-$work}   # where the screenshots go (set it to keep them)

# the shipped profile with species names a page would run if it did not escape them
sed -e 's/^name = "BP"$/name = "<script>alert(1)<\/script>"/' \
    -e "s/^name = \"TAED\"$/name = \"T\&D <img src=x onerror=alert(2)>\"/" "$src/assets/profiles/bp-taed.toml" >"$work/hostile.toml"
grep -q "script" "$work/hostile.toml" || { echo "FAIL: hostile profile not made"; exit 1; }
corners=$(python3 -c "import json,sys; t=json.load(open(sys.argv[1])); print(';'.join('%g,%g' % tuple(p) for p in t['corners_px']))" \
          "$src/sample_images/heap-perspective.truth.json")
"$segheap" analyse "$src/sample_images/heap-perspective.jpg" --corners "$corners" --box-mm 191,200 --profile "$work/hostile.toml" \
  --out "$work/photo" >"$work/log" 2>&1 || { echo "FAIL analyse"; cat "$work/log"; exit 1; }
[[ -s $work/photo/report.html ]] && echo "ok   analyse leaves report.html" || { echo "FAIL analyse: no report.html"; fail=1; }
"$make_snapshot" "$work/heap.snap" 20000 3 >/dev/null || { echo "FAIL: make snapshot"; exit 1; }
"$segheap" layers "$work/heap.snap" --out "$work/layers" >/dev/null &&
  "$segheap" render "$work/heap.snap" --out "$work/front.png" --quiet &&
  "$segheap" analyse "$work/front.png" --out "$work/front" >/dev/null &&
  "$segheap" compare "$work/front/result.json" "$work/layers/result.json" --label "render front" --label "front layer" \
    --label "middle layer" --out "$work/cmp" >"$work/log" || { echo "FAIL layers/render/analyse/compare"; cat "$work/log"; exit 1; }
[[ -s $work/cmp/report.html ]] && grep -q "Layers of heap.snap" "$work/cmp/report.html" &&
  echo "ok   compare leaves report.html with its sources" || { echo "FAIL compare: no report.html with its sources"; fail=1; }

if "$segheap" report "$work/photo" "$work/layers" "$work/cmp" --out "$work/page/report.html" >"$work/log" 2>&1; then
  grep -q "Report: .*report.html" "$work/log" && echo "ok   report" || { echo "FAIL report: no path printed"; fail=1; }
  # markup from the files is text: no element made of it, the characters escaped
  grep -q '&lt;script&gt;alert(1)&lt;/script&gt;' "$work/page/report.html" && ! grep -q '<script' "$work/page/report.html" &&
    echo "ok   names escaped" || { echo "FAIL names not escaped"; fail=1; }
  grep -q "Content-Security-Policy\" content=\"default-src 'none'" "$work/page/report.html" &&
    echo "ok   CSP" || { echo "FAIL no Content-Security-Policy"; fail=1; }
  for f in "$work/photo/result.json" "$src/sample_images/heap-perspective.jpg" "$work/heap.snap"; do
    sum=$(sha256sum "$f" | cut -d' ' -f1)
    grep -q "$sum" "$work/page/report.html" || { echo "FAIL provenance: no SHA-256 of $f"; fail=1; }
  done
  python3 "$here/report_browser.py" "$work/page/report.html" --screenshot "$shots/report.png" --min-images 8 --min-covs 6 \
    --expect-text '<script>alert(1)</script>' --expect-text 'T&D <img src=x onerror=alert(2)>'
  rc=$?
  if ((rc == 77)); then echo "skip browser check: Chromium is not installed"; exit 77; fi
  ((rc == 0)) || fail=1
else
  echo "FAIL report"; cat "$work/log"; fail=1
fi

mkdir -p "$work/empty"
expect_refusal not-output "not a segheap output folder" "$work/o1.html" report "$work/empty"
expect_refusal missing    "no such folder"              "$work/o2.html" report "$work/nope"
expect_refusal mixed      "not a segheap output folder" "$work/o3/r.html" report "$work/photo" "$work/empty"
[[ ! -e $work/o3 ]] || { echo "FAIL mixed: its folder was made"; fail=1; }
exit $fail
