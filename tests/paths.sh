#!/usr/bin/env bash
# The files of a run (issue 13), on 2 ranks:
#  - two runs on one -o: the second is refused with one line (mpirun adds its banner) while the first runs (its lock
#    OUT.lock), and the first finishes with exit 0 and a complete, readable output;
#  - two runs sharing run.checkpoint: the same;
#  - --restart with -o pointing at another run's output: refused with one line, that output untouched;
#  - a restart with its own output continues (the run id matches), and no lock file is left;
#  - a scene whose 2 ranks do not fit this node's memory is refused before allocating.
# The duplicate paths and the missing checkpoint directory are cases of the hostile corpus.
# Usage: paths.sh MPCVES MPIEXEC
set -u
mpcves=$(realpath "$1") mpiexec=$2
h5dump=${MPCVES_H5DUMP-$(command -v h5dump)}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
passes=0 fails=0
ok() { passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
cat > s.ini <<'INI'
[box]
cells_x = 24
cells_y = 10
[solvent]
dt = 0.5
[walls]
velocity = 0.2
[run]
steps = 200
sample_every = 20
output = s.h5
INI
run() { timeout 120 "$mpiexec" -n 2 "$mpcves" run s.ini "$@"; }
# a long first run, in the background; waits until it has started stepping (its banner is out);
# first_finished stops it with SIGUSR1 to mpiexec (Open MPI forwards it to the ranks)
start_long() { # OUT ARGS...
    local out=$1; shift
    # mpiexec itself in the background (not under timeout, which does not pass SIGUSR1 on)
    "$mpiexec" -n 2 "$mpcves" run s.ini --set run.steps=2000000 --set run.progress_interval=1 "$@" > "$out" 2>&1 &
    long=$!
    for _ in $(seq 100); do grep -q "^step " "$out" 2> /dev/null && return; sleep 0.2; done
}
# the second run: refused with rc 1, exactly one line on stderr, matching PATTERN
second_refused() { # NAME PATTERN ARGS...
    local name=$1 pattern=$2; shift 2
    run "$@" > out2.txt 2> err2.txt
    local rc=$?
    if [ $rc -eq 1 ] && [ "$(grep -c "^mpcves" err2.txt)" -eq 1 ] && grep -q -- "$pattern" err2.txt; then ok; else
        bad "$name: rc $rc, stderr:"; cat err2.txt; fi
}
first_finished() { # NAME OUT H5
    kill -USR1 $long
    wait $long; local rc=$?
    if [ $rc -eq 0 ] && grep -q "^stopped at step .* (SIGUSR1)" "$2"; then ok; else bad "$1: first run rc $rc"; grep -v "^step" "$2"; fi
    if [ -z "$h5dump" ] || [ ! -x "$h5dump" ]; then
        echo "skipped: h5dump of $3 (h5dump not installed)"
    elif "$h5dump" -d /observables/temperature/step "$3" > /dev/null 2>&1; then ok; else bad "$1: $3 unreadable"; fi
}

# 1. two runs on one -o
start_long long1.txt -o one.h5
second_refused same-output "output = one.h5 is in use by another run (one.h5.lock is locked by pid" -o one.h5
first_finished same-output long1.txt one.h5

# 2. two runs sharing a checkpoint name
start_long long2.txt -o two.h5 --set run.checkpoint=shared.ckpt.h5
second_refused same-checkpoint "checkpoint = shared.ckpt.h5 is in use by another run" -o three.h5 --set run.checkpoint=shared.ckpt.h5
first_finished same-checkpoint long2.txt two.h5
[ -e three.h5 ] && bad "same-checkpoint: the refused run created its output" || ok

# 3. --restart with another run's output
run -o a.h5 > a.txt 2>&1 || bad "run a"
run -o b.h5 > b.txt 2>&1 || bad "run b"
sum=$(sha256sum b.h5)
second_refused other-output "-o points at another run's output: b.h5 carries run id [0-9a-f]*, the checkpoint a.ckpt.h5 run id" -o b.h5 --restart a.ckpt.h5 --set run.steps=400
[ "$(sha256sum b.h5)" = "$sum" ] && ok || bad "other-output: b.h5 changed"

# 4. its own output: continues; no lock file left behind by any run above
if run -o a.h5 --restart a.ckpt.h5 --set run.steps=400 > a2.txt 2>&1 && grep -q "restarted from a.ckpt.h5 at step 200" a2.txt; then ok; else bad "own restart"; cat a2.txt; fi
left=$(ls ./*.lock 2> /dev/null)
[ -z "$left" ] && ok || bad "lock files left: $left"

# 5. memory: 2 ranks of a 14000 x 14000 box (about 141 GiB) on this node, refused before allocating
#    (only where the machine has less than 128 GiB: elsewhere the run would start)
mem_kb=$(awk '/^MemTotal:/ {print $2}' /proc/meminfo 2> /dev/null)
if [ -n "$mem_kb" ] && [ "$mem_kb" -lt $((128 * 1024 * 1024)) ]; then
    second_refused node-memory "needs about 70.4 GiB per rank on 2 ranks .*, 141 GiB for the 2 ranks on this machine, which has" \
        --set box.cells_x=14000 --set box.cells_y=14000 -o mem.h5
    [ -e mem.h5 ] && bad "node-memory: the refused run created its output" || ok
else
    echo "skipped: the node-memory refusal (this machine has 128 GiB or more)"
fi

echo "paths: $passes passed, $fails failed"
[ $fails -eq 0 ]
