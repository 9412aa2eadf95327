#!/usr/bin/env bash
# Sweeps and ensembles (issue 12). A tiny sweep of the vesicle demo (2000 steps; lambda = 1, 2, 3;
# with lambda = -1 it is refused before anything is written) run end to end on 2 ranks as an
# ensemble of 2 one-rank members, point 2 edited by hand to lambda = -1: the
# point directories, the outputs, the failing point reported without stopping the others, one
# summary table, a rerun that keeps the finished points, a sweep of other physics refused on the same
# directory, and the aggregate table of tools/sweep.py (skipped without numpy/h5py/matplotlib). Then
# the scripts of a sweep with references, replicas and a linked axis, run with a fake srun, mpirun,
# scontrol and sbatch on PATH that only echo: bash -n, the point a task id picks, the reference
# check, the requeue of a stopped task and its restart, the submission order, the plain runner. Last,
# the sweep file's one-line errors. Usage: sweep.sh MPCVES MPIEXEC SRC
set -u
mpcves=$1 mpiexec=$2 src=$3
. "$(dirname "$0")/lib.sh"
export HDF5_USE_FILE_LOCKING=FALSE MPLCONFIGDIR=$work/mpl
show() { sed 's/^/    /' "$@" | head -40; }

cp "$src/input/vesicle_demo.ini" demo.ini
cat > tiny.sweep <<'EOF'
; the vesicle demo, short: three lambdas
[sweep]
base = demo.ini
ranks = 1
time_limit = 1
reference = false
[vary]
run.steps run.sample_every = 2000 50   ; one axis of two keys
vesicle.viscosity_contrast = 1, 2, 3
EOF

# --- the directory ---
sed 's/= 1, 2, 3/= 1, 2, -1/' tiny.sweep > minus.sweep
"$mpcves" sweep minus.sweep -o grid > minus.txt 2>&1
rc=$?
if [ $rc -ne 0 ] && [ "$(grep -c '^mpcves: error: minus.sweep: point 2 (p0002) cannot run: --set vesicle.viscosity_contrast: .*-1 is out of range.*(nothing was written)$' minus.txt)" = 1 ] &&
   [ ! -e grid ]; then
    ok "a sweep with a point the scene refuses is refused before anything is written"
else
    bad "sweep with lambda = -1 (rc $rc)"; show minus.txt
fi
"$mpcves" sweep tiny.sweep -o grid > sweep.txt 2>&1
rc=$?
if [ $rc -eq 0 ] && [ "$(wc -l < grid/points.tsv)" = 4 ] &&
   grep -qx "1	p0001	run.steps=2000 run.sample_every=50 vesicle.viscosity_contrast=2" grid/points.tsv &&
   cmp -s grid/p0001/scene.ini demo.ini && grep -qx 'run.max_hours=0.833333' grid/p0001/point.args &&
   grep -qx 'run.output=out.h5' grid/p0001/point.args && ! grep -q eta_out grid/p0001/point.args &&
   [ "$(wc -l < grid/refs.tsv)" = 1 ] && [ ! -e grid/refs.slurm ]; then
    ok "sweep wrote 3 points, no references"
else
    bad "sweep directory (rc $rc)"; show sweep.txt grid/points.tsv grid/p0001/point.args
fi

# --- the ensemble: 2 members of 1 rank; point 2 edited to an override the scene refuses ---
sed -i 's/viscosity_contrast=3/viscosity_contrast=-1/' grid/p0002/point.args
timeout 300 "$mpiexec" -n 2 "$mpcves" ensemble grid --ranks-per-member 1 > ens.txt 2> ens.err
rc=$?
table_ok=1
for row in "0 p0000 finished" "1 p0001 finished" "2 p0002 failed"; do
    set -- $row
    grep -Eq "^$1 +$2 +$3 " ens.txt || table_ok=0
done
if [ $rc -ne 0 ] && [ $table_ok = 1 ] &&
   grep -q "3 points, 2 finished, 0 stopped (run again to continue), 1 failed, 0 not run" ens.txt &&
   [ "$(grep -c '^point 2 (p0002) failed: --set vesicle.viscosity_contrast' ens.txt)" = 1 ] &&
   [ -s grid/p0000/out.h5 ] && [ -f grid/p0000/done ] && [ -f grid/p0001/done ] &&
   [ -f grid/p0002/failed ] && [ ! -f grid/p0002/done ] && ! ls grid/p*/claim > /dev/null 2>&1 &&
   grep -q "lambda = 2 (m_in)" grid/p0001/run.log && grep -q "^self-check" grid/p0001/run.log; then
    ok "ensemble: two points finished in their directories, the bad one reported, claims released"
else
    bad "ensemble (rc $rc)"; show ens.txt ens.err grid/p0001/run.log
fi

# --- the sweep's run.max_hours is the ensemble job's: one member, three long points, a limit of
# 7.2 s (max_hours 5.4 s): the first point stops at it with its checkpoint, the others are not
# started (before, each point got the whole 5.4 s) ---
printf '[sweep]\nbase = demo.ini\nreference = false\ntime_limit = 0.002\n[vary]\nrun.steps = 2000000\nvesicle.viscosity_contrast = 1, 2, 3\n' > tl.sweep
start=$(date +%s)
timeout 120 "$mpiexec" -n 1 "$mpcves" ensemble tl.sweep --ranks-per-member 1 -o tl > tl.txt 2>&1
rc=$?
took=$(($(date +%s) - start))
if [ $rc -eq 0 ] && grep -Eq "^0 +p0000 +stopped " tl.txt && grep -Eq "^1 +p0001 +pending" tl.txt &&
   grep -Eq "^2 +p0002 +pending" tl.txt && [ -s tl/p0000/out.ckpt.h5 ] && [ ! -e tl/p0001/out.h5 ] &&
   [ $took -lt 20 ]; then
    ok "ensemble: the sweep's run.max_hours is the job's (one point stopped at it, the rest not started, ${took} s)"
else
    bad "ensemble's job time (rc $rc, $took s)"; show tl.txt
fi

# --- a tighter reference_error on a rerun measures the reference again; the same one keeps it ---
printf '[sweep]\nbase = demo.ini\nreference_error = 0.3\n[vary]\nrun.steps = 400\nvesicle.viscosity_contrast = 1, 2\n' > rr.sweep
"$mpcves" sweep rr.sweep -o rr > /dev/null 2>&1 && rr/run_ref.sh 0 > rr1.txt 2>&1
"$mpcves" sweep rr.sweep -o rr > rr2.txt 2>&1
same=$([ -f rr/refs/r00.done ] && echo 1)
sed -i 's/reference_error = 0.3/reference_error = 0.1/' rr.sweep
"$mpcves" sweep rr.sweep -o rr > rr3.txt 2>&1
if [ "$same" = 1 ] && ! grep -q "measures it again" rr2.txt && [ ! -f rr/refs/r00.done ] &&
   grep -q "reference 0 (r00.h5): measured to 0.3, the sweep asks 0.1: run_ref.sh measures it again" rr3.txt; then
    ok "a tighter reference_error measures the reference again"
else
    bad "tighter reference_error"; show rr1.txt rr2.txt rr3.txt
fi

# --- a rerun keeps the finished points ---
lines=$(wc -l < grid/p0000/run.log)
"$mpcves" sweep tiny.sweep -o grid > sweep2.txt 2>&1
timeout 300 "$mpiexec" -n 2 "$mpcves" ensemble grid --ranks-per-member 1 > ens2.txt 2> ens2.err
if grep -q "2 points finished before, kept" sweep2.txt && grep -Eq "^0 +p0000 +finished before" ens2.txt &&
   grep -Eq "^1 +p0001 +finished before" ens2.txt && grep -Eq "^2 +p0002 +finished" ens2.txt &&
   [ "$(wc -l < grid/p0000/run.log)" = "$lines" ] && [ -f grid/p0000/done ]; then
    ok "rerun of sweep and ensemble kept the finished points (and ran the restored one)"
else
    bad "rerun"; show sweep2.txt ens2.txt ens2.err
fi
sed 's/= 1, 2, 3/= 4, 2, 3/' tiny.sweep > other.sweep
"$mpcves" sweep other.sweep -o grid > other.txt 2>&1
rc=$?
if [ $rc -ne 0 ] && [ "$(grep -c "holds a run of other settings than point 0 of other.sweep (vesicle.viscosity_contrast=4)" other.txt)" = 1 ] &&
   grep -qx vesicle.viscosity_contrast=1 grid/p0000/point.args && [ -f grid/p0000/done ]; then
    ok "a sweep of other physics is refused on the same directory, nothing changed"
else
    bad "other physics (rc $rc)"; show other.txt
fi

# --- an ensemble whose points take a measured reference (a relative vesicle.eta_out path) ---
cat > refd.sweep <<'EOF'
[sweep]
base = demo.ini
reference = true
reference_error = 0.3
[vary]
run.steps run.sample_every = 1000 50
EOF
"$mpcves" sweep refd.sweep -o refd > refd.txt 2>&1
MPCVES=$mpcves refd/run_ref.sh 0 >> refd.txt 2>&1
timeout 300 "$mpiexec" -n 2 "$mpcves" ensemble refd --ranks-per-member 1 > ensr.txt 2> ensr.err
rc=$?
if [ $rc -eq 0 ] && [ -f refd/refs/r00.done ] && grep -Eq "^0 +p0000 +finished " ensr.txt &&
   grep -q "reference ../refs/r00.h5" refd/p0000/run.log; then
    ok "ensemble: a point reads its reference ../refs/r00.h5 from its own directory"
else
    bad "ensemble with a reference (rc $rc)"; show refd.txt ensr.txt ensr.err refd/refs/r00.log
fi

# --- the aggregate table ---
if /usr/bin/python3 -c 'import numpy, h5py, matplotlib' > /dev/null 2>&1; then
    "$src/tools/sweep.py" grid > agg.txt 2>&1
    rc=$?
    csv_ok=$(/usr/bin/python3 - grid/sweep.csv <<'EOF'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
good = [r for r in rows if r["status"] == "finished"]
print(int(len(rows) == 3 and [r["directory"] for r in rows] == ["p0000", "p0001", "p0002"]
          and [float(r["viscosity_contrast"]) for r in good] == [1.0, 2.0, 3.0]
          and all(math.isfinite(float(r[c])) for r in good for c in
                  ("eta_I_stresslet", "eta_I_stresslet_err", "eta_I", "theta", "sigma_theta", "A",
                   "sqrt_lambda_M", "sigma_m", "sigma_cm", "tau_c_simulated", "core_hours"))
          and all(int(r["steps"]) == 2000 for r in good)))
EOF
)
    if [ $rc -eq 0 ] && [ "$csv_ok" = 1 ] && grep -q "Keller-Skalak lambda_c(S\* = 0.8) = 3.656" agg.txt &&
       for f in fig02_eta_I fig04_theta fig06_asphericity fig07_eigenvalues fig08_sigma_eigenvalues fig10_sigma_cm; do
           [ -s "grid/$f.png" ] || exit 1; done; then
        ok "tools/sweep.py DIR: 3 rows with every mean, lambda_c 3.656 (DESIGN.md: 3.66), 6 figures"
    else
        bad "tools/sweep.py DIR (rc $rc, rows $csv_ok)"; show agg.txt
    fi
    # the figures again from that CSV alone, as the project's campaign redraws them; a CSV of other
    # columns is refused with one line
    "$src/tools/sweep.py" grid/sweep.csv -o fromcsv > fromcsv.txt 2>&1
    rc=$?
    printf 'a,b\n1,2\n' > other.csv
    "$src/tools/sweep.py" other.csv -o fromcsv2 > other.txt 2>&1
    rc2=$?
    if [ $rc -eq 0 ] && grep -q "3 points from grid/sweep.csv, 3 finished" fromcsv.txt &&
       for f in fig02_eta_I fig04_theta fig06_asphericity fig07_eigenvalues fig08_sigma_eigenvalues fig10_sigma_cm; do
           [ -s "fromcsv/$f.png" ] || exit 1; done &&
       [ $rc2 -ne 0 ] && [ "$(grep -c . other.txt)" = 1 ] && grep -q "is not the CSV of sweep directories" other.txt; then
        ok "tools/sweep.py CSV: the 6 figures again from the CSV; another CSV refused"
    else
        bad "tools/sweep.py CSV (rc $rc, $rc2)"; show fromcsv.txt other.txt
    fi
else
    echo "skipped: tools/sweep.py DIR (/usr/bin/python3 lacks numpy, h5py or matplotlib)"
fi

# --- the scripts, with fake launchers ---
mkdir fake
cat > fake/srun <<'EOF'
#!/usr/bin/env bash
# echoes its arguments; creates the file after -o (a reference); FAKE_STOP: prints the line of a stopped run
echo "FAKE $(basename "$0") $*"
prev=
for a in "$@"; do [ "$prev" = -o ] && : > "$a"; prev=$a; done
# (FAKE_TAG: each line tagged, as mpirun --tag-output does)
[ -n "${FAKE_STOP:-}" ] && echo "${FAKE_TAG:-}stopped at step 10 of 20 (SIGUSR1); checkpoint out.ckpt.h5; continue with: ..."
exit "${FAKE_RC:-0}"
EOF
cp fake/srun fake/mpirun
printf '#!/usr/bin/env bash\necho "$*" >> %s/scontrol.txt\n' "$work" > fake/scontrol
printf '#!/usr/bin/env bash\necho "$*" >> %s/sbatch.txt\n[ "$1" = --parsable ] && echo "4242;cluster"\nexit 0\n' "$work" > fake/sbatch
chmod +x fake/*
cat > scripts.sweep <<'EOF'
[sweep]
base = demo.ini
ranks = 4
time_limit = 2.5
replicas = 2
target_error = eta_intrinsic_stresslet:0.1, inclination:0.01
min_steps = 1000
reference_error = 0.004
[vary]
vesicle.reduced_area = 0.8, 0.9
vesicle.bending solvent.dt = 6.58 0.015, 10 0.01
EOF
"$mpcves" sweep scripts.sweep -o arr > arr.txt 2>&1
rc=$?
syntax=1
for f in arr/*.sh arr/refs.slurm; do bash -n "$f" || syntax=0; done
if [ $rc -eq 0 ] && ! grep -q warning arr.txt && [ $syntax = 1 ] && grep -q "8 points, 2 reference runs" arr.txt &&
   grep -qx '#SBATCH --array=0-7' arr/slurm.sh && grep -qx '#SBATCH --ntasks=4' arr/slurm.sh &&
   grep -qx '#SBATCH --time=2:30:00' arr/slurm.sh && grep -qx '#SBATCH --signal=USR1@300' arr/slurm.sh &&
   grep -qx '#SBATCH --requeue' arr/slurm.sh && grep -qx '#SBATCH --array=0-1' arr/refs.slurm &&
   grep -qx "trap '' USR1" arr/slurm.sh && grep -qx "trap '' USR1" arr/refs.slurm &&
   grep -qx 'run.max_hours=2.33333' arr/p0005/point.args &&
   grep -qx 'run.target_error=eta_intrinsic_stresslet:0.1, inclination:0.01' arr/p0005/point.args &&
   grep -qx 'vesicle.eta_out=../refs/r00.h5' arr/p0005/point.args &&
   grep -qx 'vesicle.eta_out=../refs/r01.h5' arr/p0006/point.args &&
   grep -qx 'solvent.dt=0.01' arr/refs/r01.args; then
    ok "job-array scripts pass bash -n; 8 points, 2 references (one per dt), limits and targets in point.args"
else
    bad "job-array sweep (rc $rc, syntax $syntax)"; show arr.txt arr/slurm.sh arr/p0005/point.args
fi
# a short time limit: the signal an eighth of it before the end, not 300 s (every leg would stop)
sed 's/^time_limit = 2.5$/time_limit = 0.05/' scripts.sweep > short.sweep
"$mpcves" sweep short.sweep -o short > short.txt 2>&1
if grep -qx '#SBATCH --signal=USR1@22' short/slurm.sh && grep -qx '#SBATCH --time=0:03:00' short/slurm.sh; then
    ok "a 3-minute limit: SIGUSR1 22 s before it"
else
    bad "short time limit's signal"; grep SBATCH short/slurm.sh
fi
# references follow the effective dt: solvent.mach derives it from kappa, not from lambda
printf '[sweep]\nbase = demo.ini\n[vary]\nsolvent.mach = 0.15\nvesicle.bending = 6.58, 10\nvesicle.viscosity_contrast = 1, 2\n' > mach.sweep
"$mpcves" sweep mach.sweep -o mach > mach.txt 2>&1
if grep -q "4 points, 2 reference runs" mach.txt && ! grep -q warning mach.txt &&
   [ "$(cat mach/p000[23]/point.args | grep -c 'vesicle.eta_out=../refs/r01.h5')" = 2 ] &&
   grep -qx 'vesicle.eta_out=../refs/r00.h5' mach/p0001/point.args; then
    ok "solvent.mach: one reference per kappa (dt differs), shared across lambda"
else
    bad "references with solvent.mach"; show mach.txt mach/refs.tsv
fi
(
    export PATH=$work/fake:$PATH SLURM_ARRAY_JOB_ID=99
    cd /  # slurm.sh finds its directory from SLURM_SUBMIT_DIR or its own path
    SLURM_ARRAY_TASK_ID=5 bash "$work/arr/slurm.sh" > "$work/task5a.txt" 2>&1; echo "rc $?" >> "$work/task5a.txt"
    SLURM_ARRAY_TASK_ID=0 bash "$work/arr/refs.slurm" > "$work/ref0.txt" 2>&1
    SLURM_ARRAY_TASK_ID=5 bash "$work/arr/slurm.sh" > "$work/task5.txt" 2>&1
    SLURM_ARRAY_TASK_ID=1 bash "$work/arr/refs.slurm" >> "$work/ref0.txt" 2>&1
    SLURM_ARRAY_TASK_ID=6 FAKE_STOP=1 bash "$work/arr/slurm.sh" > "$work/task6.txt" 2>&1
    : > "$work/arr/p0006/out.ckpt.h5"
    SLURM_ARRAY_TASK_ID=6 bash "$work/arr/slurm.sh" >> "$work/task6.txt" 2>&1
)
want="FAKE srun $mpcves run scene.ini --set vesicle.reduced_area=0.9 --set vesicle.bending=6.58 --set solvent.dt=0.015 --set run.seed=2 --set run.output=out.h5"
if grep -q "rc 2" task5a.txt && grep -q "its reference ../refs/r00.h5 is missing" task5a.txt &&
   grep -q "FAKE srun $mpcves reference ../scene.ini --set vesicle.reduced_area=0.8 --set vesicle.bending=6.58 --set solvent.dt=0.015 --set run.seed=1 --target-error 0.004 -o r00.h5" arr/refs/r00.log &&
   [ -f arr/refs/r00.done ] && grep -qF -- "$want" arr/p0005/run.log && grep -q -- "--set vesicle.eta_out=../refs/r00.h5$" arr/p0005/run.log &&
   [ -f arr/p0005/done ] && [ ! -f arr/p0005/failed ]; then
    ok "task 5 picks point 5 (S* 0.9, kappa 6.58, seed 2), waits for its reference (run to reference_error), then runs and finishes"
else
    bad "task 5"; show task5a.txt task5.txt arr/p0005/run.log arr/refs/r00.log
fi
if grep -qx "requeue 99_6" scontrol.txt && [ "$(wc -l < scontrol.txt)" = 1 ] &&
   [ "$(grep -c -- "--restart out.ckpt.h5" arr/p0006/run.log)" = 1 ] &&
   tail -1 arr/p0006/run.log | grep -q -- "--restart out.ckpt.h5$" && [ -f arr/p0006/done ]; then
    ok "a stopped task requeues itself, and continues from its checkpoint"
else
    bad "requeue"; show task6.txt scontrol.txt arr/p0006/run.log
fi
rm -f arr/refs/r01.done
(cd arr && PATH=$work/fake:$PATH ./submit.sh > "$work/submit.txt" 2>&1)
if [ "$(sed -n 1p sbatch.txt)" = "--parsable refs.slurm" ] &&
   [ "$(sed -n 2p sbatch.txt)" = "--dependency=afterok:4242 --kill-on-invalid-dep=yes slurm.sh" ]; then
    ok "submit.sh: references first, the array after them (afterok)"
else
    bad "submit.sh"; show submit.txt sbatch.txt
fi
PATH=$work/fake:$PATH arr/run_all.sh > all.txt 2>&1
rc=$?
if [ $rc -eq 0 ] && grep -q "run_all.sh: 8 points finished, 0 stopped (run again to continue), 0 run by another runner, 0 failed" all.txt &&
   grep -q "FAKE mpirun --bind-to none -n 4 $mpcves run scene.ini --set vesicle.reduced_area=0.8" arr/p0000/run.log &&
   [ "$(grep -c "FAKE" arr/p0005/run.log)" = 1 ]; then
    ok "run_all.sh runs the references and the unfinished points, skips the finished ones"
else
    bad "run_all.sh (rc $rc)"; show all.txt
fi

# --- a numeric vesicle.eta_out is a value, not a reference file to wait for ---
printf '[sweep]\nbase = demo.ini\nreference = false\n[vary]\nvesicle.eta_out = 60\nvesicle.viscosity_contrast = 1, 2\n' > numeric.sweep
"$mpcves" sweep numeric.sweep -o num > num.txt 2>&1
PATH=$work/fake:$PATH num/run_point.sh 1 mpirun -n 1 > num_run.txt 2>&1
rc=$?
if [ $rc -eq 0 ] && grep -qx 'vesicle.eta_out=60' num/p0001/point.args && ! grep -q missing num_run.txt &&
   grep -q "FAKE mpirun -n 1 $mpcves run scene.ini" num/p0001/run.log; then
    ok "run_point.sh: a numeric vesicle.eta_out runs (no reference file looked for)"
else
    bad "run_point.sh with vesicle.eta_out = 60 (rc $rc)"; show num.txt num_run.txt
fi

# --- writing a sweep again replaces its scripts by rename, never in place: a runner executing one
# keeps reading the text it started with ---
before=$(stat -c %i num/run_point.sh)
"$mpcves" sweep numeric.sweep -o num > num2.txt 2>&1
rc=$?
if [ $rc -eq 0 ] && [ "$(stat -c %i num/run_point.sh)" != "$before" ] && ! ls num/*.tmp > /dev/null 2>&1; then
    ok "mpcves sweep again: the scripts replaced by rename (a running script keeps its text)"
else
    bad "mpcves sweep again: run_point.sh rewritten in place (rc $rc)"; show num2.txt
fi

# --- a leg that wrote its stop line is stopped (75), even when the launcher exits 1 (Open MPI's
# mpirun, itself sent the SIGTERM it passes on) ---
rm -f num/p0000/done
PATH=$work/fake:$PATH FAKE_STOP=1 FAKE_RC=1 num/run_point.sh 0 mpirun -n 1 > stop_rc.txt 2>&1
rc=$?
if [ $rc -eq 75 ] && [ ! -f num/p0000/failed ] && grep -q "stopped with a checkpoint" stop_rc.txt; then
    ok "run_point.sh: a stopped leg is 75 whatever the launcher's exit status"
else
    bad "run_point.sh: a stopped leg under a launcher exiting 1 (rc $rc)"; show stop_rc.txt
fi
# ... and when the launcher tags its lines (mpirun --tag-output, srun --label)
rm -f num/p0000/done
PATH=$work/fake:$PATH FAKE_STOP=1 FAKE_TAG='[1,0]<stdout>:' num/run_point.sh 0 mpirun --tag-output -n 1 > stop_tag.txt 2>&1
rc=$?
if [ $rc -eq 75 ] && [ ! -f num/p0000/done ] && grep -q "stopped with a checkpoint" stop_tag.txt; then
    ok "run_point.sh: a stopped leg is 75 under a launcher that tags its lines"
else
    bad "run_point.sh: a stopped leg with tagged lines (rc $rc)"; show stop_tag.txt
fi
# --- a reference another runner measures (its claim): the reference and its points are busy (73),
# not failed ---
rm -f arr/refs/r00.done arr/refs/r00.h5 arr/p0000/done
sleep 300 &
holder=$!
printf 'run_ref.sh on %s, pid %s\n' "$(hostname)" "$holder" > arr/refs/r00.claim
PATH=$work/fake:$PATH arr/run_ref.sh 0 mpirun -n 1 > ref_busy.txt 2>&1
rc_ref=$?
PATH=$work/fake:$PATH arr/run_point.sh 0 mpirun -n 1 > point_busy.txt 2>&1
rc_point=$?
kill $holder
wait $holder 2> /dev/null
# its process gone, the claim is stale; while another runner takes it over (its lock), it is busy
stale_claim=$(cat arr/refs/r00.claim)
mkdir arr/refs/r00.claim.takeover
PATH=$work/fake:$PATH arr/run_ref.sh 0 mpirun -n 1 > ref_locked.txt 2>&1
rc_locked=$?
if [ $rc_locked -eq 73 ] && [ "$(cat arr/refs/r00.claim)" = "$stale_claim" ] && [ -d arr/refs/r00.claim.takeover ]; then
    ok "run_ref.sh: a stale claim that another runner is taking over (its lock) is left to it (73)"
else
    bad "run_ref.sh beside a takeover lock (rc $rc_locked)"; show ref_locked.txt
fi
# a lock left by a killed runner is cleared after a minute, and the stale claim taken over
touch -d '2 minutes ago' arr/refs/r00.claim.takeover
PATH=$work/fake:$PATH arr/run_ref.sh 0 mpirun -n 1 > ref_stale.txt 2>&1
rc_stale=$?
if [ $rc_ref -eq 73 ] && grep -q "measured by run_ref.sh on" ref_busy.txt && [ $rc_point -eq 73 ] &&
   grep -q "its reference ../refs/r00.h5 is being measured" point_busy.txt && [ ! -f arr/p0000/failed ] &&
   [ $rc_stale -eq 0 ] && grep -q "took over the stale claim" ref_stale.txt && [ ! -e arr/refs/r00.claim ] &&
   [ ! -e arr/refs/r00.claim.takeover ]; then
    ok "run_ref.sh: a reference claimed by a live runner is busy (73), and so are its points; a stale claim is taken over"
else
    bad "run_ref.sh's claim (rc $rc_ref, $rc_point, $rc_stale)"; show ref_busy.txt point_busy.txt ref_stale.txt
fi

# --- the sweep file's errors: one line each, naming file, line and fix ---
check_error() { # FILE-TEXT EXPECTED
    printf '%s\n' "$1" > bad.sweep
    "$mpcves" sweep bad.sweep -o badgrid > bad.txt 2>&1
    local rc=$?
    if [ $rc -ne 0 ] && [ "$(wc -l < bad.txt)" = 1 ] && grep -qF -- "$2" bad.txt && [ ! -e badgrid ]; then
        ok "refused: $2"
    else
        bad "bad sweep (rc $rc), expected: $2"; show bad.txt
    fi
}
check_error $'[sweep]\nbase = demo.ini\nrank = 2' \
    "bad.sweep:3: unknown key 'rank' in [sweep]; the keys of [sweep] are: base, ranks,"
check_error $'[sweep]\nbase = demo.ini\n[vary]\nvesicle.eta_out = 24, 30' \
    "bad.sweep:4: [vary] vesicle.eta_out is set by the sweep to each point's measured reference"
check_error $'[sweep]\nbase = demo.ini\n[vary]\nvesicle.viscosity = 1, 2' \
    "bad.sweep:4: [vary] 'vesicle.viscosity' is not a scene key"
check_error $'[sweep]\nbase = demo.ini\n[vary]\nvesicle.bending solvent.dt = 6.58 0.015, 10' \
    "bad.sweep:4: [vary] value 2 gives 1 value for the 2 keys of the line"
check_error $'[sweep]\nbase = demo.ini\nreplicas = 2\n[vary]\nrun.seed = 1, 2' \
    "bad.sweep:5: [vary] run.seed is also set by [sweep] replicas; keep one"
check_error $'[sweep]\nbase = demo.ini\n[vary]\nvesicle.bending = 6.58,, 10' \
    "bad.sweep:4: [vary] vesicle.bending: value 2 of the list is empty"
check_error $'[vary]\nvesicle.bending = 1' \
    "bad.sweep: required key 'base' is missing from [sweep]"
check_error $'[sweep]\nbase = "demo.ini\n[vary]\nvesicle.bending = 1, 2' \
    "bad.sweep:2: [sweep] base = \"demo.ini opens a quote that it does not close"
# a [sweep] value in quotes, as a scene value (a '#' inside them starts no comment)
printf '[sweep]\nbase = "demo #1.ini" # the base\nreference = false\n[vary]\nvesicle.viscosity_contrast = 1, 2\n' > quoted.sweep
cp demo.ini "demo #1.ini"
if "$mpcves" sweep quoted.sweep -o quoted > quoted.txt 2>&1 && grep -q "^wrote quoted: 2 points" quoted.txt; then
    ok "a quoted [sweep] base"
else
    bad "a quoted [sweep] base"; show quoted.txt
fi

[ $fails -eq 0 ] && echo "sweep: all passed" || echo "sweep: $fails failed"
[ $fails -eq 0 ]
