#!/usr/bin/env bash
# Checks of the analysis tools in tools/ (Python, Debian's /usr/bin/python3 with numpy, h5py and
# matplotlib): a tiny vesicle run and a tiny solvent run on 1 rank, each a few seconds (both also
# writing flow fields, NAME.fields.h5), then every tool on them; each must exit 0 and write its
# non-empty PNGs.  Without numpy, h5py or matplotlib in that interpreter it skips (exit 77, ctest's
# SKIP_RETURN_CODE).  MPCVES_PYTHON=INTERPRETER runs the tools with another one (given as their
# interpreter instead of their first line).  Usage: tools.sh MPCVES MPIEXEC
set -u
if [ $# -ne 2 ]; then
    echo "usage: $0 MPCVES MPIEXEC" >&2
    exit 2
fi
mpcves=$1 mpiexec=$2
. "$(dirname "$0")/python_tools.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export HDF5_USE_FILE_LOCKING=FALSE
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export MPLCONFIGDIR=$work/mplconfig
cd "$work" || exit 1
passes=0 fails=0

pass() { passes=$((passes + 1)); }
fail() { echo "FAIL $1"; [ -n "${2:-}" ] && [ -f "$2" ] && sed 's/^/    /' "$2"; fails=$((fails + 1)); }

# The interpreter the tools name in their first line (checked above, counted here).
if "$py" -c 'import numpy, h5py, matplotlib' > py.txt 2>&1; then
    pass
else
    fail "python: $py lacks numpy, h5py or matplotlib" py.txt
fi

# run NAME ARGS...: a simulation that must exit 0 and leave NAME.h5.
run() {
    local name=$1
    shift
    if timeout 120 "$mpiexec" -n 1 "$mpcves" run "$@" -o "$work/$name.h5" --quiet > "$name.run.txt" 2>&1 \
        && [ -s "$work/$name.h5" ]; then
        pass
    else
        fail "simulation $name (rc $?)" "$name.run.txt"
    fi
}
run ves "$input/vesicle_demo.ini" --set run.steps=3000 --set run.sample_every=100 \
    --set run.fields_every=1000
run sol "$input/demo.ini" --set run.steps=2000 --set run.fields_every=500
# a replica of ves (another seed; without fields, which replicas may differ in)
run ves2 "$input/vesicle_demo.ini" --set run.steps=3000 --set run.sample_every=100 --set run.seed=2
for name in ves sol; do
    if [ -s "$work/$name.fields.h5" ]; then
        pass
    else
        fail "simulation $name wrote no $name.fields.h5" "$name.run.txt"
    fi
done

# tool LABEL OUTDIR "PNG ..." TOOL ARGS...: exit 0, no traceback, every listed file non-empty.
tool() {
    local label=$1 outdir=$2 files=$3 script=$4
    shift 4
    local log="$work/$label.txt"
    mkdir -p "$outdir"
    timeout 300 "${launch[@]}" "$tools/$script" "$@" -o "$outdir" > "$log" 2>&1
    local rc=$? missing="" f
    for f in $files; do
        [ -s "$outdir/$f" ] || missing="$missing $f"
    done
    if [ $rc -eq 0 ] && [ -z "$missing" ] && ! grep -q Traceback "$log"; then
        pass
    else
        fail "$label: rc $rc${missing:+, missing or empty:$missing}" "$log"
    fi
}
tool timeseries-ves "$work/ves" timeseries.png timeseries.py ves.h5
tool timeseries-sol "$work/sol" timeseries.png timeseries.py sol.h5
tool blocking-ves "$work/ves" blocking.png blocking.py ves.h5
tool blocking-sol "$work/sol" blocking.png blocking.py sol.h5 --observable viscosity \
    --observable 'wall_stress[1]'
tool shape-ves "$work/ves" "shape.png spectrum.png" shape.py ves.h5
tool profile-ves "$work/ves" profile.png profile.py ves.h5
tool profile-sol "$work/sol" profile.png profile.py sol.h5
tool sweep "$work/sweep" "sweep.png sweep.csv" sweep.py ves.h5 sol.h5
tool fields-ves "$work/ves" "fields.png fields_profile.png" fields.py ves.h5
tool fields-sol "$work/sol" "fields.png fields_profile.png" fields.py sol.h5
tool fields-direct "$work/direct" "fields.png fields_profile.png" fields.py sol.fields.h5 \
    --discard 0.5

# The printed means are finite (no NaN from a missing or empty series).
for label in timeseries-ves timeseries-sol profile-ves profile-sol sweep fields-ves fields-sol; do
    if [ -f "$label.txt" ] && grep -Eiq '(^|[^a-z])nan([^a-z]|$)' "$label.txt"; then
        fail "$label printed NaN" "$label.txt"
    else
        pass
    fi
done

# The sweep table has one row per run and the CSV a header plus two rows.
if [ -f sweep.txt ] && grep -q '^ves.h5 ' sweep.txt && grep -q '^sol.h5 ' sweep.txt \
    && [ "$(wc -l < "$work/sweep/sweep.csv" 2> /dev/null)" = 3 ]; then
    pass
else
    fail "sweep table or CSV rows" sweep.txt
fi

# fields.py printed its numbers: the vesicle run's inner fluid, the solvent run's mean density
# (particles are conserved: exactly n = 10) and its bulk slope within 20% of 2 v_wall/L_y.
if [ -f fields-ves.txt ] && grep -q '^inner fluid: <N_in> = ' fields-ves.txt \
    && grep -q '^max |u_y| of the mean field = ' fields-ves.txt; then
    pass
else
    fail "fields.py on the vesicle run: no inner-fluid or u_y line" fields-ves.txt
fi
if [ -f fields-sol.txt ] && grep -q '^mean density 10 particles/cell' fields-sol.txt \
    && awk '/^slope ratio / { r = $(NF - 4) } END { exit !(r > 0.8 && r < 1.2) }' fields-sol.txt
then
    pass
else
    fail "fields.py on the solvent run: mean density or slope ratio" fields-sol.txt
fi

# fields.py on a run without a fields file: a one-line error and a non-zero exit, no traceback.
cp sol.h5 nofields.h5
if "${launch[@]}" "$tools/fields.py" nofields.h5 -o "$work/nofields" > fields-none.txt 2>&1; then
    fail "fields.py accepted a run without a fields file" fields-none.txt
elif grep -q Traceback fields-none.txt || ! grep -q 'no fields file' fields-none.txt; then
    fail "fields.py without a fields file: no clear message" fields-none.txt
else
    pass
fi

# shape.py on a run without a vesicle: a one-line error and a non-zero exit, no traceback.
if "${launch[@]}" "$tools/shape.py" sol.h5 -o "$work/sol" > shape-sol.txt 2>&1; then
    fail "shape.py accepted a file without a vesicle" shape-sol.txt
elif grep -q Traceback shape-sol.txt || ! grep -q 'has no vesicle' shape-sol.txt; then
    fail "shape.py on a file without a vesicle: no clear message" shape-sol.txt
else
    pass
fi

# accuracy.py: the figure at the path given and a row per T for the three estimators, timed from the
# run's own stdout; without a log it stops with one line naming what to give; no vesicle, one line.
if "${launch[@]}" "$tools/accuracy.py" ves.h5 --log ves.run.txt --target 0.1 \
    -o "$work/acc/accuracy.png" > accuracy.txt 2>&1 && [ -s "$work/acc/accuracy.png" ] \
    && grep -q '^  strip  ' accuracy.txt && grep -q '^  stresslet (membrane part)  ' accuracy.txt \
    && grep -q '^  wall stress  ' accuracy.txt \
    && grep -q 'core-s per step from ves.run.txt (1 leg' accuracy.txt && ! grep -q Traceback accuracy.txt
then
    pass
else
    fail "accuracy.py on the vesicle run" accuracy.txt
fi
# A log of two legs (a restarted run, as a sweep point's run.log) counts both, at the same rate.
cat ves.run.txt ves.run.txt > two-legs.txt
rate() { sed -n 's/.* \([0-9.e+-]*\) core-s per step from .*/\1/p' "$1" | head -n 1; }
if "${launch[@]}" "$tools/accuracy.py" ves.h5 --log two-legs.txt -o "$work/acc/two.png" \
    > accuracy-two.txt 2>&1 && grep -q 'from two-legs.txt (2 legs' accuracy-two.txt \
    && [ -n "$(rate accuracy.txt)" ] && [ "$(rate accuracy.txt)" = "$(rate accuracy-two.txt)" ]; then
    pass
else
    fail "accuracy.py on a two-leg log: not 2 legs at the one-leg rate" accuracy-two.txt
fi
if "${launch[@]}" "$tools/accuracy.py" ves.h5 -o "$work/acc/none.png" > accuracy-nolog.txt 2>&1; then
    fail "accuracy.py ran without a log" accuracy-nolog.txt
elif grep -q Traceback accuracy-nolog.txt || ! grep -q 'no timing' accuracy-nolog.txt; then
    fail "accuracy.py without a log: no clear message" accuracy-nolog.txt
else
    pass
fi
# Of several inputs, an unusable one is skipped with its line and the others drawn.
if "${launch[@]}" "$tools/accuracy.py" sol.h5 ves.h5 --log sol.run.txt --log ves.run.txt \
    -o "$work/acc/skip.png" > accuracy-skip.txt 2>&1 && [ -s "$work/acc/skip.png" ] \
    && grep -q '^skipped: .*sol.h5 has no vesicle' accuracy-skip.txt \
    && grep -q '^ves.h5: lambda = 1' accuracy-skip.txt; then
    pass
else
    fail "accuracy.py with one unusable input of two" accuracy-skip.txt
fi
if "${launch[@]}" "$tools/accuracy.py" sol.h5 --log sol.run.txt -o "$work/acc/sol.png" \
    > accuracy-sol.txt 2>&1; then
    fail "accuracy.py accepted a file without a vesicle" accuracy-sol.txt
elif grep -q Traceback accuracy-sol.txt || ! grep -q 'has no vesicle' accuracy-sol.txt; then
    fail "accuracy.py on a file without a vesicle: no clear message" accuracy-sol.txt
else
    pass
fi

# replicas.py on two seeds of one run: its table has every estimator, with a scatter (a file given
# twice, or runs that are not replicas, are refused: tools_input.sh).
if timeout 120 "${launch[@]}" "$tools/replicas.py" "$work/ves.h5" "$work/ves2.h5" > replicas.txt 2>&1 &&
   grep -q "^eta_I strip " replicas.txt && grep -q "^eta_I stresslet " replicas.txt &&
   grep -Eq "^<Theta> +[0-9.e+-]+ +[0-9.e+-]+ " replicas.txt &&
   ! grep -Eq "^<Theta> +[0-9.e+-]+ +0 " replicas.txt; then
    pass
else
    fail "replicas.py on two seeds of one run" replicas.txt
fi

# Every tool answers --help.
for t in timeseries blocking shape profile sweep fields accuracy replicas paper_figures; do
    if "${launch[@]}" "$tools/$t.py" --help > help.txt 2>&1 && grep -q usage help.txt; then
        pass
    else
        fail "$t.py --help" help.txt
    fi
done

# tools/study (the accuracy-cost study: minutes of runs, not run here) answers --help.
if "${launch[@]}" "$tools/study" --help > help.txt 2>&1 && grep -q usage help.txt; then
    pass
else
    fail "study --help" help.txt
fi

echo "tools: $passes passed, $fails failed"
[ "$fails" -eq 0 ]
