#!/usr/bin/env bash
# Builds the fuzzers (clang, libFuzzer, AddressSanitizer + UndefinedBehaviorSanitizer) into
# build-fuzz/ and runs each for SECONDS, all at once on the machine's cores. New inputs that
# reach new code are merged into fuzz/corpus/TARGET; a crash, leak, timeout or stray exception
# is saved as fuzz-out/TARGET/crash-* (or leak-*, timeout-*, oom-*) and the script exits 1.
# Usage: scripts/fuzz.sh [SECONDS [TARGET...]]   (default: 1800 s, every target)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-1800}
shift || true
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(image scenario profile stl snapshot checkpoint dump result_json)
bash "$root/scripts/install-deps.sh" clang-14 libclang-rt-14-dev

cmake -S "$root" -B "$root/build-fuzz" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
      -DSEGHEAP_FUZZ=ON -DBUILD_TESTING=OFF >/dev/null
cmake --build "$root/build-fuzz" -j"$(nproc)" --target "${targets[@]/#/fuzz_}"

out=$root/fuzz-out
pids=()
for t in "${targets[@]}"; do
  mkdir -p "$out/$t/new"
  # fuzz-out/T/new collects this run's inputs; fuzz/corpus/T is read as seeds
  # fork mode: a finding is saved and the run goes on, so one run finds many
  "$root/build-fuzz/fuzz/fuzz_$t" "$out/$t/new" "$root/fuzz/corpus/$t" -max_total_time="$seconds" \
      -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
      -rss_limit_mb=2048 -timeout=30 -artifact_prefix="$out/$t/" >"$out/$t/log" 2>&1 &
  pids+=($!)
done
status=0
for k in "${!targets[@]}"; do
  t=${targets[$k]}
  wait "${pids[$k]}" || true
  last=$(grep -E '^#[0-9]+: cov:' "$out/$t/log" | tail -n1)
  findings=$(ls "$out/$t" | grep -cE '^(crash|leak|timeout|oom)-' || true)
  echo "$t: ${last:-no progress line, see $out/$t/log}; findings: $findings"
  [[ $findings -eq 0 ]] || { ls "$out/$t" | grep -E '^(crash|leak|timeout|oom)-' | sed "s|^|  $out/$t/|"; status=1; }
done
# keep only the inputs that add coverage, merged into the repository's corpus
for t in "${targets[@]}"; do
  "$root/build-fuzz/fuzz/fuzz_$t" -merge=1 -timeout=30 "$root/fuzz/corpus/$t" "$out/$t/new" >"$out/$t/merge.log" 2>&1 &
done
wait
echo "corpora: $(for t in "${targets[@]}"; do echo -n "$t $(ls "$root/fuzz/corpus/$t" | wc -l)  "; done)"
exit $status
