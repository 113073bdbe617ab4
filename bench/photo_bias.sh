#!/usr/bin/env bash
# The photo path's bias on a heap whose answer is known: the 110,000-clump test heap drawn
# in the analysis style and in the photo style (no perspective, so both share one pixel
# grid), the photo analysed through its corners with the bp-taed profile, then compared
# pixel by pixel (build/bench/photo_bias). Extra arguments go to the photo render, e.g.
# --light-gradient 0 or --noise 0 to see what each camera fault adds; ANALYSE_ARGS=--unmix analyses
# with the correction.
# Usage: [PHOTO_EXT=jpg] bench/photo_bias.sh [BUILD=build] [RENDER ARGS...]   (png by default)
set -euo pipefail
build=${1:-build}; shift || true
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
"$build/tests/make_heap_snapshot" "$dir/heap.snap" 110000 1 >/dev/null
"$build/segheap" render "$dir/heap.snap" --out "$dir/truth.png" >/dev/null
"$build/segheap" render "$dir/heap.snap" --style photo --seed 4 "$@" --out "$dir/photo.${PHOTO_EXT:-png}" >/dev/null
corners=$(python3 -c "import json,sys; print(';'.join('%g,%g' % tuple(c) for c in json.load(open(sys.argv[1]))['corners_px']))" "$dir/photo.truth.json")
"$build/segheap" analyse "$dir/photo.${PHOTO_EXT:-png}" --corners "$corners" --box-mm 191,200 ${ANALYSE_ARGS:-} --out "$dir/an" | grep -m3 -E "^  (species|BP|TAED) "
python3 -c "import json,sys; print('  truth       ' + '  '.join('%s CoV %.4f' % (x['name'], x['cov']) for x in json.load(open(sys.argv[1]))['species']))" "$dir/photo.truth.json"
colours=$(python3 -c "
import json,sys
s = {x['name']: x['colour'] for x in json.load(open(sys.argv[1]))['species']}
print(' '.join(','.join(map(str, s[n])) for n in ('BP', 'TAED')))" "$dir/photo.truth.json")
# shellcheck disable=SC2086
"$build/bench/photo_bias" "$dir/truth.png" "$dir/an/overlay.png" $colours
