#!/usr/bin/env bash
# The process itself: segheap restarts once onto huge pages (glibc.malloc.hugetlb=1 in its
# environment, the same PID), leaves a GLIBC_TUNABLES of the user's alone, and a render
# without a loadable libOSMesa fails with one line naming it, exit 3 and no image.
set -u
segheap=$1 src=$2
work=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null; rm -rf "$work"' EXIT
fail=0

# environ_of CMD...: starts a long simulation with the given environment prefix and prints
# its environment (NUL-separated, one per line) once the program has started
environ_of() {
  env "$@" "$segheap" simulate "$src/assets/scenarios/validation/drop.toml" --duration 1000 --quiet --out "$work/run$RANDOM" \
    >/dev/null 2>&1 &
  local pid=$!
  pids+=("$pid")
  # the restart replaces the image of the same process: wait until it runs segheap's main
  for _ in $(seq 200); do
    [[ -r /proc/$pid/environ ]] || break
    if grep -q simulate "/proc/$pid/cmdline" 2>/dev/null && [[ $(readlink "/proc/$pid/exe") == "$(readlink -f "$segheap")" ]]; then
      sleep 0.5  # past the restart (an exec within the first few ms)
      tr '\0' '\n' <"/proc/$pid/environ"
      kill "$pid" 2>/dev/null
      return 0
    fi
    sleep 0.02
  done
  return 1
}

if [[ -r /sys/kernel/mm/transparent_hugepage/enabled ]] && ! grep -q '\[never\]' /sys/kernel/mm/transparent_hugepage/enabled; then
  environ_of -u GLIBC_TUNABLES | grep -qx 'GLIBC_TUNABLES=glibc.malloc.hugetlb=1' &&
    echo "ok   restarted with malloc on huge pages" || { echo "FAIL: no GLIBC_TUNABLES=glibc.malloc.hugetlb=1 in a run's environment"; fail=1; }
else
  echo "note: transparent huge pages are off here: segheap does not restart"
fi
environ_of GLIBC_TUNABLES=glibc.malloc.arena_max=4 | grep -qx 'GLIBC_TUNABLES=glibc.malloc.arena_max=4' &&
  echo "ok   a GLIBC_TUNABLES of the user's is left as it is" || { echo "FAIL: the user's GLIBC_TUNABLES was changed"; fail=1; }
GLIBC_TUNABLES= "$segheap" --version | grep -q '^segheap ' && echo "ok   runs without the restart" ||
  { echo "FAIL: --version with GLIBC_TUNABLES empty"; fail=1; }

# no libOSMesa to open: both names it tries are found, and neither is a library
"$segheap" simulate "$src/assets/scenarios/validation/drop.toml" --out "$work/drop" --quiet >/dev/null || { echo "FAIL: simulate"; exit 1; }
mkdir "$work/nogl" && : >"$work/nogl/libOSMesa.so.8" && : >"$work/nogl/libOSMesa.so"
LD_LIBRARY_PATH=$work/nogl "$segheap" render "$work/drop/final.snap" --out "$work/x.png" >"$work/out" 2>"$work/err"
rc=$?
if [[ $rc == 3 && $(wc -l <"$work/err") == 1 ]] && grep -q 'cannot load libOSMesa' "$work/err" && [[ ! -e $work/x.png && ! -e $work/x.json ]]; then
  echo "ok   no libOSMesa: $(cat "$work/err")"
else
  echo "FAIL: render without libOSMesa: exit $rc"; cat "$work/err"; ls "$work"; fail=1
fi
# and commands that do not render never open it
LD_LIBRARY_PATH=$work/nogl "$segheap" analyse "$src/sample_images/heap-mixed.jpg" --corners "160,2160;2070,2160;2070,160;160,160" --box-mm 191,200 --out "$work/an" >/dev/null 2>"$work/err" &&
  echo "ok   analyse runs without libOSMesa" || { echo "FAIL: analyse needs libOSMesa"; cat "$work/err"; fail=1; }
exit $fail
