#!/usr/bin/env bash
# Output safety of the commands that write (issue 22): each refusal leaves every file as it was.
# reference: -o the scene, -o a file that is no reference, -o an existing reference with a refused
# option (and the reference written only at the end, replacing the old one); sweep and ensemble:
# -o a directory of the user's; bench: a --calibration file that is no calibration; run: -o the
# scene (hostile.sh has more). Usage: output_safety.sh MPCVES MPIEXEC SRC
set -u
mpcves=$1 src=$3
. "$(dirname "$0")/lib.sh"
export HDF5_USE_FILE_LOCKING=FALSE
show() { sed 's/^/    /' "$@" | head -20; }
# refused CASE EXPECTED_LINE FILE... -- COMMAND...: exit 1, the one line, the files unchanged
refused() {
    local name=$1 want=$2
    shift 2
    local files=()
    while [ "$1" != -- ]; do files+=("$1"); shift; done
    shift
    for f in "${files[@]}"; do cp -a "$f" "$f.before"; done
    "$@" > out.txt 2>&1
    local rc=$? same=1
    for f in "${files[@]}"; do cmp -s "$f" "$f.before" || same=0; done
    if [ $rc -eq 1 ] && [ "$(grep -c . out.txt)" = 1 ] && grep -qF -- "$want" out.txt && [ $same = 1 ]; then
        ok "$name: refused with one line, files unchanged"
    else
        bad "$name (rc $rc, unchanged $same)"; show out.txt
    fi
}

cat > chan.ini <<'EOF'
[box]
cells_x = 16
cells_y = 8
[solvent]
dt = 0.1
[walls]
enabled = true
velocity = 0.2
[run]
steps = 2000
sample_every = 50
output = chan.h5
EOF
"$mpcves" reference chan.ini -o keep.h5 --target-error 0.3 --max-steps 2000 > ref.txt 2>&1
rc=$?
if { [ $rc -eq 0 ] || [ $rc -eq 3 ]; } && [ -s keep.h5 ] && [ ! -e keep.h5.tmp ] && [ ! -e keep.ckpt.h5 ]; then
    ok "reference wrote keep.h5 (no .tmp, no checkpoint left)"
else
    bad "reference (rc $rc)"; show ref.txt
fi
refused "reference -o SCENE" "-o chan.ini is the scene file" chan.ini -- "$mpcves" reference chan.ini -o chan.ini
echo "my notes" > notes.h5
refused "reference -o a file that is no reference" "-o notes.h5 exists and is not a reference file" notes.h5 -- \
    "$mpcves" reference chan.ini -o notes.h5
refused "reference -o keep.h5 with a refused --max-steps" "--max-steps 10 is not a whole number" keep.h5 -- \
    "$mpcves" reference chan.ini -o keep.h5 --max-steps 10
refused "reference -o keep.h5 with a refused --wall-velocity" "--wall-velocity = 5 exceeds" keep.h5 -- \
    "$mpcves" reference chan.ini -o keep.h5 --wall-velocity 5
"$mpcves" reference chan.ini -o keep.h5 --target-error 0.3 --max-steps 2000 --set run.seed=2 > ref2.txt 2>&1
rc=$?
if { [ $rc -eq 0 ] || [ $rc -eq 3 ]; } && ! cmp -s keep.h5 keep.h5.before && [ ! -e keep.h5.tmp ]; then
    ok "a new reference replaces an old one"
else
    bad "reference over a reference (rc $rc)"; show ref2.txt
fi
# The reference file cannot be written at the end (its .tmp's name taken by a directory once the
# run has started): one line, the old reference as it was, the legs kept in the checkpoint; the
# same command then writes it from the checkpoint without running the legs again.
cp -a keep.h5 keep.h5.before
R=(reference chan.ini -o keep.h5 --target-error 0.01 --max-steps 400000 --set run.seed=3)
"$mpcves" "${R[@]}" > ref3.txt 2>&1 &
pid=$!
for _ in $(seq 1 600); do grep -q "^reference for" ref3.txt && break; sleep 0.05; done
mkdir keep.h5.tmp
wait $pid
rc=$?
if [ $rc -eq 1 ] && cmp -s keep.h5 keep.h5.before && [ -s keep.ckpt.h5 ] &&
   grep -q "^mpcves: error: cannot create keep.h5.tmp .*keep.h5 is left as it was and the measurement is kept in keep.ckpt.h5" ref3.txt &&
   [ "$(grep -c 'error' ref3.txt)" = 1 ]; then
    ok "a reference that cannot be written: one line, the old one kept, the legs in the checkpoint"
else
    bad "reference that cannot be written (rc $rc)"; show ref3.txt
fi
rmdir keep.h5.tmp
"$mpcves" "${R[@]}" > ref4.txt 2>&1
rc=$?
if [ $rc -eq 0 ] && grep -q "continuing from keep.ckpt.h5" ref4.txt && [ "$(grep -c '^  leg' ref4.txt)" = 1 ] &&
   ! cmp -s keep.h5 keep.h5.before && [ ! -e keep.ckpt.h5 ] && [ ! -e keep.h5.tmp ]; then
    ok "the same command then writes it from the checkpoint"
else
    bad "rerun after a failed reference write (rc $rc)"; show ref4.txt
fi

cp "$src/input/vesicle_demo.ini" demo.ini
printf '[sweep]\nbase = demo.ini\nreference = false\n[vary]\nrun.steps run.sample_every = 200 50\n' > s.sweep
mkdir mine
printf 'my scene\n' > mine/scene.ini
printf 'my table\n' > mine/points.tsv
printf '#!/bin/sh\necho mine\n' > mine/run_all.sh
refused "sweep -o a directory of the user's" "-o mine holds files and is not a directory of mpcves sweep" \
    mine/scene.ini mine/points.tsv mine/run_all.sh -- "$mpcves" sweep s.sweep -o mine
refused "ensemble SWEEP -o a directory of the user's" "-o mine holds files and is not a directory of mpcves sweep" \
    mine/scene.ini mine/points.tsv mine/run_all.sh -- "$mpcves" ensemble s.sweep -o mine --ranks-per-member 1
mkdir empty
if "$mpcves" sweep s.sweep -o empty > e.txt 2>&1 && [ -f empty/points.tsv ] &&
   "$mpcves" sweep s.sweep -o empty > e2.txt 2>&1; then
    ok "sweep -o an empty directory, then again onto its own directory"
else
    bad "sweep -o empty"; show e.txt e2.txt
fi

printf 'not a calibration\n' > cal.ini
refused "bench --calibration a file that is no calibration" "--calibration cal.ini exists and is not a calibration" \
    cal.ini -- "$mpcves" bench --calibration cal.ini
refused "plan --calibration a file that is no calibration" "cal.ini is not a calibration of mpcves bench" \
    cal.ini -- "$mpcves" plan demo.ini --calibration cal.ini
refused "run -o the scene" "and the scene file (chan.ini) are the same file" chan.ini -- "$mpcves" run chan.ini -o chan.ini

refused "reference with a target error of decades" "beyond the limit of 1e+14 updates; give a larger target error" -- \
    timeout 20 "$mpcves" reference chan.ini --target-error 1e-6 -o big.h5
# run from the start: a file that is no mpcves output, the reference it reads, a stopped run's checkpoint
refused "run -o a file that is no mpcves output" "output = notes.h5 exists and is not an mpcves output" \
    notes.h5 -- "$mpcves" run chan.ini -o notes.h5
"$mpcves" reference demo.ini -o dref.h5 --target-error 0.3 --max-steps 2000 > dref.txt 2>&1
refused "run -o the reference it reads" "vesicle.eta_out (dref.h5) and run.output (dref.h5) are the same file" \
    dref.h5 -- "$mpcves" run demo.ini --set vesicle.eta_out=dref.h5 -o dref.h5
# a restart whose reference file was replaced: the message names vesicle.eta_out, not only the wall
"$mpcves" reference demo.ini -o dref2.h5 --target-error 0.3 --max-steps 2000 --set run.seed=5 > dref2.txt 2>&1
cp dref.h5 cur.h5
"$mpcves" run demo.ini --set vesicle.eta_out=cur.h5 --set run.steps=400000 --set run.max_hours=0.0003 -o evs.h5 > evs.txt 2>&1
cp dref2.h5 cur.h5
refused "restart after its reference file was replaced" \
    "the wall velocity follows from vesicle.eta_out = cur.h5, which now holds another eta_out" evs.h5 evs.ckpt.h5 -- \
    "$mpcves" run demo.ini --set vesicle.eta_out=cur.h5 --set run.steps=400000 -o evs.h5 --restart evs.ckpt.h5
"$mpcves" run chan.ini --set run.steps=400000 --set run.max_hours=0.0003 -o stopped.h5 > stopped.txt 2>&1
if grep -q "(run.max_hours); checkpoint stopped.ckpt.h5" stopped.txt; then
    refused "run from the start over a stopped run's checkpoint" \
        "checkpoint = stopped.ckpt.h5 holds a run stopped at step" stopped.h5 stopped.ckpt.h5 -- \
        "$mpcves" run chan.ini --set run.steps=400000 -o stopped.h5
    # its output damaged, then gone: the restart names which
    head -c 3000 stopped.h5 > cut.h5 && mv cut.h5 stopped.h5
    refused "restart into a truncated output" "output = stopped.h5 cannot be reopened to continue: HDF5 cannot open it" \
        stopped.h5 stopped.ckpt.h5 -- "$mpcves" run chan.ini --set run.steps=400000 -o stopped.h5 --restart stopped.ckpt.h5
    rm stopped.h5
    refused "restart without its output" "output = stopped.h5 cannot be reopened to continue: it is missing" \
        stopped.ckpt.h5 -- "$mpcves" run chan.ini --set run.steps=400000 -o stopped.h5 --restart stopped.ckpt.h5
else
    bad "a run stopped by run.max_hours"; show stopped.txt
fi
"$mpcves" run chan.ini --set run.steps=400000 --set run.max_hours=0.0003 --set run.checkpoint=none -o none > nockpt.txt 2>&1
if grep -q "^stopped at step [0-9]* of 400000 (run.max_hours); nothing saved (run.checkpoint = none): it cannot be continued" nockpt.txt; then
    ok "a stop without a checkpoint says that nothing can be continued"
else
    bad "a stop with run.checkpoint = none"; show nockpt.txt
fi
# FIFOs are refused, not waited on
mkfifo fifo.sweep fifo.h5
refused "sweep FIFO" "cannot read sweep file fifo.sweep: not a regular file" -- timeout 20 "$mpcves" sweep fifo.sweep -o f
refused "run with vesicle.eta_out = FIFO" "eta_out = fifo.h5: it is neither auto, a number nor a readable HDF5 file (not a regular file)" -- \
    timeout 20 "$mpcves" run demo.ini --set vesicle.eta_out=fifo.h5 -o none
refused "plan --calibration FIFO" "cannot read the calibration fifo.h5: it is not a regular file" -- \
    timeout 20 "$mpcves" plan demo.ini --calibration fifo.h5

echo "output_safety: $fails failed"
[ $fails -eq 0 ]
