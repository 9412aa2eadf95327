#!/usr/bin/env bash
# Bad input to the analysis tools in tools/ (Python, Debian's /usr/bin/python3 with numpy, h5py and
# matplotlib), each answered with one line and a non-zero exit, never a traceback or a silently
# wrong number: a sweep of runs too short for an error bar (its figures drawn without the bars),
# runs that are not replicas given to replicas.py, a run not yet past its discard point (a positive
# kept span, and a line saying the run is incomplete), numeric options out of range, and a
# directory or a FIFO given for an output file.  Tiny runs on 1 rank (400 steps, about a second
# each); about 40 s in all.  Without numpy, h5py or matplotlib in that interpreter it skips (exit 77,
# ctest's SKIP_RETURN_CODE).  MPCVES_PYTHON=INTERPRETER runs the tools with another one.
# Usage: tools_input.sh MPCVES MPIEXEC
set -u
if [ $# -ne 2 ]; then
    echo "usage: $0 MPCVES MPIEXEC" >&2
    exit 2
fi
mpcves=$1 mpiexec=$2
. "$(dirname "$0")/python_tools.sh"
. "$here/lib.sh"
export HDF5_USE_FILE_LOCKING=FALSE MPLCONFIGDIR=$work/mpl
show() { sed 's/^/    /' "$@" | head -20; }

# run NAME ARGS...: a tiny vesicle-demo run that must exit 0 and leave NAME.h5
run() {
    local name=$1
    shift
    if timeout 120 "$mpiexec" -n 1 "$mpcves" run "$@" -o "$work/$name.h5" --quiet > "$name.log" 2>&1 \
        && [ -s "$name.h5" ]; then
        :
    else
        bad "simulation $name (rc $?)"; show "$name.log"
    fi
}
short=(--set run.steps=400 --set run.sample_every=20)
run ves "$input/vesicle_demo.ini" "${short[@]}"
run ves2 "$input/vesicle_demo.ini" "${short[@]}" --set run.seed=2
run lam2 "$input/vesicle_demo.ini" "${short[@]}" --set run.seed=3 --set vesicle.viscosity_contrast=2
run sol "$input/demo.ini" --set run.steps=400
cp ves.h5 copy.h5  # another file of the same run: the same seed

# tool LOG TOOL ARGS...: the tool's stdout and stderr to LOG; its exit status (124 after $limit s)
limit=60
tool() {
    local log=$1 script=$2
    shift 2
    timeout $limit "${launch[@]}" "$tools/$script" "$@" > "$log" 2>&1
}
# refused LABEL PATTERN TOOL ARGS...: exit non-zero within the time limit (a FIFO is not waited
# on), one line of output that matches PATTERN, no traceback, no HDF5 error dump
refused() {
    local label=$1 pattern=$2
    shift 2
    limit=20 tool refused.txt "$@"
    local rc=$?
    if [ $rc -ne 0 ] && [ $rc -ne 124 ] && [ "$(wc -l < refused.txt)" = 1 ] &&
       grep -Eq -- "$pattern" refused.txt && ! grep -q 'Traceback\|errno =' refused.txt; then
        ok "$label: $(cat refused.txt)"
    else
        bad "$label (rc $rc)"; show refused.txt
    fi
}

# --- 1. a sweep of runs too short for an error bar: the figures, without the bars; the table
# says "(no error bar)", never "+- nan" ---
sed -e 's/^steps = .*/steps = 20/' -e 's/^sample_every = .*/sample_every = 10/' \
    "$input/vesicle_demo.ini" > ok.ini
printf '[sweep]\nbase = ok.ini\nreference = false\n[vary]\nvesicle.viscosity_contrast = 1, 2\n' \
    > g.sweep
"$mpcves" sweep g.sweep -o g > g.txt 2>&1 &&
    MPIRUN="$mpiexec" timeout 120 g/run_all.sh > g-run.txt 2>&1
tool sweep-dir.txt sweep.py g
rc=$?
figs_ok=1
for f in fig02_eta_I fig04_theta fig06_asphericity fig07_eigenvalues fig08_sigma_eigenvalues \
    fig10_sigma_cm; do
    [ -s "g/$f.png" ] || figs_ok=0
done
if [ $rc -eq 0 ] && [ $figs_ok = 1 ] && ! grep -q Traceback sweep-dir.txt &&
   grep -q ' (no error bar)' sweep-dir.txt && ! grep -q '+- nan' sweep-dir.txt; then
    ok "sweep.py DIR on runs without error bars: the 6 figures, the table says so"
else
    bad "sweep.py DIR on runs without error bars (rc $rc)"; show g-run.txt sweep-dir.txt
fi
tool sweep-files.txt sweep.py g/p0000/out.h5 g/p0001/out.h5 -o files
rc=$?
if [ $rc -eq 0 ] && [ -s files/sweep.png ] && ! grep -q Traceback sweep-files.txt; then
    ok "sweep.py FILES on runs without error bars: sweep.png"
else
    bad "sweep.py FILES on runs without error bars (rc $rc)"; show sweep-files.txt
fi

# --- 2. replicas.py: only replicas, each once, each its own seed ---
refused "replicas.py, a vesicle run and a solvent run" "ves.h5 and sol.h5 are not replicas: ves.h5 has a vesicle" \
    replicas.py ves.h5 sol.h5
refused "replicas.py, two lambdas" \
    "ves.h5 and lam2.h5 are not replicas: vesicle.viscosity_contrast is 1 in ves.h5, 2 in lam2.h5" \
    replicas.py ves.h5 lam2.h5
refused "replicas.py, a file twice" "ves.h5 and ./ves.h5 are the same file" \
    replicas.py ves.h5 ves2.h5 ./ves.h5
refused "replicas.py, one seed twice" "ves.h5 and copy.h5 have the same run.seed 1" \
    replicas.py ves.h5 copy.h5
tool replicas.txt replicas.py ves.h5 ves2.h5
rc=$?
if [ $rc -eq 0 ] && grep -q '^2 replicas: ves.h5, ves2.h5' replicas.txt &&
   grep -Eq '^<Theta> +[-0-9.e+]+ +[0-9.e+-]+ ' replicas.txt &&
   ! grep -Eq '^<Theta> +[-0-9.e+]+ +0 ' replicas.txt; then
    ok "replicas.py on two seeds: a table with a scatter"
else
    bad "replicas.py on two seeds (rc $rc)"; show replicas.txt
fi

# --- 3. a run not yet past its discard point: the output of a run of 40000 steps read at step
# 400 (what a run still running, or stopped early, leaves; here the goal edited into a finished
# short run's parameters) ---
cp ves.h5 early.h5
"$py" -c 'import h5py, sys; f = h5py.File(sys.argv[1], "r+"); f["parameters/run"].attrs["steps"] = 40000' \
    early.h5
tool early.txt timeseries.py early.h5 -o early
rc=$?
span=$(sed -n 's/^kept span: \([^ ]*\) tau_c$/\1/p' early.txt)
if [ $rc -eq 0 ] && [ -n "$span" ] && awk -v s="$span" 'BEGIN { exit !(s > 0.1 && s < 0.2) }' &&
   [ "$(grep -c '^note: early.h5: an incomplete run: its last sample is at step 400 of run.steps = 40000' early.txt)" = 1 ] &&
   grep -q '^samples: 20, 18 kept (from step 60: none is past the discard point' early.txt; then
    ok "timeseries.py on a run not past its discard point: kept span $span tau_c, incomplete"
else
    bad "timeseries.py on a run not past its discard point (rc $rc, span '$span')"; show early.txt
fi
tool finished.txt timeseries.py ves.h5 -o finished
if ! grep -q 'incomplete' finished.txt && grep -q '^samples: 20, 18 kept (step > 40 = ' finished.txt; then
    ok "timeseries.py on a finished run: not called incomplete"
else
    bad "timeseries.py on a finished run"; show finished.txt
fi
tool early-sweep.txt sweep.py early.h5 -o early
span=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "span_tau_c") c = i } NR == 2 { print $c }' \
    early/sweep.csv 2> /dev/null)
if [ -n "$span" ] && awk -v s="$span" 'BEGIN { exit !(s > 0.1 && s < 0.2) }'; then
    ok "sweep.py on a run not past its discard point: span_tau_c $span"
else
    bad "sweep.py on a run not past its discard point: span_tau_c '$span'"; show early-sweep.txt
fi

# --- 4. numeric options out of range: argparse's one line, naming the option ---
while IFS='|' read -r option args; do
    # shellcheck disable=SC2086
    refused "${args%% *} $option" "error: argument $option" $args
done <<'EOF'
--bins|shape.py ves.h5 -o opt --bins 0
--bins|shape.py ves.h5 -o opt --bins 2.5
--instantaneous|shape.py ves.h5 -o opt --instantaneous -1
--discard|timeseries.py ves.h5 -o opt --discard nan
--discard|timeseries.py ves.h5 -o opt --discard 2
--discard|timeseries.py ves.h5 -o opt --discard -1
--discard|blocking.py ves.h5 -o opt --discard inf
--discard|profile.py sol.h5 -o opt --discard 1
--discard|fields.py ves.h5 -o opt --discard 1e9
--discard|sweep.py ves.h5 -o opt --discard nan
--discard|replicas.py ves.h5 ves2.h5 --discard -0.5
--discard|accuracy.py ves.h5 -o opt/a.png --discard 1
--target|accuracy.py ves.h5 -o opt/a.png --target -1
--core-seconds-per-step|accuracy.py ves.h5 -o opt/a.png --core-seconds-per-step nan
-o/--output|accuracy.py ves.h5 -o opt/a.nothing
--smooth|paper_figures.py g -o opt --smooth 0
--lambdas|paper_figures.py g -o opt --lambdas 1,x
EOF
tool zero.txt shape.py ves.h5 -o zero --instantaneous 0 --discard 0 --bins 36
if [ $? -eq 0 ] && [ -s zero/shape.png ] && grep -q '36 angle bins' zero.txt; then
    ok "shape.py --instantaneous 0 --discard 0 --bins 36 accepted"
else
    bad "shape.py --instantaneous 0 --discard 0 --bins 36"; show zero.txt
fi
refused "timeseries.py -o a file" "ves.h5: cannot make the output directory .*give -o a directory" \
    timeseries.py sol.h5 -o ves.h5

# --- 5. a directory or a FIFO instead of an output file ---
mkdir adir
mkfifo fifo
for t in timeseries blocking shape profile fields accuracy; do
    o=(-o out)
    [ $t = accuracy ] && o=(-o out/a.png)
    if [ $t = accuracy ]; then  # a directory is a sweep point's, holding out.h5
        refused "$t.py DIR" "^adir/out.h5: No such file or directory; give an mpcves output file" \
            $t.py adir "${o[@]}"
    else
        refused "$t.py DIR" "^adir: a directory, not a file; give an mpcves output file" \
            $t.py adir "${o[@]}"
    fi
    refused "$t.py FIFO" "^fifo: a FIFO, not a regular file; give an mpcves output file" \
        $t.py fifo "${o[@]}"
done
refused "replicas.py FIFO" "^fifo: a FIFO, not a regular file" replicas.py ves.h5 fifo
cp ves.h5 vf.h5
mkfifo vf.fields.h5
refused "fields.py with a FIFO for the fields file" "^vf.fields.h5: a FIFO, not a regular file; give a fields file" \
    fields.py vf.h5 -o out
tool sweep-fifo.txt sweep.py fifo ves.h5 -o out
rc=$?
if [ $rc -eq 0 ] && grep -q '^warning: fifo left out: fifo: a FIFO, not a regular file' sweep-fifo.txt &&
   ! grep -q 'Traceback\|errno =' sweep-fifo.txt; then
    ok "sweep.py leaves a FIFO out with one line"
else
    bad "sweep.py with a FIFO (rc $rc)"; show sweep-fifo.txt
fi
refused "accuracy.py --log FIFO" "^fifo: a FIFO, not a regular file; give the run's stdout" \
    accuracy.py ves.h5 --log fifo -o out/a.png
printf 'not an HDF5 file\n' > text.h5
refused "timeseries.py on a text file" "^text.h5: cannot open as HDF5 \(.*\); give an mpcves output file" \
    timeseries.py text.h5 -o out

echo "tools_input: $fails failed"
[ "$fails" -eq 0 ]
