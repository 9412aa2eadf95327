#!/usr/bin/env bash
# run.target_error: a run stops before run.steps once the block error of a mean is below its
# target, with a checkpoint and exit 0; a restart with a tighter target continues and stops later;
# a name the scene does not keep is refused with one line. Usage: target.sh MPCVES MPIEXEC SRC
set -u
mpcves=$1 mpiexec=$2 src=$3
. "$(dirname "$0")/lib.sh"
# the demo's Couette channel, half as long: eta's block error falls below 0.25 after a few
# thousand steps and below 0.17 later, both well before the 40000 steps
common=(--set box.cells_x=32 --set run.steps=40000 --set run.sample_every=20 --set run.profile_every=10 -o t.h5 --quiet)
run() { timeout 300 "$mpiexec" -n 2 "$mpcves" run "$src/input/demo.ini" "$@" > out.txt 2> err.txt; }

run "${common[@]}" --set run.target_error=viscosity:0.25
rc=$?
first=$(sed -n 's/^target errors reached at step \([0-9]*\) of 40000 .*/\1/p' out.txt)
if [ $rc -eq 0 ] && [ -n "$first" ] && [ "$first" -lt 40000 ] && [ -f t.ckpt.h5 ]; then
    ok "stopped at step $first with a checkpoint"
else
    bad "first leg (rc $rc)"; cat out.txt err.txt | head -20
fi

run "${common[@]}" --set run.target_error=viscosity:0.17 --restart t.ckpt.h5
rc=$?
second=$(sed -n 's/^target errors reached at step \([0-9]*\) of 40000 .*/\1/p' out.txt)
[ -z "$second" ] && grep -q "^self-check" out.txt && second=40000
if [ $rc -eq 0 ] && [ -n "$first" ] && [ -n "$second" ] && [ "$second" -gt "$first" ] &&
   grep -q "restarted from t.ckpt.h5 at step $first" out.txt; then
    ok "restart with a tighter target went on to step $second"
else
    bad "second leg (rc $rc, first $first, second $second)"; cat out.txt err.txt | head -20
fi

run "${common[@]}" --set run.target_error=viscosty:0.1
rc=$?
if [ $rc -ne 0 ] && [ "$(grep -c "target_error: 'viscosty' is not a mean this scene keeps; it keeps: viscosity" err.txt)" -eq 1 ]; then
    ok "unknown name refused"
else
    bad "unknown name (rc $rc)"; head -3 err.txt
fi
[ $fails -eq 0 ] && echo "target: all passed" || echo "target: $fails failed"
[ $fails -eq 0 ]
