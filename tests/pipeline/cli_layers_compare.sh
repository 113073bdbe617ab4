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
  [[ -s $work/cmp/cov.png && -s $work/cmp/lacey.png && -s $work/cmp/cov_over_random.png && -s $work/cmp/comparison.csv &&
     -s $work/cmp/comparison.json ]] &&
    grep -q "middle layer / front layer" "$work/log" && echo "ok   compare" || { echo "FAIL compare outputs"; cat "$work/log"; fail=1; }
  # the indices of every source reach the table, the CSV and the JSON, equal to each result's own
  python3 - "$work" <<'PY' && echo "ok   compare indices" || { echo "FAIL compare indices"; cat "$work/log"; fail=1; }
import csv, json, sys
w = sys.argv[1]
front = json.load(open(w + "/front/result.json"))
layers = json.load(open(w + "/layers/result.json"))
cmp = json.load(open(w + "/cmp/comparison.json"))
rows = list(csv.DictReader(open(w + "/cmp/comparison.csv")))
sources = [front] + layers["layers"]
for entry, src in zip(cmp["entries"], sources):
    for sp, idx in zip(entry["species"], src["mixing_indices"]["species"]):
        for k in ("lacey", "danckwerts", "cov_over_random"):
            assert idx[k] is not None, (entry["label"], k)
            assert abs(sp["indices"][k] - idx[k]) < 1e-12, (entry["label"], k)
            row = [r for r in rows if r["label"] == entry["label"] and r["species"] == sp["name"]][0]
            assert abs(float(row[k]) - idx[k]) < 1e-5 * max(1, abs(idx[k])), (entry["label"], k, row[k])
    for sp, g in zip(entry["species"], src["grid_offsets"]["species"]):
        assert abs(sp["grid_offsets"]["mean"] - g["mean"]) < 1e-12
        assert g["min"] <= g["anchored"] <= g["max"]
text = open(w + "/log").read()
assert "Lacey" in text and "CoV over grid offsets" in text
PY
else
  echo "FAIL compare"; cat "$work/log"; fail=1
fi
source "$(dirname "$0")/expect_refusal.sh"
echo '{"tool": "something else"}' >"$work/other.json"
expect_refusal layer-syntax  "--layer"        "$work/o1" layers "$work/heap.snap" --layer front
expect_refusal layer-empty   "holds no body"  "$work/o2" layers "$work/heap.snap" --layer deep:30:40
expect_refusal bins          "--min-coverage" "$work/o3" layers "$work/heap.snap" --bin-mm 80
expect_refusal draw          "--baseline-draw" "$work/o4" layers "$work/heap.snap" --baseline-draw poisson
expect_refusal foreign       "other.json"     "$work/o5" compare "$work/other.json"
expect_refusal missing       "no such result" "$work/o6" compare "$work/nope.json"
expect_refusal labels        "--label"        "$work/o7" compare "$work/layers/result.json" --label one
expect_refusal experiment    "--experiment"   "$work/o8" compare "$work/layers/result.json" --experiment photo
expect_refusal snap-device   "is not a regular file" "$work/o9" layers /dev/zero
expect_refusal snap-folder   "is not a regular file" "$work/o10" layers "$work"
expect_refusal render-device "is not a regular file" "$work/o11.png" render /dev/zero
# a snapshot whose checksum is valid but whose container is 1e6 m wide (layers and repose would
# lay a billion columns across it): refused as corrupt
python3 - "$work/heap.snap" "$work/huge-box.snap" <<'EOF'
import struct, sys
b = bytearray(open(sys.argv[1], "rb").read())
b[32] = 1                                   # has_container, then min[3] and max[3] as f64
b[33:81] = struct.pack("<6d", 0, 0, 0, 1e6, 0.016, 0.2)
# the format-3 checksum of every byte before it (core::fnv1a_lanes): FNV-1a on 8-byte words
# in four interleaved lanes, then the lanes and the tail byte by byte
assert struct.unpack("<I", b[8:12])[0] == 3
P, M, B = 0x100000001b3, (1 << 64) - 1, 1469598103934665603
body = b[:-8]
lanes = [B, B ^ 1, B ^ 2, B ^ 3]
n = len(body) // 32 * 32
for i in range(0, n, 32):
    for k in range(4):
        lanes[k] = ((lanes[k] ^ int.from_bytes(body[i + 8 * k:i + 8 * k + 8], "little")) * P) & M
h = B
for c in b"".join(x.to_bytes(8, "little") for x in lanes) + bytes(body[n:]):
    h = ((h ^ c) * P) & M
b[-8:] = struct.pack("<Q", h)
open(sys.argv[2], "wb").write(bytes(b))
EOF
expect_refusal huge-box-layers "huge-box.snap: corrupt snapshot (container" "$work/o12" layers "$work/huge-box.snap"
expect_refusal huge-box-render "huge-box.snap: corrupt snapshot (container" "$work/o13.png" render "$work/huge-box.snap"
exit $fail
