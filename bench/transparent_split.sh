#!/usr/bin/env bash
# A see-through species on the 110,000-clump test heap: photo-style renders with TAED at
# opacity 0.6 and 0.3 (PNG; JPEG at quality 92 in 4:2:0 as cameras write it, and at 95 with
# colour at every pixel, 4:4:4) and BP at 0.5, each analysed through its truth
# corners with --unmix, --unmix --transparent NAME and --unmix shares --transparent NAME (the
# 4:2:0 JPEGs also with --jpeg-colour libjpeg); prints each CoV against the truth's, and the
# split's level.
# Usage: bench/transparent_split.sh [BUILD=build] [HEAP_SEED=1]
set -euo pipefail
build=${1:-build}; heap_seed=${2:-1}
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
"$build/tests/make_heap_snapshot" "$dir/heap.snap" 110000 "$heap_seed" >/dev/null
printf '%-18s %-56s %-10s %-22s %-22s\n' photo analysis split "BP CoV (truth)" "TAED CoV (truth)"
for case in TAED=0.6:png TAED=0.6:jpg TAED=0.6:jpg444 TAED=0.3:png TAED=0.3:jpg TAED=0.3:jpg444 BP=0.5:png; do
  see=${case%%:*} kind=${case##*:} name=${see%%=*}
  ext=${kind%444} jpeg=()
  [[ $kind == jpg444 ]] && jpeg=(--jpeg-quality 95 --jpeg-full-colour)
  photo="$dir/photo-${see/=/-}-$kind.$ext"
  "$build/segheap" render "$dir/heap.snap" --style photo --seed 4 --transparent "$see" "${jpeg[@]}" --out "$photo" --quiet
  corners=$(python3 -c "import json,sys; print(';'.join('%g,%g' % tuple(c) for c in json.load(open(sys.argv[1]))['corners_px']))" "${photo%.*}.truth.json")
  hows=("--unmix" "--unmix --transparent $name" "--unmix shares --transparent $name")
  # (a JPEG in 4:2:0: also with libjpeg's own colour upsampling, --transparent's being guided)
  [[ $kind == jpg ]] && hows+=("--unmix --transparent $name --jpeg-colour libjpeg" "--unmix shares --transparent $name --jpeg-colour libjpeg")
  for how in "${hows[@]}"; do
    # shellcheck disable=SC2086
    "$build/segheap" analyse "$photo" --corners "$corners" --box-mm 191,200 $how --grid-offsets 0 --realisations 10 \
      --out "$dir/an" >/dev/null
    python3 - "${photo%.*}.truth.json" "$dir/an/result.json" "$see.$kind" "$how" <<'PY'
import json, sys
truth = {s["name"]: s["cov"] for s in json.load(open(sys.argv[1]))["species"]}
r = json.load(open(sys.argv[2]))
got = {s["name"]: s["cov"] for s in r["species"]}
split = "%.3f" % r["transparent"]["threshold"] if "transparent" in r else "-"
cell = lambda n: "%.4f (%+.0f %%)" % (got[n], 100 * (got[n] / truth[n] - 1))
print("%-18s %-56s %-10s %-22s %-22s" % (sys.argv[3], sys.argv[4], split, cell("BP"), cell("TAED")))
PY
  done
done
