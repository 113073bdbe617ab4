#!/usr/bin/env bash
# The README's examples and the help pages, run as a user would; outputs checked.
set -euo pipefail
segheap=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$segheap" --help | grep -q "analyse"
"$segheap" analyse --help | grep -q -- "--corners"
"$segheap" sample heap --help | grep -q -- "--preset"
"$segheap" --version | grep -q "0\."
# README example: analyse a shipped sample with its corners
corners=$(python3 - "$root/sample_images/heap-uneven-light.truth.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1]))
print(";".join("%.2f,%.2f" % tuple(c) for c in t["corners_px"]))
PY
)
"$segheap" analyse "$root/sample_images/heap-uneven-light.jpg" --corners "$corners" --box-mm 191,200 \
  --bin-sweep 5,10,20 --out "$work/a" >"$work/summary.txt"
grep -q "TAED" "$work/summary.txt"
for f in result.json bins.csv sweep.csv overlay.png map_BP.png map_TAED.png; do
  [[ -s $work/a/$f ]] || { echo "missing $f"; exit 1; }
done
python3 - "$work/a/result.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
assert r["bin_mm"] == 10 and r["bins_used"] > 100, r["bins_used"]
names = [s["name"] for s in r["species"]]
assert names == ["BP", "TAED"], names
assert r["baseline"]["realisations"] == 100 and len(r["baseline"]["species"]) == 2
assert all(0 < s["cov"] < 1 for s in r["species"])
assert len(r["bin_sweep"]) == 3
PY
# the demo runs and says where its results are
"$segheap" demo --photo-only --out "$work/demo" | grep -q "Results in"
[[ -s $work/demo/result.json ]]
echo "examples ok"
