#!/usr/bin/env bash
# Builds segheap with AddressSanitizer + UndefinedBehaviorSanitizer (g++) into build-asan/ and
# runs the unit and pipeline tests there, the fuzz corpora and findings replayed among them
# (label fuzz). Any sanitizer report fails its test. Dependencies as for scripts/test.sh.
# Usage: scripts/sanitize.sh [CTEST ARGS...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSEGHEAP_SANITIZE=ON >/dev/null
cmake --build "$root/build-asan" -j"$(nproc)"
# a report stops the process with exit 1 and its stack; LeakSanitizer is on (ASan's default)
export ASAN_OPTIONS=abort_on_error=0:detect_stack_use_after_return=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# (leaks that are a library's own, kept until exit: lsan.supp says which)
export LSAN_OPTIONS=suppressions=$root/scripts/lsan.supp:print_suppressions=0
cd "$root/build-asan"
ctest --output-on-failure -L "unit|pipeline" -LE slow -j"$(nproc)" "$@"
