#!/usr/bin/env bash
# Checkpoint and restart checks on 2 ranks, with a vesicle:
#  - 2N steps against N + restart + N: observables and membrane trajectory bitwise equal (h5diff);
#  - SIGUSR1 mid-run, sent to the ranks this script started (by PID): every rank stops, a checkpoint
#    is written, exit 0; the restart finishes;
#  - run.max_hours: the same, from the wall-clock limit;
#  - a checkpoint write killed before its rename leaves the previous checkpoint usable;
#  - bad checkpoints (not HDF5, not a checkpoint, truncated, another scene) are refused clearly;
#  - a restart on 1 rank from a 2-rank checkpoint redistributes, reseeds, says so, and finishes.
# The length checks need h5py in Debian's /usr/bin/python3 (or the interpreter in $MPCVES_PYTHON) and
# the bitwise checks need h5diff (or $MPCVES_H5DIFF; empty hides it): without them those checks print
# "skipped: ..." and the rest still runs.
# Usage: restart.sh MPCVES MPIEXEC
set -u
mpcves=$1 mpiexec=$2
py=${MPCVES_PYTHON-/usr/bin/python3}
h5diff=${MPCVES_H5DIFF-$(command -v h5diff)}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
here=$(cd "$(dirname "$0")" && pwd)
. "$here/ranks.sh"
scene="$here/../input/vesicle_demo.ini"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
passes=0 fails=0
ok() { passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
run() { timeout 300 "$mpiexec" -n "$1" "$mpcves" run "$scene" --set run.sample_every=100 "${@:2}"; }

# 1. bitwise continuation
F="--set run.fields_every=500"
run 2 --set run.steps=2000 $F -o full.h5 > full.txt 2>&1 || bad "full run"
run 2 --set run.steps=1250 $F -o half.h5 > half1.txt 2>&1 || bad "first leg"
cp half.ckpt.h5 leg1.ckpt.h5
cp half.h5 leg1.h5
run 2 --set run.steps=2000 $F -o half.h5 --restart half.ckpt.h5 > half2.txt 2>&1 || bad "second leg"
grep -q "restarted from half.ckpt.h5 at step 1250 (same ranks" half2.txt || bad "restart message"
# h5diff passes datasets of different shapes as "not comparable": check the lengths too
if [ -z "$py" ] || ! "$py" -c 'import h5py' > /dev/null 2>&1; then
    echo "skipped: series lengths after the restart (h5py not available in ${py:-no python})"
elif "$py" -c '
import h5py
for f in ("full", "half"):
    assert h5py.File(f + ".h5")["observables/viscosity/step"].shape == (20,), f
    assert h5py.File(f + ".fields.h5")["fields/step"].shape == (4,), f
    assert h5py.File(f + ".fields.h5")["fields/density"].shape == (4, 32, 16), f
'; then ok; else bad "restart: series of the wrong length"; fi
if [ -z "$h5diff" ] || [ ! -x "$h5diff" ]; then
    echo "skipped: bitwise comparison of the restart (h5diff not installed)"
elif "$h5diff" full.h5 half.h5 /observables /observables && "$h5diff" full.h5 half.h5 /particles /particles &&
   "$h5diff" full.fields.h5 half.fields.h5 /fields /fields; then ok; else bad "restart is not bitwise identical"; fi
# the means and errors must agree; the core-hours quoted beside them come from each leg's own speed
means() { grep -E "eta_I|<A>|viscosity \(wall" "$1" | sed 's/~[0-9.e+-]* core-hours//g'; }
if diff <(means full.txt) <(means half2.txt) > /dev/null; then ok; else bad "summaries differ"; diff <(means full.txt) <(means half2.txt) | head -6; fi
# h5diff can tell two runs apart (so the check above can fail)
if [ -z "$h5diff" ] || [ ! -x "$h5diff" ]; then
    echo "skipped: h5diff telling two seeds apart (h5diff not installed)"
else
    run 2 --set run.steps=2000 --set run.seed=9 -o other.h5 > /dev/null 2>&1
    if "$h5diff" -q full.h5 other.h5 /observables /observables > /dev/null 2>&1; then bad "h5diff sees no difference between seeds"; else ok; fi
fi

# 2. a signal mid-run, to the ranks of this mpiexec only (never by name: other jobs may run mpcves).
# The command runs in the background as timeout -> mpiexec -> ranks (Open MPI 4.1's mpirun forks the
# local ranks itself), so the ranks are the children of timeout's child running our binary.
timeout 300 "$mpiexec" -n 2 "$mpcves" run "$scene" --set run.sample_every=100 --set run.steps=400000 \
    --set run.progress_interval=1 -o sig.h5 > sig1.txt 2>&1 &
pid=$!
for _ in $(seq 60); do grep -q "^step " sig1.txt 2>/dev/null && break; sleep 1; done
ranks=""
for launcher in $(pgrep -P "$pid"); do ranks="$ranks $(ranks_of "$launcher" "$(readlink -f "$mpcves")")"; done
ranks=$(echo $ranks)
if [ "$(wc -w <<< "$ranks")" -eq 2 ]; then ok; else bad "expected 2 ranks under mpiexec (pid $pid), found '$ranks'"; ps -o pid,ppid,args --ppid "$pid"; fi
[ -n "$ranks" ] && kill -USR1 $ranks   # as SLURM's --signal does: every task gets it
wait $pid; rc=$?
if [ $rc -eq 0 ] && grep -q "stopped at step .* (SIGUSR1); checkpoint sig.ckpt.h5" sig1.txt && [ -f sig.ckpt.h5 ]; then ok; else bad "SIGUSR1 stop (rc $rc)"; cat sig1.txt; fi
stopped=$(sed -n 's/^stopped at step \([0-9]*\) .*/\1/p' sig1.txt)
run 2 --set run.steps=$((stopped + 500)) -o sig.h5 --restart sig.ckpt.h5 > sig2.txt 2>&1
if [ $? -eq 0 ] && grep -q "restarted from sig.ckpt.h5 at step $stopped" sig2.txt && grep -q "self-check: particles .* (ok)" sig2.txt; then ok; else bad "restart after SIGUSR1"; cat sig2.txt; fi

# 3. run.max_hours
run 2 --set run.steps=400000 --set run.max_hours=0.0005 -o hours.h5 > hours.txt 2>&1
if [ $? -eq 0 ] && grep -q "(run.max_hours); checkpoint hours.ckpt.h5" hours.txt && [ -f hours.ckpt.h5 ]; then ok; else bad "max_hours stop"; cat hours.txt; fi

# 4. a checkpoint write cut short before the rename
run 2 --set run.steps=500 -o cut.h5 > cut1.txt 2>&1
MPCVES_TEST_DIE_BEFORE_RENAME=1 run 2 --set run.steps=1000 -o cut.h5 --restart cut.ckpt.h5 > cut2.txt 2>&1
rc=$?
[ -f cut.ckpt.h5.tmp ] && tmp_left=1 || tmp_left=0
run 2 --set run.steps=1000 -o cut.h5 --restart cut.ckpt.h5 > cut3.txt 2>&1
if [ $rc -ne 0 ] && [ $tmp_left -eq 1 ] && grep -q "restarted from cut.ckpt.h5 at step 500" cut3.txt && grep -q "self-check: particles .* (ok)" cut3.txt; then ok; else bad "interrupted checkpoint write (rc $rc)"; cat cut2.txt cut3.txt | head -20; fi

# 5. bad checkpoints
expect_refusal() { # NAME PATTERN ARGS...
    local name=$1 pattern=$2; shift 2
    run 2 --set run.steps=2000 -o refuse.h5 "$@" > out.txt 2> err.txt
    local rc=$?
    if [ $rc -ne 0 ] && [ "$(grep -F -c -- "$pattern" err.txt)" -eq 1 ]; then ok; else bad "$name: rc $rc, '$pattern' not found once in:"; cat err.txt | head -5; fi
}
# The patterns are fixed strings, the messages of src/checkpoint.c's checkpoint_read.
unopenable="cannot be opened as HDF5 (missing, truncated or another kind of file); give a checkpoint written by mpcves"
cp "$scene" notes.txt
expect_refusal not-hdf5 "notes.txt: $unopenable" --restart notes.txt
expect_refusal not-checkpoint "full.h5: is not an mpcves checkpoint (no format attribute" --restart full.h5
# Cut inside the first 3000 bytes: HDF5 sees the end of file before the end of its address space.
head -c 3000 leg1.ckpt.h5 > truncated.h5
expect_refusal truncated "truncated.h5: $unopenable" --restart truncated.h5
expect_refusal other-scene "leg1.ckpt.h5: comes from another scene (the checkpoint has solvent.dt=0.015" $F --set solvent.dt=0.012 --restart leg1.ckpt.h5
expect_refusal missing "nothere.h5: $unopenable" --restart nothere.h5

# 6. another number of ranks
cp leg1.ckpt.h5 one.ckpt.h5
cp leg1.h5 one.h5
cp half.fields.h5 one.fields.h5
run 1 --set run.steps=1500 $F -o one.h5 --restart one.ckpt.h5 > one.txt 2>&1
if [ $? -eq 0 ] && grep -q "written on another number of ranks: particles redistributed and random streams reseeded" one.txt && grep -Eq "self-check: particles ([0-9]+) -> \1 \(ok\)" one.txt; then ok; else bad "restart on 1 rank"; cat one.txt | head; fi

echo "restart: $passes passed, $fails failed"
[ $fails -eq 0 ]
