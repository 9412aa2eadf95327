#!/usr/bin/env bash
# Ensemble faults (issue 22), on 2 ranks as 2 one-rank members of a tiny vesicle-demo sweep:
# a member whose run fails (a garbage checkpoint) ends the whole job within seconds with one line
# naming its point, the finished points stay finished; a crashed member (kill -9) ends the job and
# its stale claim is taken over by the next ensemble, which finishes everything; a live claim (a
# process of this host) is skipped with its reason; run_point.sh and an ensemble share a directory
# (each skips the other's point); a damaged points.tsv (empty, a ../ directory) and a deleted
# point directory are refused or reported with one line. Usage: ensemble_faults.sh MPCVES MPIEXEC SRC
set -u
mpcves=$1 mpiexec=$2 src=$3
. "$(dirname "$0")/lib.sh"
export HDF5_USE_FILE_LOCKING=FALSE
show() { sed 's/^/    /' "$@" | head -30; }
ensemble() { timeout 120 "$mpiexec" -n 2 --bind-to none "$mpcves" ensemble "$@" --ranks-per-member 1; }

cp "$src/input/vesicle_demo.ini" demo.ini
sweep() { # sweep NAME STEPS: three lambdas
    printf '[sweep]\nbase = demo.ini\nreference = false\n[vary]\nrun.steps run.sample_every = %s 50\nvesicle.viscosity_contrast = 1, 2, 3\n' "$2" > "$1.sweep"
    "$mpcves" sweep "$1.sweep" -o "$1" > /dev/null
}

# --- a failing member ends the job at once, naming its point ---
sweep fail 400
echo garbage > fail/p0002/out.ckpt.h5
start=$(date +%s)
ensemble fail > f.out 2> f.err
rc=$? took=$(($(date +%s) - start))
lines=$(grep -c '^mpcves: error: ensemble member [01], point 2 (p0002): out.ckpt.h5: cannot be opened as HDF5' f.err)
if [ $rc -ne 0 ] && [ $rc -ne 124 ] && [ "$took" -lt 60 ] && [ "$lines" = 1 ] &&
   [ "$(grep -c '^mpcves: error' f.err)" = 1 ] && grep -q 'cannot be opened as HDF5' fail/p0002/failed &&
   [ ! -e fail/p0002/claim ] && { [ -f fail/p0000/done ] || [ -f fail/p0001/done ]; }; then
    ok "a failing member ended the job in ${took} s (rc $rc) with one line naming point 2; a finished point stayed finished"
else
    bad "failing member (rc $rc, ${took} s, $lines naming lines)"; show f.out f.err
fi
done_before=$(ls fail/p000*/done | wc -l)
rm fail/p0002/out.ckpt.h5
ensemble fail > f2.out 2> f2.err
rc=$?
if [ $rc -eq 0 ] && [ "$(ls fail/p000*/done | wc -l)" = 3 ] &&
   [ "$(grep -Ec '^[0-9] +p000[0-9] +finished before' f2.out)" = "$done_before" ]; then
    ok "the rerun kept the $done_before finished point(s) and finished the rest"
else
    bad "rerun after the failure (rc $rc)"; show f2.out f2.err
fi

# --- a point whose output cannot be written (a directory in its place) fails alone: the other
# members go on and finish theirs ---
sweep outdir 400
mkdir outdir/p0001/out.h5
ensemble outdir > o.out 2> o.err
rc=$?
if [ $rc -eq 1 ] && grep -q "out.h5 exists and is not a file" outdir/p0001/failed &&
   [ -f outdir/p0000/done ] && [ -f outdir/p0002/done ] && [ ! -e outdir/p0001/claim ] &&
   ! grep -q "MPI_ABORT" o.err; then
    ok "a point whose output is a directory failed alone; the other points finished (no abort)"
else
    bad "point with a directory for its output (rc $rc)"; show o.out o.err
fi

# --- a crashed member: the job ends, the next ensemble takes over its stale claim ---
sweep crash 3000
ensemble crash > c.out 2> c.err &
job=$!
for _ in $(seq 100); do [ "$(grep -c started c.out)" = 2 ] && break; sleep 0.1; done
pid=$(sed -n 's/.*, pid \([0-9]*\),.*/\1/p' crash/p0000/claim 2> /dev/null)
[ -n "$pid" ] && kill -9 "$pid"
start=$(date +%s)
wait $job
rc=$? took=$(($(date +%s) - start))
if [ -n "$pid" ] && [ $rc -ne 0 ] && [ $rc -ne 124 ] && [ "$took" -lt 30 ] && [ -f crash/p0000/claim ]; then
    ok "a member killed with SIGKILL ended the job in ${took} s (rc $rc), leaving its claim"
else
    bad "crashed member (pid '$pid', rc $rc, ${took} s)"; show c.out c.err
fi
# and a takeover lock that a runner killed while taking over p0000's claim left, two minutes ago
mkdir crash/p0000/claim.takeover && touch -d '2 minutes ago' crash/p0000/claim.takeover
ensemble crash > c2.out 2> c2.err
rc=$?
# the killed member's claim, or (when the job's abort reached the other member first) its
# partner's: some claim of the crashed job is taken over
stale=$(grep -c "took over the stale claim 'mpcves ensemble on [^']*' (its process is gone)" c2.out)
if [ $rc -eq 0 ] && [ "$stale" -ge 1 ] && [ ! -e crash/p0000/claim.takeover ] &&
   [ "$(ls crash/p000*/done | wc -l)" = 3 ] && ! ls crash/p*/claim > /dev/null 2>&1; then
    ok "the next ensemble took over the stale claim (clearing a killed runner's old lock) and finished every point"
else
    bad "stale claim (rc $rc)"; show c2.out c2.err
fi

# --- a live claim is skipped with its reason; run_point.sh honours the ensemble's claims ---
sweep live 400
sleep 60 &
holder=$!
echo "mpcves ensemble on $(hostname), pid $holder, member 0" > live/p0001/claim
ensemble live > l.out 2> l.err
rc=$?
if [ $rc -eq 0 ] && grep -Eq '^1 +p0001 +claimed' l.out &&
   grep -q "^point 1 (p0001) not run: claimed by mpcves ensemble on $(hostname), pid $holder, member 0; it runs there" l.out &&
   [ -f live/p0000/done ] && [ -f live/p0002/done ] && [ ! -f live/p0001/done ] && [ -f live/p0001/claim ]; then
    ok "a live claim is skipped and named in the summary; the other points ran"
else
    bad "live claim (rc $rc)"; show l.out l.err
fi
MPCVES=$mpcves live/run_point.sh 1 > rp.out 2>&1
rc=$?
if [ $rc -eq 73 ] && grep -q "point 1 (p0001): claimed by mpcves ensemble on .*, pid $holder" rp.out && [ ! -f live/p0001/done ]; then
    ok "run_point.sh leaves a point another runner holds (exit 73, one line)"
else
    bad "run_point.sh on a claimed point (rc $rc)"; show rp.out
fi
kill "$holder"; wait "$holder" 2> /dev/null
MPCVES=$mpcves live/run_point.sh 1 > rp2.out 2>&1
rc=$?
if [ $rc -eq 0 ] && grep -q "took over the stale claim" rp2.out && [ -f live/p0001/done ] && [ ! -e live/p0001/claim ]; then
    ok "run_point.sh takes over a stale claim, runs the point and releases its claim"
else
    bad "run_point.sh on a stale claim (rc $rc)"; show rp2.out
fi

# --- an ensemble and run_point.sh on one directory ---
sweep shared 3000
MPCVES=$mpcves shared/run_point.sh 0 > sp.out 2>&1 &
rp=$!
for _ in $(seq 50); do [ -f shared/p0000/claim ] && break; sleep 0.1; done
ensemble shared > s.out 2> s.err
rc=$?
wait $rp
rprc=$?
if [ $rc -eq 0 ] && [ $rprc -eq 0 ] && ! grep -q "point 0 (p0000) started" s.out &&
   [ "$(ls shared/p000*/done | wc -l)" = 3 ] && [ "$(grep -c '^self-check' shared/p0000/run.log)" = 1 ]; then
    ok "run_point.sh and an ensemble shared the directory, each point run once"
else
    bad "shared directory (ensemble rc $rc, run_point.sh rc $rprc)"; show s.out s.err sp.out
fi

# --- damaged directories ---
sweep dmg 400
cp dmg/points.tsv points.keep
: > dmg/points.tsv
ensemble dmg > d.out 2> d.err
rc=$?
if [ $rc -eq 1 ] && grep -q "^mpcves: error: .*/dmg/points.tsv is not the points table of mpcves sweep (it is empty)" d.err; then
    ok "an empty points.tsv is refused with one line (rc 1, no crash)"
else
    bad "empty points.tsv (rc $rc)"; show d.err
fi
sed 's/\tp0001\t/\t..\/..\/x\t/' points.keep > dmg/points.tsv
ensemble dmg > d.out 2> d.err
rc=$?
if [ $rc -eq 1 ] && grep -q "points.tsv:3: directory '../../x' is not a point directory pNNNN of the sweep" d.err; then
    ok "a ../ directory in points.tsv is refused"
else
    bad "../ in points.tsv (rc $rc)"; show d.err
fi
cp dmg/points.tsv dmg/points.bad
MPCVES=$mpcves dmg/run_point.sh 1 > d.out 2>&1
rc=$?
if [ $rc -eq 2 ] && grep -q "point 1 names '../../x', not a name inside the sweep" d.out; then
    ok "run_point.sh refuses it too"
else
    bad "run_point.sh with ../ (rc $rc)"; show d.out
fi
cp points.keep dmg/points.tsv
rm -r dmg/p0002
ensemble dmg > d.out 2> d.err
rc=$?
if [ $rc -eq 1 ] && grep -q "^point 2 (p0002) failed: its directory .*/dmg/p0002 is missing; write the sweep directory again" d.out &&
   grep -Eq "^2 +p0002 +missing" d.out && grep -q "3 points, 2 finished, 0 stopped (run again to continue), 1 failed" d.out &&
   [ -f dmg/p0000/done ] && [ -f dmg/p0001/done ]; then
    ok "a deleted point directory is reported as failed with its reason; the others ran"
else
    bad "deleted point directory (rc $rc)"; show d.out d.err
fi

echo "ensemble_faults: $fails failed"
[ $fails -eq 0 ]
