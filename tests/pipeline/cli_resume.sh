#!/usr/bin/env bash
# Runs that last: a run killed with -9 and resumed from its last periodic checkpoint, and a
# run stopped by SIGINT and resumed, both end with a final.csv identical to an uninterrupted
# run, and one killed again and again while it writes checkpoints; --duration on a resume moves
# the end, and takes a run that ended at its duration further; a corrupt checkpoint, or a scenario or one of its includes edited since, is refused.
set -u
segheap=$1
root=$2
scenario=$root/assets/scenarios/validation/pour.toml
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
# waits (up to 2 minutes) until the run in OUT has begun stepping: its first snapshot is written
# after its signal handlers are set, so a signal from then on is the run's to handle (a slow
# build, under the sanitizers, takes seconds to compile the scenario first)
started() { for _ in $(seq 1 1200); do [[ -s $1/snapshots/snap_000000.snap ]] && return; sleep 0.1; done; fail "the run in $1 never started"; }

# kills the run PID in DIR with -9 once it has written its checkpoint more than K times: after
# progress, not after a fixed sleep, so that a fast machine cannot finish a run before its kill
kill_after_checkpoints() {  # PID DIR K
  local last="" now seen=0
  for _ in $(seq 1 12000); do
    now=$(stat -c '%i %y' "$2/checkpoint.bin" 2>/dev/null)
    if [[ -n $now && $now != "$last" ]]; then last=$now; seen=$((seen + 1)); fi
    ((seen > $3)) && break
    kill -0 "$1" 2>/dev/null || break
    sleep 0.01
  done
  kill -9 "$1" 2>/dev/null || fail "the run in $2 ended before it was killed; nothing was tested"
  wait "$1" 2>/dev/null
}
"$segheap" simulate "$scenario" --out "$work/whole" --quiet --threads 2 || fail "uninterrupted run exited $?"

# kill -9 after at least one periodic checkpoint
"$segheap" simulate "$scenario" --out "$work/killed" --quiet --threads 2 --checkpoint-every 0.3 &
kill_after_checkpoints $! "$work/killed" 0
[[ -s $work/killed/checkpoint.bin ]] || fail "no checkpoint was written before the kill"
[[ ! -e $work/killed/final.csv ]] || fail "the run finished before it was killed; nothing was tested"
"$segheap" simulate --resume "$work/killed" --quiet --threads 2 || fail "resume after kill -9 exited $?"
cmp -s "$work/whole/final.csv" "$work/killed/final.csv" || fail "final.csv after kill -9 and resume differs"

# SIGINT: checkpoint on the way out, exit code 1
"$segheap" simulate "$scenario" --out "$work/int" --quiet --threads 2 2>"$work/err" &
pid=$!
started "$work/int"
sleep 0.25
kill -INT "$pid"
wait "$pid"
rc=$?
[[ $rc -eq 1 ]] || fail "SIGINT run exited $rc"
grep -q "checkpoint written" "$work/err" || fail "$(cat "$work/err")"
cp -r "$work/int" "$work/longer"
"$segheap" simulate --resume "$work/int" --quiet --threads 2 || fail "resume after SIGINT exited $?"
cmp -s "$work/whole/final.csv" "$work/int/final.csv" || fail "final.csv after SIGINT and resume differs"
# a run that ends at its duration keeps its last checkpoint, to be extended, named in its summary
python3 - "$work/int" <<'PY' || fail "the end's checkpoint is not the one summary.json names"
import json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
assert s["stop_reason"] == "duration", s
with open(d + "/checkpoint.bin", "rb") as f:
    f.seek(-8, 2)
    assert s["checkpoint_checksum"] == "%016x" % int.from_bytes(f.read(8), "little"), s
PY
# the summaries' wall times: a run in one go gives its own for the whole run; a resumed one
# its last stretch and, beside it, the whole run's, the interrupted stretch included
python3 - "$work/whole/summary.json" "$work/int/summary.json" <<'PY' || fail "wall_seconds_whole_run"
import json, sys
whole, resumed = (json.load(open(f)) for f in sys.argv[1:3])
assert not whole["resumed"] and whole["wall_seconds_whole_run"] == whole["wall_seconds"], whole
assert resumed["resumed"] and resumed["wall_seconds_whole_run"] > resumed["wall_seconds"] + 0.2, resumed
PY

# --duration on a resume moves the end; one before the checkpoint, or --out, is refused
"$segheap" simulate --resume "$work/longer" --duration 1e-6 2>"$work/err"
[[ $? -eq 2 ]] && grep -q -- "--duration.*beyond the checkpoint" "$work/err" || fail "early --duration: $(cat "$work/err")"
"$segheap" simulate --resume "$work/longer" --out "$work/elsewhere" 2>"$work/err"
[[ $? -eq 2 ]] && grep -q -- "--out" "$work/err" || fail "--out with --resume: $(cat "$work/err")"
"$segheap" simulate --resume "$work/longer" --duration 0.12 --quiet --threads 2 || fail "resume with --duration exited $?"
python3 -c "import json,sys; s=json.load(open('$work/longer/summary.json')); sys.exit(not 0 <= s['simulated_s']-0.12 < s['time_step'])" ||
  fail "resume with --duration 0.12 ended at $(grep simulated_s "$work/longer/summary.json")"
# a run that ended at its duration, taken on to a later one, ends as the one resumed to it from
# an interruption; resumed as it is, it writes the same outputs again, with a note
cp -r "$work/whole" "$work/extended"
"$segheap" simulate --resume "$work/extended" --quiet --threads 2 2>"$work/err" || fail "resume at the end exited $?"
grep -q "is at its end.*--duration LATER extends it" "$work/err" || fail "resume at the end: $(cat "$work/err")"
cmp -s "$work/whole/final.csv" "$work/extended/final.csv" || fail "a resume at the end changed final.csv"
"$segheap" simulate --resume "$work/extended" --duration 0.12 --quiet --threads 2 || fail "extending an ended run exited $?"
cmp -s "$work/longer/final.csv" "$work/extended/final.csv" || fail "an ended run extended to 0.12 s differs from one resumed to it"

# a corrupt checkpoint is refused with exit 2
"$segheap" simulate "$scenario" --out "$work/bad" --quiet --threads 2 2>/dev/null &
pid=$!
started "$work/bad"
sleep 0.25
kill -TERM "$pid"
wait "$pid"
printf '\x00\x00\x00\x00' | dd of="$work/bad/checkpoint.bin" bs=1 seek=200 conv=notrunc 2>/dev/null
"$segheap" simulate --resume "$work/bad" 2>"$work/err"
rc=$?
[[ $rc -eq 2 ]] && grep -q "corrupt" "$work/err" || fail "corrupt checkpoint: exit $rc, $(cat "$work/err")"
head -c 100 "$work/whole/final.csv" >"$work/foreign.bin"
mkdir -p "$work/foreign" && cp "$work/foreign.bin" "$work/foreign/checkpoint.bin"
"$segheap" simulate --resume "$work/foreign" 2>"$work/err"
[[ $? -eq 2 ]] && grep -q "not a segheap checkpoint" "$work/err" || fail "foreign checkpoint: $(cat "$work/err")"
# kills while checkpoints are written all the time (every ms): the previous checkpoint survives
# each, the next run clears the half-written temporary, and the end is the uninterrupted one's
"$segheap" simulate "$scenario" --out "$work/busy" --quiet --threads 2 --checkpoint-every 0.001 2>/dev/null &
kill_after_checkpoints $! "$work/busy" 3
for k in 1 2 3; do
  "$segheap" simulate --resume "$work/busy" --quiet --threads 2 --checkpoint-every 0.001 2>/dev/null &
  kill_after_checkpoints $! "$work/busy" $((1 + k))
done
[[ ! -e $work/busy/final.csv ]] || fail "the busy run finished before its last kill; nothing was tested"
# (a kill lands mid-write only now and then: a temporary as one leaves it, to be cleared)
head -c 5000 "$work/busy/checkpoint.bin" >"$work/busy/checkpoint.bin.tmp-4194301-12"
"$segheap" simulate --resume "$work/busy" --quiet --threads 2 || fail "resume after kills mid-checkpoint exited $?"
! ls -a "$work/busy" "$work/busy/snapshots" "$work/busy/vtk" | grep -q "\.tmp-" || fail "temporaries left: $(ls -a "$work/busy")"
cmp -s "$work/whole/final.csv" "$work/busy/final.csv" || fail "final.csv after kills mid-checkpoint differs"

# the scenario edited after the checkpoint: refused with the reason, resumed once restored
# interrupted SCENARIO OUT: a run stopped by SIGINT after a second, its checkpoint written
interrupted() {
  "$segheap" simulate "$1" --out "$2" --quiet --threads 2 2>/dev/null &
  local pid=$!
  started "$2"
  sleep 0.25
  kill -INT "$pid"
  wait "$pid"
  [[ -s $2/checkpoint.bin ]] || fail "no checkpoint of $1 after SIGINT"
}
cp "$scenario" "$work/edited.toml"
interrupted "$work/edited.toml" "$work/edit"
cp "$work/edited.toml" "$work/original.toml"
sed -i "s/^density = 1000.0/density = 1001.0/" "$work/edited.toml"  # (a comment alone changes nothing: accepted)
"$segheap" simulate --resume "$work/edit" --quiet 2>"$work/err"
[[ $? -eq 2 ]] && grep -q "edited.toml: changed since the checkpoint" "$work/err" || fail "edited scenario: $(cat "$work/err")"
cp "$work/original.toml" "$work/edited.toml"
"$segheap" simulate --resume "$work/edit" --quiet --threads 2 || fail "resume with the scenario restored exited $?"
cmp -s "$work/whole/final.csv" "$work/edit/final.csv" || fail "final.csv after the restored resume differs"
# an include edited after the checkpoint is refused too (the checkpoint holds the scenario as
# one file, includes and all)
python3 - "$scenario" "$work/split.toml" "$work/walls.toml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
block = re.search(r"\[\[material\]\]\nname = \"Perspex\"\n(?:[a-z_]+ = .*\n)+", text).group(0)
open(sys.argv[3], "w").write(block)
open(sys.argv[2], "w").write('include = ["walls.toml"]\n' + text.replace(block, ""))
PY
interrupted "$work/split.toml" "$work/split"
cp "$work/walls.toml" "$work/walls.orig"
sed -i 's/^density = 1190.0/density = 1200.0/' "$work/walls.toml"
"$segheap" simulate --resume "$work/split" --quiet 2>"$work/err"
[[ $? -eq 2 ]] && grep -q "split.toml: changed since the checkpoint .* or one of its includes did" "$work/err" ||
  fail "edited include: $(cat "$work/err")"
cp "$work/walls.orig" "$work/walls.toml"
"$segheap" simulate --resume "$work/split" --quiet --threads 2 || fail "resume with the include restored exited $?"
echo "resume ok"
