#!/usr/bin/env bash
# Signals to a run on 2 ranks, with the vesicle demo (issue 13):
#  - SIGTERM to the ranks (scancel under srun): every rank stops within the stop check, writes a
#    checkpoint and exits 0;
#  - SIGUSR1 to mpirun (Open MPI forwards it; SLURM's --signal=USR1@T does the same): the same, and
#    mpirun exits 0;
#  - SIGTERM to mpirun: Open MPI 4.1 does not forward SIGTERM (it refuses it in
#    ess_base_forward_signals): it aborts the job, sending SIGTERM to the ranks and SIGKILL
#    odls_base_sigkill_timeout (1 s) later, and exits 1 whatever the ranks do. The ranks still stop
#    as promptly as under a direct SIGTERM (they get it at once) and, when their checkpoint fits in
#    that second, it is complete: the test checks that the run stopped at once, that mpirun's status
#    is 0 or 1 (not a crash), and that the checkpoint, when written, restarts.
# Every restart must continue from the step the stop line names.
# Usage: signals.sh MPCVES MPIEXEC
set -u
mpcves=$(realpath "$1") mpiexec=$2
here=$(cd "$(dirname "$0")" && pwd)
. "$here/ranks.sh"
scene="$here/../input/vesicle_demo.ini"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
passes=0 fails=0
ok() { passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
# start NAME: a long run in the background (its mpiexec in $pid) that has begun stepping
start() {
    "$mpiexec" -n 2 "$mpcves" run "$scene" --set run.sample_every=100 --set run.steps=400000 \
        --set run.progress_interval=1 -o "$1.h5" > "$1.txt" 2>&1 &
    pid=$!
    for _ in $(seq 100); do grep -q "^step " "$1.txt" 2> /dev/null && return; sleep 0.3; done
}
# stopped NAME RC WANT_RC: the stop line, the status, and a restart from its step
stopped() {
    local name=$1 rc=$2 want=$3 step
    step=$(sed -n 's/^stopped at step \([0-9]*\) of .*/\1/p' "$name.txt")
    if [ -n "$step" ] && grep -q "checkpoint $name.ckpt.h5" "$name.txt" && [[ " $want " == *" $rc "* ]]; then ok; else
        bad "$name: rc $rc (want $want), stop line: $(grep '^stopped' "$name.txt")"; tail -5 "$name.txt"; return; fi
    if timeout 120 "$mpiexec" -n 2 "$mpcves" run "$scene" --set run.sample_every=100 --set run.steps=$((step + 200)) \
        -o "$name.h5" --restart "$name.ckpt.h5" > "$name.2.txt" 2>&1 &&
        grep -q "restarted from $name.ckpt.h5 at step $step" "$name.2.txt"; then ok; else bad "$name: restart"; tail -3 "$name.2.txt"; fi
}

# 1. SIGTERM to the ranks
start term-ranks
r=$(ranks_of "$pid" "$mpcves")
[ "$(wc -w <<< "$r")" -eq 2 ] || bad "term-ranks: ranks '$r' under mpiexec $pid"
[ -n "$r" ] && kill -TERM $r
wait $pid; stopped term-ranks $? "0"

# 2. SIGUSR1 to mpirun
start usr1-mpirun
kill -USR1 $pid
wait $pid; stopped usr1-mpirun $? "0"

# 3. SIGTERM to mpirun
start term-mpirun
t0=$(date +%s.%N)
kill -TERM $pid
wait $pid; rc=$?
secs=$(echo "$(date +%s.%N) - $t0" | bc)
if [ "$(echo "$secs < 10" | bc)" = 1 ]; then ok; else bad "term-mpirun: took $secs s to end"; fi
if grep -q "^stopped at step" term-mpirun.txt; then
    stopped term-mpirun $rc "0 1"
elif [ $rc -eq 0 ] || [ $rc -eq 1 ]; then
    echo "note: term-mpirun: the ranks were killed before their checkpoint (rc $rc)"; ok
else
    bad "term-mpirun: rc $rc"
fi

echo "signals: $passes passed, $fails failed"
[ $fails -eq 0 ]
