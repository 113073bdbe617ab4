#!/usr/bin/env bash
# A read-only output folder: every command that writes must refuse with one line naming the
# folder or file and the reason, exit 2, and change nothing there (a file already in it is kept
# as it was, nothing new appears). Root ignores permissions, so as root the commands run as
# the unprivileged user `nobody` (setpriv); as anyone else they run as themselves.
set -u
segheap=$1
root=$2
work=$(mktemp -d)
trap 'chmod -R u+w "$work"; rm -rf "$work"' EXIT
chmod 755 "$work"
fail=0
as_user=()
if [[ $(id -u) -eq 0 ]]; then
  command -v setpriv >/dev/null || { echo "setpriv not found: cannot drop root"; exit 1; }
  as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  "${as_user[@]}" true 2>/dev/null || { echo "skip: cannot drop root here (setpriv refused)"; exit 77; }
  # the unprivileged user must reach the binary and the shipped assets: where the checkout is
  # closed to others, both are copied into the (open) scratch folder
  if ! "${as_user[@]}" test -x "$segheap" -a -r "$root/assets/studies/demo.toml"; then
    mkdir "$work/copy"
    cp "$segheap" "$work/copy/segheap"
    cp -r "$root/assets" "$root/tests" "$work/copy/"
    segheap=$work/copy/segheap root=$work/copy
    export SEGHEAP_ASSETS=$root/assets
  fi
fi

# inputs, made while still writable
"$segheap" sample heap --preset clean --px-per-mm 3 --out "$work/photo.png" >/dev/null || { echo "cannot make sample"; exit 1; }
"$segheap" analyse "$work/photo.png" --mm-per-px 0.33 --out "$work/analysed" >/dev/null || { echo "cannot analyse sample"; exit 1; }
cp "$root/assets/scenarios/validation/pour.toml" "$work/pour.toml"
"$segheap" simulate "$work/pour.toml" --duration 0.002 --out "$work/run" >/dev/null 2>"$work/sim.err" || { echo "cannot run the pour"; cat "$work/sim.err"; exit 1; }
heap=$root/assets/heaps/paper-reduced-ROLLING-r1.snap
chmod -R a+rX "$work"

# what a folder holds: names, sizes, modes, times and contents
state() { find "$1" -printf '%P %s %m %T@\n' | sort; find "$1" -type f -exec md5sum {} + | sort; }

ro=$work/ro
mkdir "$ro"
echo "kept" >"$ro/previous.txt"
chmod 555 "$ro"
before=$(state "$ro")

refuse() {  # NAME PATTERN COMMAND ARGS...
  local name=$1 pattern=$2
  shift 2
  "${as_user[@]}" "$segheap" "$@" >"$work/stdout" 2>"$work/stderr"
  local rc=$? ok=1
  [[ $rc -eq 2 ]] || { echo "FAIL $name: exit $rc, expected 2"; ok=0; }
  [[ $(wc -l <"$work/stderr") -eq 1 ]] || { echo "FAIL $name: expected one stderr line:"; cat "$work/stderr"; ok=0; }
  grep -q -- "$pattern" "$work/stderr" || { echo "FAIL $name: stderr lacks '$pattern':"; cat "$work/stderr"; ok=0; }
  [[ "$(state "$ro")" == "$before" ]] || { echo "FAIL $name: the folder changed:"; state "$ro"; ok=0; }
  if [[ $ok -eq 1 ]]; then echo "ok   $name: $(cat "$work/stderr")"; else fail=1; fi
}

denied="Permission denied"
refuse analyse          "$denied" analyse "$work/photo.png" --mm-per-px 0.33 --out "$ro"
refuse analyse-sub      "$denied" analyse "$work/photo.png" --mm-per-px 0.33 --out "$ro/sub"
refuse simulate         "$denied" simulate "$work/pour.toml" --duration 0.002 --out "$ro"
# an interrupted run's folder (killed after its first checkpoint) made read-only, then resumed
"$segheap" simulate "$work/pour.toml" --out "$work/run-ro" --quiet --threads 1 --checkpoint-every 0.2 &
pid=$!
for _ in $(seq 1 100); do [[ -s $work/run-ro/checkpoint.bin ]] && break; sleep 0.1; done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
[[ -s $work/run-ro/checkpoint.bin ]] || { echo "no checkpoint was written before the kill"; exit 1; }
chmod -R a-w "$work/run-ro"
chmod a+rX "$work/run-ro"
ro_before=$(state "$work/run-ro")
refuse simulate-resume  "$denied" simulate --resume "$work/run-ro"
[[ "$(state "$work/run-ro")" == "$ro_before" ]] || { echo "FAIL simulate-resume: the run's folder changed"; fail=1; }
refuse layers           "$denied" layers "$heap" --out "$ro"
refuse render           "$denied" render "$heap" --out "$ro/front.png"
refuse compare          "$denied" compare "$work/analysed/result.json" --out "$ro"
refuse export-liggghts  "$denied" export liggghts "$root/tests/scenarios/liggghts-pour.toml" --out "$ro"
refuse study            "$denied" study "$root/assets/studies/demo.toml" --out "$ro"
exit $fail
