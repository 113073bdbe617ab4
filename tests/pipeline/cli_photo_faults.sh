#!/usr/bin/env bash
# The photo style's camera faults and what the analysis makes of them, on the 110,000-clump
# test heap against its truth: plain and bloomed photos read through --unmix within 10 % of
# the true CoV (without it 13-19 % above), and a photo with glare through --deglare --unmix
# (without --deglare the reflection reads as BP: 3-7 times the true CoV), and transparent TAED
# (opacity 0.6) through --unmix within 15 % (without it 70 % above for TAED), and through
# --transparent TAED within 10 % at opacities 0.6 and 0.3 (with --unmix alone 33 % above at
# 0.3), as is a transparent BP (opacity 0.5, --unmix alone 19 % above); the JPEG photo
# through --unmix shares within 6 % (measured +5 % / +0.3 %; with --unmix labels +11 % / +8 %), and a
# see-through TAED (0.3) in a JPEG 4:4:4 at quality 95 within 12 % (4:2:0 at 92: warned); a grey camera's
# photo is grey and refused by a colour profile, and read with a grey-level profile within
# 10 % (by the profile's nearest level: a BP fraction of 0.24, true 0.52); glare brightens
# its band, and --deglare, which would lift the whole heap, is refused for it, while a photo of the
# empty box under the same lamp (--glare-reference) takes the glare off within 10 %; bad values are refused.
set -u
segheap=$1
make_heap=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
"$make_heap" "$work/heap.snap" 110000 1 >/dev/null || { echo "FAIL make_heap_snapshot"; exit 1; }

# cov_check NAME RENDER-ARGS...: the photo (PNG, or $EXT) analysed with --unmix (and $ANALYSE)
# through its truth corners
cov_check() {
  local name=$1
  shift
  "$segheap" render "$work/heap.snap" --style photo --seed 4 "$@" --out "$work/$name.${EXT:-png}" --quiet || { echo "FAIL render $name"; fail=1; return; }
  local corners
  corners=$(python3 -c "import json,sys; print(';'.join('%g,%g' % tuple(c) for c in json.load(open(sys.argv[1]))['corners_px']))" "$work/$name.truth.json")
  "$segheap" analyse "$work/$name.${EXT:-png}" --corners "$corners" --box-mm 191,200 --unmix ${ANALYSE:-} --grid-offsets 0 --realisations 10 \
    --out "$work/an-$name" >/dev/null || { echo "FAIL analyse $name"; fail=1; return; }
  python3 - "$work/$name.truth.json" "$work/an-$name/result.json" "$name" "${BOUND:-0.10}" <<'PY' || fail=1
import json, sys
truth = {s["name"]: s["cov"] for s in json.load(open(sys.argv[1]))["species"]}
got = {s["name"]: s["cov"] for s in json.load(open(sys.argv[2]))["species"]}
bound = float(sys.argv[4])
bad = [n for n in truth if abs(got[n] / truth[n] - 1) > bound]
print(("FAIL " if bad else "ok   ") + sys.argv[3] + " --unmix: " +
      ", ".join("%s CoV %.4f (truth %.4f)" % (n, got[n], truth[n]) for n in truth))
sys.exit(1 if bad else 0)
PY
}
cov_check plain
cov_check bloom --bloom 2
ANALYSE=--deglare cov_check glare-deglare --glare 0.6
BOUND=0.15 cov_check transparent --transparent TAED=0.6
ANALYSE="--transparent TAED" cov_check transparent-split-0.6 --transparent TAED=0.6
ANALYSE="--transparent TAED" cov_check transparent-split-0.3 --transparent TAED=0.3
ANALYSE="shares --transparent TAED" cov_check transparent-split-shares-0.3 --transparent TAED=0.3
ANALYSE="--transparent BP" cov_check transparent-split-bp --transparent BP=0.5
python3 - "$work/an-transparent-split-0.3/result.json" <<'PY' || fail=1
import json, sys
t = json.load(open(sys.argv[1])).get("transparent", {})
ok = t.get("species") == "TAED" and "valley" in t.get("method", "") and 0.2 < t.get("threshold", 0) < 0.45 and t.get("smoothings", 0) > 0
print(("ok   " if ok else "FAIL ") + "result.json's transparent: %s" % t.get("method"), t.get("threshold"))
sys.exit(0 if ok else 1)
PY
EXT=jpg ANALYSE=shares BOUND=0.06 cov_check jpeg-shares
# a see-through species from JPEG: within 12 % (seed 1: +8 / +10 %) with its colour at every pixel (4:4:4) at
# quality 95, and a warning (not a refusal) where the colour is at half resolution (4:2:0)
EXT=jpg ANALYSE="--transparent TAED" BOUND=0.12 cov_check transparent-split-0.3-444 --transparent TAED=0.3 --jpeg-quality 95 --jpeg-full-colour
EXT=jpg ANALYSE="--transparent TAED" BOUND=0.5 cov_check transparent-split-0.3-420 --transparent TAED=0.3
python3 - "$work/an-transparent-split-0.3-444/result.json" "$work/an-transparent-split-0.3-420/result.json" <<'PY' || fail=1
import json, sys
full, half = (json.load(open(f)).get("warnings", []) for f in sys.argv[1:3])
ok = not any("JPEG" in w for w in full) and any("(4:2:0) and at quality 92" in w for w in half)
print(("ok   " if ok else "FAIL ") + "a see-through species' JPEG warning: 4:4:4 %s, 4:2:0 %s" % (full, half))
sys.exit(0 if ok else 1)
PY

# a grey camera: R = G = B everywhere, said in the truth, and refused by a colour profile
"$segheap" render "$work/heap.snap" --style photo --grey --out "$work/grey.png" --quiet
python3 -c "import json,sys; sys.exit(not json.load(open(sys.argv[1]))['photo']['grey'])" "$work/grey.truth.json" ||
  { echo "FAIL the grey photo's truth does not say grey"; fail=1; }
"$segheap" analyse "$work/grey.png" --mm-per-px 0.1 --out "$work/an-grey" 2>"$work/err"
if [[ $? -eq 2 ]] && grep -q "is a greyscale image (no colour)" "$work/err"; then echo "ok   a grey photo is grey"; else
  echo "FAIL grey photo: $(cat "$work/err")"; fail=1; fi

# the grey camera's photo with the grey-level profile: split at its own grey level, both
# CoVs within 10 % of the truth; by the profile's nearest level (BP's shaded flanks read as
# TAED) the BP fraction falls below 0.35 (true 0.52); a bad level and a colour profile refused
grey_profile="$(cd "$(dirname "$0")/../.." && pwd)/assets/profiles/bp-taed-grey.toml"
"$segheap" render "$work/heap.snap" --style photo --seed 4 --grey --out "$work/grey4.png" --quiet
corners=$(python3 -c "import json,sys; print(';'.join('%g,%g' % tuple(c) for c in json.load(open(sys.argv[1]))['corners_px']))" "$work/grey4.truth.json")
for how in auto profile; do
  "$segheap" analyse "$work/grey4.png" --corners "$corners" --box-mm 191,200 --profile "$grey_profile" --grey-threshold $how \
    --grid-offsets 0 --realisations 10 --out "$work/an-grey-$how" >/dev/null || { echo "FAIL analyse grey ($how)"; fail=1; }
done
python3 - "$work/grey4.truth.json" "$work/an-grey-auto/result.json" "$work/an-grey-profile/result.json" <<'PY' || fail=1
import json, sys
truth = {s["name"]: s["cov"] for s in json.load(open(sys.argv[1]))["species"]}
auto, nearest = json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
got = {s["name"]: s["cov"] for s in auto["species"]}
bp_nearest = next(s["fraction"] for s in nearest["species"] if s["name"] == "BP")
split = auto.get("grey_split", {})
bad = [n for n in truth if abs(got[n] / truth[n] - 1) > 0.10] or ["no split"] * (split.get("light") != "BP") or \
      ["nearest level"] * (bp_nearest > 0.35 or "grey_split" in nearest)
print(("FAIL " if bad else "ok   ") + "grey photo split at level %s: " % split.get("threshold") +
      ", ".join("%s CoV %.4f (truth %.4f)" % (n, got[n], truth[n]) for n in truth) + "; nearest level: BP fraction %.3f" % bp_nearest)
sys.exit(1 if bad else 0)
PY
# --deglare reads the veil from the darkest channel: in a grey photo that is TAED's shading,
# and taking it off read BP fractions of 0.69-0.76 (true 0.52), with or without glare
"$segheap" analyse "$work/grey4.png" --corners "$corners" --box-mm 191,200 --profile "$grey_profile" --deglare \
  --out "$work/an-bad" 2>"$work/err"
if [[ $? -eq 2 ]] && grep -q "error: --deglare: reads the veil from the darkest channel nearby" "$work/err" && [[ ! -e "$work/an-bad" ]]; then
  echo "ok   --deglare refused for a grey photo"; else echo "FAIL --deglare on a grey photo: $(cat "$work/err")"; fail=1; fi
"$segheap" analyse "$work/grey4.png" --corners "$corners" --box-mm 191,200 --profile "$grey_profile" --grey-threshold 300 \
  --out "$work/an-bad" 2>"$work/err"
if [[ $? -eq 2 ]] && grep -q "error: --grey-threshold: expected auto, profile or a grey level 0-254, got '300'" "$work/err"; then
  echo "ok   --grey-threshold 300 refused"; else echo "FAIL --grey-threshold 300: $(cat "$work/err")"; fail=1; fi
"$segheap" render "$work/heap.snap" --style photo --px-per-mm 2 --out "$work/colour.png" --quiet
"$segheap" analyse "$work/colour.png" --mm-per-px 0.5 --grey-threshold 100 --out "$work/an-bad" 2>"$work/err"
if [[ $? -eq 2 ]] && grep -q "grey-threshold: splits two species that differ in brightness only" "$work/err"; then
  echo "ok   --grey-threshold with a colour profile refused"; else echo "FAIL --grey-threshold, colour: $(cat "$work/err")"; fail=1; fi
# glare over a grey camera's heap, taken off with a photo of the empty box under the same lamp
# (--glare-reference): within 10 % of the truth (measured +5 % / +6 %; the glare-free grey
# photo +4 % / +3 %), where without it the heap's levels show no two groups
"$make_heap" "$work/empty.snap" 0 1 >/dev/null || { echo "FAIL make_heap_snapshot (empty)"; fail=1; }
"$segheap" render "$work/heap.snap" --style photo --seed 4 --grey --glare 0.6 --out "$work/grey-glare.png" --quiet &&
  "$segheap" render "$work/empty.snap" --style photo --seed 5 --grey --glare 0.6 --out "$work/empty-glare.png" --quiet ||
  { echo "FAIL render grey glare"; fail=1; }
"$segheap" analyse "$work/grey-glare.png" --corners "$corners" --box-mm 191,200 --profile "$grey_profile" \
  --glare-reference "$work/empty-glare.png" --grid-offsets 0 --realisations 10 --out "$work/an-grey-glare" >/dev/null ||
  { echo "FAIL analyse grey glare with its reference"; fail=1; }
python3 - "$work/grey4.truth.json" "$work/an-grey-glare/result.json" "$work/empty-glare.truth.json" <<'PY' || fail=1
import json, sys
truth = {s["name"]: s["cov"] for s in json.load(open(sys.argv[1]))["species"]}
r = json.load(open(sys.argv[2]))
got = {s["name"]: s["cov"] for s in r["species"]}
g = r.get("glare", {})
empty = json.load(open(sys.argv[3]))
bad = [n for n in truth if abs(got[n] / truth[n] - 1) > 0.10] or ["veil"] * (not 0.5 < g.get("max_share", 0) < 0.7) or \
      ["source"] * ("empty-glare.png" not in g.get("veil_from", "")) or ["empty truth"] * (empty.get("empty_box") is not True)
print(("FAIL " if bad else "ok   ") + "grey photo with glare, --glare-reference: " +
      ", ".join("%s CoV %.4f (truth %.4f)" % (n, got[n], truth[n]) for n in truth) + "; veil up to %.2f" % g.get("max_share", 0))
sys.exit(1 if bad else 0)
PY
"$segheap" analyse "$work/grey-glare.png" --corners "$corners" --box-mm 191,200 --profile "$grey_profile" --deglare \
  --out "$work/an-bad" 2>"$work/err"
if [[ $? -eq 2 ]] && grep -q "give it as --glare-reference" "$work/err" && [[ ! -e "$work/an-bad" ]]; then
  echo "ok   --deglare on a grey photo points to --glare-reference"; else echo "FAIL --deglare, grey glare: $(cat "$work/err")"; fail=1; fi
"$segheap" analyse "$work/grey-glare.png" --corners "$corners" --box-mm 191,200 --profile "$grey_profile" \
  --glare-reference "$work/colour.png" --out "$work/an-bad" 2>"$work/err"
if [[ $? -eq 2 ]] && grep -q "colour.png: is .* px, the image 2150 x 2240 px: a glare reference must be the same size" "$work/err" &&
  [[ ! -e "$work/an-bad" ]]; then
  echo "ok   a glare reference of another size refused"; else echo "FAIL glare reference size: $(cat "$work/err")"; fail=1; fi

# glare: the band's middle (a fifth of the interior's height above the floor, across the
# middle of its width) is brighter than the same pixel without it; the image's corners are not
"$segheap" render "$work/heap.snap" --style photo --px-per-mm 2 --glare 0.6 --noise 0 --out "$work/glare.png" --quiet &&
  "$segheap" render "$work/heap.snap" --style photo --px-per-mm 2 --noise 0 --out "$work/noglare.png" --quiet
python3 - "$work/glare.png" "$work/noglare.png" "$work/glare.truth.json" <<'PY' || fail=1
import json, struct, sys, zlib
def rows(f):  # 8-bit RGB PNG -> list of rows of (r, g, b)
    d = open(f, "rb").read()
    w, h = struct.unpack(">II", d[16:24])
    i, idat = 8, b""
    while i < len(d):
        n = struct.unpack(">I", d[i:i + 4])[0]
        if d[i + 4:i + 8] == b"IDAT":
            idat += d[i + 8:i + 8 + n]
        i += 12 + n
    raw, out, prev, k = zlib.decompress(idat), [], bytearray(3 * w), 0
    for _ in range(h):
        f, line = raw[k], bytearray(raw[k + 1:k + 1 + 3 * w])
        k += 1 + 3 * w
        for x in range(3 * w):
            a = line[x - 3] if x >= 3 else 0
            b, c = prev[x], prev[x - 3] if x >= 3 else 0
            p = a + b - c
            pr = a if abs(p - a) <= abs(p - b) and abs(p - a) <= abs(p - c) else b if abs(p - b) <= abs(p - c) else c
            line[x] = (line[x] + [0, a, b, (a + b) // 2, pr][f]) & 255
        out.append([tuple(line[3 * x:3 * x + 3]) for x in range(w)])
        prev = line
    return out
g, n = rows(sys.argv[1]), rows(sys.argv[2])
bl, br, tr, tl = json.load(open(sys.argv[3]))["corners_px"]
x, y = int((bl[0] + br[0]) / 2), int(tl[1] + 0.8 * (bl[1] - tl[1]))
lift = sum(g[y][x]) - sum(n[y][x])
corner = sum(g[2][2]) - sum(n[2][2])
print(("ok   " if lift > 100 and corner == 0 else "FAIL ") + "glare lifts its band's middle by %d (sum of RGB), the image's corner by %d" % (lift, corner))
sys.exit(0 if lift > 100 and corner == 0 else 1)
PY

source "$(dirname "$0")/expect_refusal.sh"
expect_refusal bloom "--bloom: must be in \[0, 4\]" "$work/x.png" render "$work/heap.snap" --style photo --bloom -1
expect_refusal glare "--glare: must be in \[0, 1\]" "$work/x.png" render "$work/heap.snap" --style photo --glare 2
expect_refusal transparent-form "--transparent: expected NAME=OPACITY with OPACITY in \[0, 1\], got 'TAED'" "$work/x.png" render "$work/heap.snap" --style photo --transparent TAED
expect_refusal transparent-value "--transparent: expected NAME=OPACITY" "$work/x.png" render "$work/heap.snap" --style photo --transparent TAED=1.5
expect_refusal transparent-name "--transparent: no species 'GLASS' in the snapshot (it has " "$work/x.png" render "$work/heap.snap" --style photo --transparent GLASS=0.5
expect_refusal jpeg-quality "--jpeg-quality: must be in \[1, 100\]" "$work/x.jpg" render "$work/heap.snap" --style photo --jpeg-quality 0
expect_refusal analyse-transparent-name "--transparent: no species 'GLASS' in the profile" "$work/x" analyse "$work/plain.png" --mm-per-px 0.1 --transparent GLASS
expect_refusal analyse-transparent-share "--transparent: the share in NAME=SHARE must lie between 0 and 1, got 'TAED=1'" "$work/x" analyse "$work/plain.png" --mm-per-px 0.1 --transparent TAED=1
expect_refusal analyse-transparent-grey "--transparent: the two species' first colours (BP, TAED) differ in brightness only" "$work/x" analyse "$work/grey4.png" --mm-per-px 0.1 --profile "$grey_profile" --transparent TAED
exit $fail
