#!/usr/bin/env bash
# segheap installed, away from the checkout it was built from: `cmake --install` into a
# scratch prefix, and the .deb that cpack makes unpacked into another; each is run with the
# source and build trees out of reach (empty folders mounted over them in a private mount
# namespace, where one can be made): --version, the man page, demo --photo-only, analyse of a
# shipped sample image and simulate of a shipped scenario. The .deb's Depends must name the
# Debian packages of the libraries segheap links and of gnuplot.
set -u
build=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }

# runs "$@" with the source and build folders hidden where that is possible
hide=()
if unshare -m --propagation private true 2>/dev/null; then hide=(unshare -m --propagation private)
elif unshare -r -m --propagation private true 2>/dev/null; then hide=(unshare -r -m --propagation private)
fi
away() {
  if ((${#hide[@]})); then
    "${hide[@]}" bash -c 'for d in "$0" "$1"; do [[ -d $d ]] && mount -t tmpfs none "$d"; done
                          [[ -z $(ls -A "$0") ]] || { echo "source still visible"; exit 99; }; shift; exec "$@"' "$src" "$build" "$@"
  else
    "$@"
  fi
}
((${#hide[@]})) && echo "ok   source and build hidden for the installed runs" ||
  echo "note: no private mount namespace here: the installed runs see the source tree (they do not use it)"

installed_runs() {  # PREFIX LABEL
  local p=$1 label=$2 out=$work/out-$2
  mkdir -p "$out"
  check "$label: --version" "away '$p/bin/segheap' --version | grep -q 'segheap [0-9]'"
  check "$label: man page" "[[ -s $p/share/man/man1/segheap.1 || -s $p/share/man/man1/segheap.1.gz ]]"
  check "$label: demo --photo-only" "away '$p/bin/segheap' demo --photo-only --out '$out/demo' >'$out/demo.log' 2>&1 && [[ -s $out/demo/report.html ]]"
  check "$label: analyse a shipped sample" "away '$p/bin/segheap' analyse '$p/share/segheap/sample_images/heap-mixed.jpg' \
        --corners '160,2160;2070,2160;2070,160;160,160' --box-mm 191,200 --out '$out/an' >'$out/an.log' 2>&1 && [[ -s $out/an/result.json ]]"
  check "$label: simulate a shipped scenario" "away '$p/bin/segheap' simulate '$p/share/segheap/assets/scenarios/validation/pour.toml' \
        --duration 0.002 --out '$out/sim' >'$out/sim.log' 2>&1 && [[ -s $out/sim/summary.json ]]"
  check "$label: SEGHEAP_ASSETS still overrides" "(SEGHEAP_ASSETS=$work/nowhere away '$p/bin/segheap' demo --photo-only --out '$out/x' \
        >'$out/env.log' 2>&1; [[ \$? -eq 2 ]]) && grep -q 'SEGHEAP_ASSETS' '$out/env.log'"
  if ((fail)); then for f in "$out"/*.log; do echo "--- $f"; tail -5 "$f"; done; fi
}

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1 || { echo "FAIL cmake --install"; cat "$work/install.log"; exit 1; }
check "install: layout" "[[ -x $work/prefix/bin/segheap && -f $work/prefix/share/segheap/assets/profiles/bp-taed.toml &&
                         -f $work/prefix/share/segheap/sample_images/heap-mixed.jpg ]]"
installed_runs "$work/prefix" install

if command -v dpkg-deb >/dev/null && command -v dpkg-shlibdeps >/dev/null; then
  (cd "$build" && cpack -G DEB -B "$work/pkg" >"$work/cpack.log" 2>&1) || { echo "FAIL cpack"; tail -20 "$work/cpack.log"; exit 1; }
  deb=$(ls "$work"/pkg/*.deb 2>/dev/null | head -1)
  check "deb: built" "[[ -s '$deb' ]]"
  depends=$(dpkg-deb -f "$deb" Depends)
  echo "     Depends: $depends"
  for pkg in libopencv-core libopencv-imgproc libosmesa6 libgsl libgomp1 libpng16 libjpeg libtiff gnuplot-nox; do
    check "deb: depends on $pkg" "grep -q '$pkg' <<<'$depends'"
  done
  # (no codec module of OpenCV: segheap reads and writes its images itself)
  check "deb: not on libopencv-imgcodecs" "! grep -q 'libopencv-imgcodecs' <<<'$depends'"
  dpkg-deb -c "$deb" >"$work/deb-files"
  check "deb: files" "grep -q ' ./usr/bin/segheap$' '$work/deb-files' && grep -q 'usr/share/segheap/assets/profiles/bp-taed.toml' '$work/deb-files' &&
                      grep -q 'usr/share/man/man1/segheap.1' '$work/deb-files'"
  dpkg-deb -x "$deb" "$work/debroot"
  installed_runs "$work/debroot/usr" deb
else
  echo "note: dpkg-deb or dpkg-shlibdeps missing: the .deb is not built here (scripts/install-deps.sh installs dpkg-dev)"
fi
exit $fail
