#!/usr/bin/env bash
# Command-line checks on 2 ranks: bad input stops every rank with one clear line and a non-zero exit
# (never a hang: each run has a time limit), and a good run writes an H5MD file that h5dump and h5py
# read. The h5dump check needs h5dump (or $MPCVES_H5DUMP; empty hides it), the h5py checks numpy and
# h5py in Debian's /usr/bin/python3 (or $MPCVES_PYTHON): without them those checks print
# "skipped: ..." and the rest still runs. Usage: cli.sh MPCVES MPIEXEC SOURCE_DIR
set -u
mpcves=$1 mpiexec=$2 src=$3
py=${MPCVES_PYTHON-/usr/bin/python3}
h5dump=${MPCVES_H5DUMP-$(command -v h5dump)}
have_h5py=0
[ -n "$py" ] && "$py" -c 'import numpy, h5py' > /dev/null 2>&1 && have_h5py=1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fails=0 passes=0

cat > good.ini <<'INI'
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
output = good.h5
INI

# expect_fail NAME RANKS 'PATTERN' ARGS...: non-zero exit, PATTERN in stderr exactly once.
expect_fail() {
    local name=$1 ranks=$2 pattern=$3
    shift 3
    timeout 60 "$mpiexec" -n "$ranks" "$mpcves" "$@" > out.txt 2> err.txt
    local rc=$?
    local count
    count=$(grep -c -- "$pattern" err.txt)
    if [ $rc -ne 0 ] && [ $rc -ne 124 ] && [ "$count" -eq 1 ]; then
        passes=$((passes + 1))
    else
        echo "FAIL $name: rc=$rc, '$pattern' found $count times in:"; cat err.txt
        fails=$((fails + 1))
    fi
}

printf '[box]\ncells_x = 24\n' > missing.ini
expect_fail missing-file 2 'cannot read scene file nope.ini' run nope.ini
expect_fail missing-key 2 "missing.ini: required key 'cells_y' is missing from \[box\]" run missing.ini
expect_fail unknown-key 2 "unknown key 'dtt' in \[solvent\]" run good.ini --set solvent.dtt=1
expect_fail replaced-key 2 "key 'strip_box' in \[vesicle\] was replaced by vesicle.strip_region" run good.ini --set vesicle.strip_box=true
expect_fail bad-number 2 "solvent.dt: \[solvent\] dt = '0.1.2' is not a number" run good.ini --set solvent.dt=0.1.2
expect_fail set-blanks 2 "unknown key 'dtt' in \[solvent\]" run good.ini --set "solvent.dtt = 1"   # blanks around key and value dropped
# one pair of quotes around a value is not part of it, in a file and in --set, and a '#' inside
# them starts no comment; a second --set of a key wins (a wrapper's default overridden)
sed 's/^output = good.h5/output = "quoted #1.h5" # a comment after the quotes/' good.ini > quoted.ini
if timeout 120 "$mpiexec" -n 2 "$mpcves" run quoted.ini --set run.steps=4000 --set run.steps=40 \
       --set "run.sample_every='20'" --quiet > quoted.txt 2>&1 && [ -f "quoted #1.h5" ] && grep -q "^summary over 2 samples" quoted.txt &&
   ! ls | grep -q "[\"']"; then passes=$((passes + 1))
else echo "FAIL quoted values:"; ls; cat quoted.txt; fails=$((fails + 1)); fi
expect_fail out-of-range 2 "density = -3 is out of range" run good.ini --set solvent.density=-3
expect_fail bad-enum 2 "collision = 'dpd' is not allowed" run good.ini --set solvent.collision=dpd
expect_fail bad-output 2 "output = /nonexistent/x.h5 cannot be created" run good.ini -o /nonexistent/x.h5
expect_fail narrow-slabs 4 "split over 4 ranks gives slabs of 6 columns" run good.ini --set solvent.dt=2
expect_fail no-command 2 "no command given" 
expect_fail bad-option 2 "unexpected argument '--bogus'" run good.ini --bogus

# A good run: exit 0, a summary line, and a readable H5MD file.
if timeout 120 "$mpiexec" -n 2 "$mpcves" run good.ini > run.txt 2>&1 && grep -q 'self-check: particles 2400 -> 2400 (ok)' run.txt; then
    passes=$((passes + 1))
else
    echo "FAIL good run:"; cat run.txt; fails=$((fails + 1))
fi
if [ -z "$h5dump" ] || [ ! -x "$h5dump" ]; then
    echo "skipped: h5dump of good.h5 (h5dump not installed)"
elif "$h5dump" -H good.h5 > dump.txt 2>&1 && grep -q 'GROUP "observables"' dump.txt; then
    passes=$((passes + 1))
else
    echo "FAIL h5dump good.h5"; head -20 dump.txt; fails=$((fails + 1))
fi
if [ $have_h5py -eq 0 ]; then
    echo "skipped: h5py read of good.h5 (numpy or h5py not available in ${py:-no python})"
elif "$py" - <<'PY'
import h5py, numpy as np
f = h5py.File("good.h5", "r")
assert list(f["h5md"].attrs["version"]) == [1, 1]
assert f["h5md/creator"].attrs["name"] == b"mpcves" or f["h5md/creator"].attrs["name"] == "mpcves"
for name in ["viscosity", "wall_stress", "temperature", "particles", "momentum", "velocity_profile"]:
    g = f["observables/" + name]
    assert g["step"].shape[0] == 10 and g["time"].shape[0] == 10, name
assert f["observables/velocity_profile/value"].shape == (10, 10)
assert f["observables/wall_stress/value"].shape == (10, 2)
assert np.all(f["observables/particles/value"][:] == 2400)
assert f["parameters/solvent"].attrs["dt"] == 0.5
assert "cells_x = 24" in f["parameters/scene"][()].decode()
PY
then passes=$((passes + 1)); else echo "FAIL h5py read of good.h5"; fails=$((fails + 1)); fi

# Flow fields: the right shape, density n on average, and a linear mean Couette profile in y.
if timeout 120 "$mpiexec" -n 2 "$mpcves" run good.ini --set run.steps=2000 --set run.fields_every=500 -o fields.h5 > f.txt 2>&1 &&
   [ -f fields.xdmf ] && grep -q 'fields.fields.h5:/xdmf/frame_000003/velocity_x' fields.xdmf; then
    passes=$((passes + 1))
else
    echo "FAIL fields run or XDMF sidecar"; cat f.txt | tail -5; fails=$((fails + 1))
fi
if [ $have_h5py -eq 0 ]; then
    echo "skipped: h5py read of the fields file (numpy or h5py not available in ${py:-no python})"
elif [ -f fields.fields.h5 ] && "$py" - <<'PY'
import h5py, numpy as np
f = h5py.File("fields.fields.h5", "r")
for name in ["density", "velocity_x", "velocity_y"]:
    assert f["fields/" + name].shape == (4, 24, 10), (name, f["fields/" + name].shape)
assert list(f["fields/step"][:]) == [500, 1000, 1500, 2000]
d = f["fields/density"][:]
assert abs(d.mean() - 10) < 1e-5, d.mean()
u = f["fields/velocity_x"][:].mean(axis=(0, 1))
y = np.arange(10) + 0.5
slope, icpt = np.polyfit(y[2:-2], u[2:-2], 1)
resid = u[2:-2] - (slope * y[2:-2] + icpt)
assert abs(slope / (2 * 0.2 / 10) - 1) < 0.1, slope
assert np.abs(resid).max() < 0.02, resid
import xml.dom.minidom
doc = xml.dom.minidom.parse("fields.xdmf")   # well-formed, one time step per slice
assert len(doc.getElementsByTagName("Time")) == 4
PY
then passes=$((passes + 1)); else echo "FAIL fields file"; fails=$((fails + 1)); fi

# every command answers --help with its own usage and exit 0; a bad argument still fails
for cmd in run plan bench reference sweep ensemble keys observables; do
    if out=$("$mpcves" "$cmd" --help 2>&1) && grep -q "^usage: .*mpcves $cmd" <<<"$out" &&
       grep -q "more: docs/" <<<"$out"; then passes=$((passes + 1))
    else echo "FAIL $cmd --help: $out"; fails=$((fails + 1)); fi
done
if ! "$mpcves" ensemble --bogus > /dev/null 2>&1; then passes=$((passes + 1))
else echo "FAIL ensemble --bogus exited 0"; fails=$((fails + 1)); fi
# plan without a calibration predicts with the built-in costs
env -u MPCVES_CALIBRATION "$mpcves" plan "$src/input/paper_S0.80_k6.58.ini" > plan.txt 2>&1
if grep -q "cost model built in" plan.txt && grep -q "predicted: .* ms per step" plan.txt &&
   [ "$(tail -c 1 plan.txt | od -An -tx1 | tr -d ' ')" = 0a ]; then passes=$((passes + 1))
else echo "FAIL plan without a calibration:"; cat plan.txt; fails=$((fails + 1)); fi

# vesicle.strip_region = box: the summary counts the steps on which the box did not fit (the
# demo's 16-cell channel, ramps of 2: every step) and on which it did (the paper's 44 cells, the vesicle at the
# centre: none); the banner says the box does not fit at the start, warns where it fits that no
# reference file gives the walls' slip, or names the key that does; the contour says it follows the
# beads; the default (strip_region = strip) runs wall to wall, and says so
B="--set vesicle.strip_region=box"
timeout 120 "$mpcves" run "$src/input/vesicle_demo.ini" --set run.steps=200 $B -o none > box_demo.txt 2>&1
timeout 120 "$mpcves" run "$src/input/paper_S0.80_k6.58.ini" --set run.steps=200 --set run.sample_every=100 \
    --set vesicle.accept_limits=true --set vesicle.bulk_slope=0.99 $B -o none > box_paper.txt 2>&1
timeout 120 "$mpcves" run "$src/input/vesicle_demo.ini" --set run.steps=200 -o none > strip_demo.txt 2>&1
timeout 120 "$mpcves" run "$src/input/paper_S0.80_k6.58.ini" --set run.steps=200 --set run.sample_every=100 \
    --set vesicle.accept_limits=true $B -o none > box_noslope.txt 2>&1
timeout 120 "$mpcves" run "$src/input/paper_S0.80_k6.58.ini" --set run.steps=200 --set run.sample_every=100 \
    --set vesicle.accept_limits=true --set vesicle.bulk_slope=0.99 --set vesicle.strip_region=contour \
    -o none > contour_paper.txt 2>&1
# a box as wide as the period: the contour runs as the box, and says so
timeout 120 "$mpcves" run "$src/input/vesicle_demo.ini" --set run.steps=200 --set box.cells_x=13 \
    --set box.cells_y=24 --set vesicle.accept_limits=true --set vesicle.strip_region=contour \
    -o none > contour_narrow.txt 2>&1
# a margin inside the layer the membrane scatters: refused with one line
timeout 60 "$mpcves" run "$src/input/vesicle_demo.ini" --set vesicle.strip_margin=0.3 -o none > margin_small.txt 2>&1
if grep -q "strip box: wall to wall on 200 of the 200 steps of this leg" box_demo.txt &&
   grep -q "^  eta_I (strip): a box around the beads where it fits; it does not at the start" box_demo.txt &&
   grep -q "strip box: wall to wall on 0 of the 200 steps of this leg" box_paper.txt &&
   grep -q "^  eta_I (strip): a box around the beads where it fits, bulk slope 0.99 from the key" box_paper.txt &&
   grep -q "^  eta_I (strip): wall to wall (vesicle.strip_region = strip)" strip_demo.txt &&
   grep -q "^  eta_I (strip): a region that follows the beads' contour where it fits, bulk slope 0.99" contour_paper.txt &&
   grep -q "strip contour: wall to wall on 0 of the 200 steps of this leg.*; the box on 0 " contour_paper.txt &&
   grep -q "strip contour: wall to wall on 0 of the 200 steps of this leg.*; the box on 200 " contour_narrow.txt &&
   [ "$(grep -c . margin_small.txt)" = 1 ] &&
   grep -q "^mpcves: error: .*\[vesicle\] strip_margin = 0.3 cells lies inside the layer of particles the membrane scatters (0.483 cells .*use strip_margin >= 0.49" margin_small.txt &&
   grep -q "^  eta_I (strip): a box around the beads where it fits, bulk slope 1: no reference file gives it" box_noslope.txt &&
   ! grep -q "strip box:" strip_demo.txt; then
    passes=$((passes + 1))
else echo "FAIL strip box count:"; grep -h "strip box\|strip contour\|eta_I (strip):\|error" box_demo.txt box_paper.txt strip_demo.txt contour_paper.txt contour_narrow.txt margin_small.txt; fails=$((fails + 1)); fi

echo "cli: $passes passed, $fails failed"
[ $fails -eq 0 ]
