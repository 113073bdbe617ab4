# Sourced by the CLI tests. expect_refusal NAME PATTERN OUT COMMAND ARGS... runs
# `$segheap COMMAND ARGS... --out OUT` and requires what bad input must give: exit code 2,
# exactly one line on stderr containing PATTERN, and nothing left at OUT. Sets fail=1 on a
# miss. Needs $segheap and a scratch folder $work.
expect_refusal() {
  local name=$1 pattern=$2 out=$3
  shift 3
  "$segheap" "$@" --out "$out" >"$work/stdout" 2>"$work/stderr"
  local rc=$? lines ok=1
  lines=$(wc -l <"$work/stderr")
  if [[ $rc -ne 2 ]]; then echo "FAIL $name: exit $rc, expected 2"; ok=0; fi
  if [[ $lines -ne 1 ]]; then echo "FAIL $name: $lines stderr lines, expected 1"; cat "$work/stderr"; ok=0; fi
  if ! grep -q -- "$pattern" "$work/stderr"; then echo "FAIL $name: stderr lacks '$pattern':"; cat "$work/stderr"; ok=0; fi
  if [[ -e $out ]]; then echo "FAIL $name: left $out behind"; ok=0; fi
  if [[ $ok -eq 1 ]]; then echo "ok   $name: $(cat "$work/stderr")"; else fail=1; fi
}
