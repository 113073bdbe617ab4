#!/usr/bin/env bash
# Bad input to `segheap analyse`: each case must exit 2, print one line on stderr naming the
# culprit, and leave no output folder behind.
set -u
segheap=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
# a real image to corrupt
"$segheap" sample heap --preset clean --px-per-mm 3 --out "$work/good.png" >/dev/null || { echo "cannot make sample"; exit 1; }
: >"$work/empty.jpg"
head -c 5000 "$work/good.png" >"$work/truncated.png"
echo "this is not an image" >"$work/text.png"
printf '\xff\xd8\xff\xe0garbage' >"$work/truncated.jpg"
printf '[[species]]\nname = "A"\ncolour = [1, 2, 3]\nhue = 4\n' >"$work/badkey.toml"
# PNGs written byte by byte: a decompression bomb (a valid 1 MB PNG of 30000 x 30000 grey
# pixels, 0.9 GB decoded) and a 1 x 1 image
png="$(dirname "$0")/make_png.py"
python3 "$png" bomb "$work/bomb.png"
python3 "$png" tiny "$work/one.png"
# RGBA PNGs: all transparent is refused; half transparent is analysed with a warning
python3 "$png" rgba "$work/transparent.png" 300 300 0
python3 "$png" rgba "$work/half.png" 300 300 150
# no hue to tell the species by, or one colour where auto looks for two and a background
python3 "$png" grey "$work/grey.png" 300 300
python3 "$png" rgba "$work/blue.png" 300 300 300
python3 "$png" badtext "$work/badtext.png" 300 300
"$segheap" sample heap --preset clean --px-per-mm 1 --out "$work/small.jpg" >/dev/null 2>&1 || true
# a JPEG cut short with its end marker put back: libjpeg warns, OpenCV would fill in grey
python3 - "$work/small.jpg" "$work/cut.jpg" <<'EOF'
import sys
b = open(sys.argv[1], "rb").read()
open(sys.argv[2], "wb").write(b[: len(b) // 2] + b"\xff\xd9")
EOF
# a JPEG whose frame header claims 60000 x 60000
python3 - "$work/small.jpg" "$work/bomb.jpg" <<'EOF'
import sys
b = bytearray(open(sys.argv[1], "rb").read())
i = 2
while b[i] == 0xFF and not (0xC0 <= b[i + 1] <= 0xC3):
    i += 2 + (b[i + 2] << 8 | b[i + 3])
b[i + 5:i + 9] = bytes([0xEA, 0x60, 0xEA, 0x60])  # height, width 60000
open(sys.argv[2], "wb").write(bytes(b))
EOF

source "$(dirname "$0")/expect_refusal.sh"
expect() {  # expect NAME PATTERN ARGS...: `segheap analyse ARGS` must refuse
  local name=$1 pattern=$2
  shift 2
  expect_refusal "$name" "$pattern" "$work/out-$name" analyse "$@"
}

expect missing     "no such file"          "$work/nope.jpg" --mm-per-px 0.1
expect empty       "is empty"              "$work/empty.jpg" --mm-per-px 0.1
# scales and sizes that leave nothing to bin: named, exit 2 (were OpenCV assertions, exit 1)
expect one-pixel   "one.png: the analysed image is 1 x 1 px: too small" "$work/one.png" --mm-per-px 0.1
expect greyscale   "grey.png: is a greyscale image (no colour), but the profile" "$work/grey.png" --mm-per-px 0.2
expect one-colour  "--profile auto: the region has fewer distinct colours than 2 species and a background" "$work/blue.png" --mm-per-px 0.2 --profile auto
expect huge-diam   "--diameter-mm: a particle 1e+06 mm across"           "$work/good.png" --mm-per-px 0.33 --diameter-mm 1e6
expect tiny-box    "--box-mm: a particle"                                 "$work/good.png" --corners "0,10;10,10;10,0;0,0" --box-mm 0.001,0.001
expect tiny-scale  "--mm-per-px: a particle"                              "$work/good.png" --mm-per-px 1e-9
expect sweep-zero  "--bin-sweep: every bin size must be > 0"              "$work/good.png" --mm-per-px 0.33 --bin-sweep 2,0
expect sweep-small "--bin-sweep: a 0.1 mm bin is under 2 pixels"          "$work/good.png" --mm-per-px 0.33 --bin-sweep 5,0.1
expect flat-size   "small.jpg: is .* a flat field must be the same size"  "$work/good.png" --mm-per-px 0.33 --flat-field "$work/small.jpg"
expect jpeg-cut    "cut.jpg: damaged JPEG (Corrupt JPEG data: premature end of data segment)" "$work/cut.jpg" --mm-per-px 1
expect transparent "transparent.png: is fully transparent: no pixel to analyse" "$work/transparent.png" --mm-per-px 0.2
# a damaged ancillary chunk: analysed, libpng's warning in segheap's words, nothing on stderr
if "$segheap" analyse "$work/badtext.png" --mm-per-px 0.2 --out "$work/out-badtext" >"$work/badtext.out" 2>"$work/badtext.err" &&
   [[ ! -s $work/badtext.err ]] && grep -q "warning      badtext.png: PNG: tEXt: CRC error" "$work/badtext.out" &&
   grep -q "tEXt: CRC error" "$work/out-badtext/result.json"; then
  echo "ok   badtext: warned in segheap's words, nothing from libpng"
else
  echo "FAIL badtext: $(cat "$work/badtext.err")"; fail=1
fi
if "$segheap" analyse "$work/half.png" --mm-per-px 0.2 --out "$work/out-half" 2>/dev/null | grep -q "warning      50 % of the image's pixels are fully transparent" &&
   grep -q "fully transparent" "$work/out-half/result.json"; then
  echo "ok   half-transparent: warned on the terminal and in result.json"
else
  echo "FAIL half-transparent: no warning"; fail=1
fi
expect png-bomb    "bomb.png: declares 30000 x 30000 px, more than" "$work/bomb.png" --mm-per-px 0.1
expect jpeg-bomb   "bomb.jpg: declares 60000 x 60000 px, more than" "$work/bomb.jpg" --mm-per-px 0.1
expect device      "/dev/zero: is not a regular file"  /dev/zero --mm-per-px 0.1
SEGHEAP_MAX_IMAGE_PIXELS=1000 expect pixel-limit "SEGHEAP_MAX_IMAGE_PIXELS raises it" "$work/good.png" --mm-per-px 0.33
SEGHEAP_MAX_IMAGE_PIXELS=lots expect bad-limit "SEGHEAP_MAX_IMAGE_PIXELS: expected a whole number" "$work/good.png" --mm-per-px 0.33
expect truncated   "truncated PNG"         "$work/truncated.png" --mm-per-px 0.1
expect trunc-jpeg  "truncated JPEG"        "$work/truncated.jpg" --mm-per-px 0.1
expect not-image   "not an image"          "$work/text.png" --mm-per-px 0.1
expect bad-key     "badkey.toml:4: species\[0\].hue"    "$work/good.png" --mm-per-px 0.33 --profile "$work/badkey.toml"
# --unmix: two species of two hues, from a photo
printf 'name = "grey"\n[[species]]\nname = "A"\ncolours = [[220, 220, 220]]\n[[species]]\nname = "B"\ncolours = [[90, 90, 90]]\n' >"$work/greylevels.toml"
printf 'name = "three"\n[[species]]\nname = "A"\ncolours = [[220, 200, 180]]\n[[species]]\nname = "B"\ncolours = [[50, 100, 200]]\n[[species]]\nname = "C"\ncolours = [[200, 40, 40]]\n' >"$work/three.toml"
expect unmix-grey  "--unmix: the two species' first colours (A, B) differ in brightness only" "$work/good.png" --mm-per-px 0.33 --profile "$work/greylevels.toml" --unmix
expect unmix-three "--unmix: splits pixels between two species; the profile (three) has 3" "$work/good.png" --mm-per-px 0.33 --profile "$work/three.toml" --unmix
expect unmix-mode  "--unmix: soft not in {labels,shares}" "$work/good.png" --mm-per-px 0.33 --unmix soft
expect unmix-grey-shares "--unmix: the two species' first colours (A, B) differ in brightness only" "$work/good.png" --mm-per-px 0.33 --profile "$work/greylevels.toml" --unmix shares
expect unmix-masks "--unmix: needs a photo's colours, not --species-masks" --species-masks "A=$work/good.png" --mm-per-px 0.33 --unmix
expect deglare-masks "--deglare: needs a photo, not --species-masks" --species-masks "A=$work/good.png" --mm-per-px 0.33 --deglare
expect glare-reference-masks "--glare-reference: needs a photo, not --species-masks" --species-masks "A=$work/good.png" --mm-per-px 0.33 --glare-reference "$work/good.png"
expect grey-masks "--grey-threshold: needs a photo's grey levels, not --species-masks" --species-masks "A=$work/good.png" --mm-per-px 0.33 --grey-threshold 100
expect grey-level  "--grey-threshold: expected auto, profile or a grey level 0-254, got 'dark'" "$work/good.png" --mm-per-px 0.33 --profile "$work/greylevels.toml" --grey-threshold dark
expect corners     "--corners"             "$work/good.png" --corners "0,10;10,10;10,0;-5,0" --box-mm 10,10
expect origin-huge  "--origin-px"           "$work/good.png" --mm-per-px 0.33 --origin-px 1e300,5
expect origin-int   "--origin-px"           "$work/good.png" --mm-per-px 0.33 --origin-px -2147483648,2147483647
corners=$(python3 -c 'import json,sys; print(";".join("%.2f,%.2f" % tuple(c) for c in json.load(open(sys.argv[1]))["corners_px"]))' "$work/good.truth.json")
expect no-bins     "--min-coverage"        "$work/good.png" --corners "$corners" --box-mm 191,200 --bin-mm 150
expect no-cal      "no calibration"        "$work/good.png"
expect bad-number  "--box-mm"              "$work/good.png" --corners "0,10;10,10;10,0;0,0" --box-mm 10,abc
expect bad-option  "--bin-mm"              "$work/good.png" --mm-per-px 0.33 --bin-mm x
# a file-size limit (as a full disk) mid-way through the outputs: exit 3, one line, nothing left
(ulimit -f 20; "$segheap" analyse "$work/good.png" --mm-per-px 0.33 --out "$work/out-fsize" >/dev/null 2>"$work/fsize.err"; echo $? >"$work/fsize.rc")
if [[ $(cat "$work/fsize.rc") -eq 3 && $(wc -l <"$work/fsize.err") -eq 1 && ! -e $work/out-fsize ]] && grep -q "write failed (disk full, or over the file-size limit?)" "$work/fsize.err"; then
  echo "ok   file-size limit: $(cat "$work/fsize.err")"
else
  echo "FAIL file-size limit: exit $(cat "$work/fsize.rc")"; cat "$work/fsize.err"; ls -a "$work/out-fsize" 2>/dev/null; fail=1
fi
exit $fail
