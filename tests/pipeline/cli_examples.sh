#!/usr/bin/env bash
# The README's examples and the help pages, run as a user would; outputs checked.
set -euo pipefail
segheap=$1
root=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# (the pages read whole first: grep -q stops at its first match, and a page written in two
# pieces would then die of SIGPIPE, failing the pipeline under pipefail)
[[ $("$segheap" --help) == *analyse* ]]
[[ $("$segheap" analyse --help) == *--corners* ]]
[[ $("$segheap" sample heap --help) == *--preset* ]]
[[ $("$segheap" --version) == *0.* ]]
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
# the demo's first part: the shipped study heaps analysed (nothing simulated), the CoV table
# and the findings printed, every heap with its flanks and both species in every part
"$segheap" demo --study-only --out "$work/demo-study" >"$work/demo-study.log" 2>&1 || { cat "$work/demo-study.log"; exit 1; }
grep -q "ROLLING / CLUMPED front-layer CoV, TAED" "$work/demo-study.log" && grep -q "front layer" "$work/demo-study.log" ||
  { echo "FAIL demo --study-only: no findings"; cat "$work/demo-study.log"; exit 1; }
python3 - "$work/demo-study/study/study.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert [m["name"] for m in d["models"]] == ["CLUMPED", "ROLLING"], d["models"]
for m in d["models"]:
    assert m["replicas"] == 2 and m["angle_of_repose"]["mean"] > 10, m
    for part in ("front_view", "front_layer", "middle_layer"):
        assert len(m[part]["species"]) == 2 and all(s["cov"] > 0 and s["cov_sd"] is not None for s in m[part]["species"]), part
assert any(f["beyond_scatter"] is not None for f in d["findings"])
PY
# and the full-scale sphere heap, analysed beside them, with the report holding both
python3 - "$work/demo-study/study-full/study.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert [m["name"] for m in d["models"]] == ["ROLLING"] and d["analysis"]["bin_mm"] == 10, d["models"]
PY
grep -q "paper-rolling-heap" "$work/demo-study/report.html" || { echo "FAIL demo report: no full-scale heap"; exit 1; }
echo "examples ok"
