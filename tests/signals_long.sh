#!/usr/bin/env bash
# Signals to the long-running commands (issue 22; signals.sh has run's on 2 ranks):
#  - run: SIGUSR1 in a directory with a space and a quote, with --set and -o; the "continue with"
#    line, pasted into the shell, continues it to the end;
#  - reference: SIGUSR1 stops it with its checkpoint (exit 75, one line) and leaves an earlier
#    reference as it was; the same command continues it, to the eta_out of an uninterrupted run;
#  - ensemble: SIGUSR1 to mpirun stops both members with their checkpoints, the summary names the
#    points stopped, the claims are released, and the next ensemble finishes them;
#  - bench: SIGTERM ends it and the calibration it would replace is left as it was.
# Usage: signals_long.sh MPCVES MPIEXEC SRC
set -u
mpcves=$1 mpiexec=$2 src=$3
. "$(dirname "$0")/lib.sh"
export HDF5_USE_FILE_LOCKING=FALSE
show() { sed 's/^/    /' "$@" | head -20; }
# waits until file $1 holds a line matching $2 (at most 20 s)
await() { for _ in $(seq 200); do grep -q "$2" "$1" 2> /dev/null && return 0; sleep 0.1; done; return 1; }

# --- run: the continue line works as printed ---
mkdir "it's here"
cp "$src/input/vesicle_demo.ini" "it's here/demo.ini"
cd "it's here" || exit 1
"$mpcves" run demo.ini --set run.steps=30000 --set run.sample_every=50 -o "out put.h5" > r1.txt 2>&1 &
pid=$!
await r1.txt "^  stages:"
sleep 1
kill -USR1 $pid
wait $pid
rc=$?
hint=$(sed -n 's/^stopped at step .*; continue with: //p' r1.txt)
at=$(sed -n 's/^stopped at step \([0-9]*\) .*/\1/p' r1.txt)
# the rest of the run, shortened to 2000 steps past where it stopped (a fast host passes 3000
# steps in the second before the signal)
short=${hint/run.steps=30000/run.steps=$(( ${at:-0} + 2000 ))}
PATH=$(dirname "$mpcves"):$PATH eval "$short" > r2.txt 2>&1
rc2=$?
if [ $rc -eq 0 ] && [ -n "$hint" ] && [ $rc2 -eq 0 ] && grep -q "^restarted from out put.ckpt.h5 at step" r2.txt &&
   grep -q "run.steps=30000" <<< "$hint" && grep -q "'run.output=out put.h5'" <<< "$hint"; then
    ok "run: SIGUSR1, then the printed continue line (its --set and -o) finished the run"
else
    bad "run continue line (rc $rc, then $rc2): $hint"; show r1.txt r2.txt
fi
cd "$work" || exit 1

# --- reference: stop, keep the old file, continue to the uninterrupted result ---
cat > chan.ini <<'SCENE'
[box]
cells_x = 32
cells_y = 8
[solvent]
dt = 0.1
[walls]
enabled = true
velocity = 0.2
[run]
steps = 1000
sample_every = 50
output = chan.h5
SCENE
opts=(--target-error 0.01 --max-steps 100000) # a leg of several seconds, for the signal to land in
"$mpcves" reference chan.ini "${opts[@]}" -o whole.h5 > whole.txt 2>&1
cp whole.h5 old.h5 # an earlier reference, to be kept while a new one runs
cp old.h5 part.h5
"$mpcves" reference chan.ini "${opts[@]}" -o part.h5 > p1.txt 2>&1 &
pid=$!
await p1.txt "^reference for"
sleep 0.5
kill -USR1 $pid
wait $pid
rc=$?
same_old=0
cmp -s part.h5 old.h5 && same_old=1
"$mpcves" reference chan.ini "${opts[@]}" -o part.h5 > p2.txt 2>&1
rc2=$?
result() { sed -n 's/^reference: eta_out = \([^ ]*\) +- \([^ ]*\) .*/\1 \2/p' "$1"; }
if [ $rc -eq 75 ] && [ $same_old = 1 ] && [ "$(grep -c . p1.txt)" -le 3 ] && grep -q "^reference: stopped by a signal at step .*; checkpoint part.ckpt.h5; part.h5 is not written" p1.txt &&
   [ $rc2 -eq 0 ] && grep -q "^  continuing from part.ckpt.h5 at step" p2.txt && [ -n "$(result whole.txt)" ] &&
   [ "$(result p2.txt)" = "$(result whole.txt)" ] && [ ! -e part.ckpt.h5 ] && [ ! -e part.ckpt.h5.leg ]; then
    ok "reference: SIGUSR1 stopped it (75) with its checkpoint; the rerun continued to the uninterrupted eta_out $(result whole.txt)"
else
    bad "reference signal (rc $rc, then $rc2)"; show p1.txt p2.txt whole.txt
fi
cp old.h5 keep.h5
"$mpcves" reference chan.ini "${opts[@]}" -o keep.h5 > k1.txt 2>&1 &
pid=$!
await k1.txt "^reference for"
sleep 0.5
kill -TERM $pid
wait $pid
rc=$?
if [ $rc -eq 75 ] && cmp -s keep.h5 old.h5 && [ -f keep.ckpt.h5 ]; then
    ok "reference: SIGTERM left the earlier reference as it was"
else
    bad "reference SIGTERM (rc $rc)"; show k1.txt
fi

# --- ensemble: SIGUSR1 to mpirun ---
cp "$src/input/vesicle_demo.ini" demo.ini
printf '[sweep]\nbase = demo.ini\nreference = false\n[vary]\nrun.steps run.sample_every = 30000 50\nvesicle.viscosity_contrast = 1, 2\n' > s.sweep
"$mpcves" sweep s.sweep -o ens > /dev/null
"$mpiexec" -n 2 --bind-to none "$mpcves" ensemble ens --ranks-per-member 1 > e1.txt 2> e1.err &
pid=$!
await e1.txt "p0001) started" && await e1.txt "p0000) started"
sleep 0.5
kill -USR1 $pid
wait $pid
rc=$?
if [ $rc -eq 0 ] && grep -q "2 points, 0 finished, 2 stopped (run again to continue)" e1.txt &&
   ! ls ens/p*/claim > /dev/null 2>&1 && [ -f ens/p0000/out.ckpt.h5 ] && [ -f ens/p0001/out.ckpt.h5 ]; then
    ok "ensemble: SIGUSR1 stopped both members with checkpoints, claims released"
else
    bad "ensemble SIGUSR1 (rc $rc)"; show e1.txt e1.err
fi
sed -i 's/= 30000 50/= 3000 50/' s.sweep # the rest, shortened (run control: the points continue)
"$mpcves" sweep s.sweep -o ens > /dev/null
timeout 120 "$mpiexec" -n 2 --bind-to none "$mpcves" ensemble ens --ranks-per-member 1 > e2.txt 2> e2.err
rc=$?
if [ $rc -eq 0 ] && [ -f ens/p0000/done ] && [ -f ens/p0001/done ] && grep -q "^restarted from out.ckpt.h5" ens/p0001/run.log; then
    ok "ensemble: the next one continued both points from their checkpoints"
else
    bad "ensemble rerun (rc $rc)"; show e2.txt e2.err
fi

# --- bench: SIGTERM leaves the calibration as it was ---
printf '# mpcves calibration\nsolvent_ns_per_particle_step = 40\nmembrane_ns_per_bead_substep = 5\ncouple_ns_per_bead_step = 100\nranks = 1\n' > cal.ini
cp cal.ini cal.before
"$mpcves" bench --calibration cal.ini > b.txt 2>&1 &
pid=$!
sleep 2
kill -TERM $pid
start=$(date +%s)
wait $pid
rc=$? took=$(($(date +%s) - start))
if [ $rc -ne 0 ] && [ "$took" -le 5 ] && cmp -s cal.ini cal.before; then
    ok "bench: SIGTERM ended it (rc $rc) and left the calibration as it was"
else
    bad "bench SIGTERM (rc $rc, ${took} s)"; show b.txt
fi

echo "signals_long: $fails failed"
[ $fails -eq 0 ]
