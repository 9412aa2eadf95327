#!/usr/bin/env bash
# `mpcves reference` and vesicle.eta_out = REF.h5, on 2 ranks (about a minute on 2 idle cores).
# 1. eta does not depend on the wall velocity: the reference of a 32 x 8 channel (n = 10, dt = 0.1)
#    at the fastest wall the limits allow (Ma 0.25) to 2.5 % and at half that speed to 5 % (the
#    same run time: the error at a fixed time goes as 1/v_wall) agree within 2.5 combined standard
#    errors. The narrow channel keeps it cheap: the steps for a given error grow as L_y^2.
# 2. A short reference of the vesicle demo (capped: exit 3, the file written with the error reached)
#    feeds the demo: the banner shows the file's eta_out; a reference whose dt or channel differs,
#    a file that is no reference and an eta_out_error beside a file are refused with one line that
#    names the key; with solvent.mach the effective dt is compared.
# 3. The reference's bulk slope (the walls' slip) is printed and kept in the file, and the demo
#    reading the file takes it as vesicle.bulk_slope unless the key is given.
# Usage: test_reference.sh MPCVES MPIEXEC SOURCE_DIR
set -u
mpcves=$1 mpiexec=$2 src=$3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fails=0 passes=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }
pass() { passes=$((passes + 1)); }
run() { timeout 300 "$mpiexec" -n 2 "$mpcves" "$@"; }

cat > channel.ini <<'INI'
[box]
cells_x = 32
cells_y = 8
[solvent]
density = 10
dt = 0.1
[run]
steps = 1000
INI

# "reference: eta_out = X +- Y (...) at v_wall = V ..." -> "X Y V"
result() { sed -n 's/^reference: eta_out = \([^ ]*\) +- \([^ ]*\) .* at v_wall = \([^ ]*\) .*/\1 \2 \3/p' "$1"; }

run reference channel.ini -o fast.h5 --target-error 0.025 > fast.txt 2>&1
rc_fast=$?
vmax=$(result fast.txt | awk '{print $3}')
half=$(awk -v v="$vmax" 'BEGIN { printf "%.10g", v / 2 }')
run reference channel.ini -o slow.h5 --target-error 0.05 --wall-velocity "$half" > slow.txt 2>&1
rc_slow=$?
cat fast.txt slow.txt
if [ $rc_fast -ne 0 ] || [ $rc_slow -ne 0 ] || [ ! -s fast.h5 ] || [ ! -s slow.h5 ]; then
    fail "reference runs: rc $rc_fast and $rc_slow (0: target reached), files fast.h5 slow.h5"
else
    read -r e1 s1 v1 <<< "$(result fast.txt)"
    read -r e2 s2 v2 <<< "$(result slow.txt)"
    verdict=$(awk -v a="$e1" -v sa="$s1" -v b="$e2" -v sb="$s2" -v va="$v1" -v vb="$v2" 'BEGIN {
        d = a - b; s = sqrt(sa * sa + sb * sb)
        printf "eta %.5g +- %.2g at v_wall %s, %.5g +- %.2g at %s: %+.2f combined sigma\n", a, sa, va, b, sb, vb, d / s
        # the Mach limit is the fastest wall here; the errors are the targets
        ok = (d < 0 ? -d : d) <= 2.5 * s && va > 1.9 * vb && va < 2.1 * vb && va > 0.35 && va < 0.36 &&
             sa / a <= 0.025 && sb / b <= 0.05
        exit ok ? 0 : 1 }')
    rc=$?
    echo "wall-velocity independence: $verdict"
    [ $rc -eq 0 ] && pass || fail "wall-velocity independence: $verdict"
fi

demo=$src/input/vesicle_demo.ini
run reference "$demo" -o demo.h5 --max-steps 2000 > demo.txt 2>&1
rc=$?
if [ $rc -eq 3 ] && grep -q "stopped at the cap of 2000 steps (--max-steps)" demo.txt && [ -s demo.h5 ]; then
    pass
else
    fail "capped reference: rc $rc (want 3), demo.h5 written, the cap line in:"; cat demo.txt
fi
eta_ref=$(result demo.txt | awk '{print $1}')

# accept_limits: a 2000-step reference is 15 % uncertain, and a low draw puts the demo's Re over
# the paper's limit; what is checked here is that the run takes the file's eta_out
run run "$demo" --set vesicle.eta_out=demo.h5 --set vesicle.accept_limits=true --set run.steps=400 \
    -o v.h5 > v.txt 2>&1
rc=$?
eta_run=$(sed -n 's/^  eta_out = \([^ ]*\) (reference demo.h5, +- .*/\1/p' v.txt)
if [ $rc -eq 0 ] && [ -n "$eta_run" ] &&
   awk -v a="$eta_ref" -v b="$eta_run" 'BEGIN { exit (a - b) / a < 1e-4 && (b - a) / a < 1e-4 ? 0 : 1 }'; then
    pass
else
    fail "demo with eta_out = demo.h5: rc $rc, eta_out $eta_run in the banner, reference $eta_ref:"; cat v.txt
fi

# the walls' slip: the reference measures the bulk slope (printed, and an attribute of the file),
# and a run that reads the file takes it as vesicle.bulk_slope unless the key is given
attr() { h5dump -a "$2" "$1" 2>/dev/null | sed -n 's/^ *(0): \(.*\)$/\1/p'; }
slope_file=$(attr demo.h5 /bulk_slope) slope_run=$(attr v.h5 /parameters/vesicle/bulk_slope)
if grep -q "^reference: bulk slope / nominal shear rate = " demo.txt && [ -n "$slope_file" ] &&
   [ "$slope_file" = "$slope_run" ] && awk -v s="$slope_file" 'BEGIN { exit s > 0.9 && s < 1.1 ? 0 : 1 }'; then
    pass
else
    fail "bulk slope: file $slope_file, the run's vesicle.bulk_slope $slope_run (want the same, in 0.9-1.1)"
fi
run run "$demo" --set vesicle.eta_out=demo.h5 --set vesicle.accept_limits=true --set run.steps=200 \
    --set vesicle.bulk_slope=0.99 -o v2.h5 > v2.txt 2>&1
if [ "$(attr v2.h5 /parameters/vesicle/bulk_slope)" = 0.99 ]; then pass; else
    fail "vesicle.bulk_slope = 0.99 beside a reference file: the run has $(attr v2.h5 /parameters/vesicle/bulk_slope)"; cat v2.txt
fi

# expect_fail NAME 'PATTERN' ARGS...: non-zero exit, PATTERN in the output exactly once
expect_fail() {
    local name=$1 pattern=$2
    shift 2
    run "$@" > out.txt 2>&1
    local rc=$? count
    count=$(grep -c -- "$pattern" out.txt)
    if [ $rc -ne 0 ] && [ $rc -ne 124 ] && [ "$count" -eq 1 ]; then
        pass
    else
        fail "$name: rc=$rc, '$pattern' found $count times in:"; cat out.txt
    fi
}
expect_fail other-dt "eta_out = demo.h5 was measured with solvent.dt = 0.015, the scene runs dt = 0.014" \
    run "$demo" --set vesicle.eta_out=demo.h5 --set solvent.dt=0.014 --set run.steps=400 -o x.h5
expect_fail other-channel "eta_out = fast.h5 was measured with box.cells_y = 8, the scene has 16" \
    run "$demo" --set vesicle.eta_out=fast.h5 --set run.steps=400 -o x.h5
expect_fail other-density "was measured with solvent.density = 10, the scene has 12" \
    run "$demo" --set vesicle.eta_out=demo.h5 --set solvent.density=12 --set run.steps=400 -o x.h5
expect_fail error-beside-file "takes its error bar from that file; remove \[vesicle\] eta_out_error" \
    run "$demo" --set vesicle.eta_out=demo.h5 --set vesicle.eta_out_error=0.1 --set run.steps=400 -o x.h5
expect_fail not-a-reference "eta_out = channel.ini: it is neither auto, a number nor a readable HDF5 file" \
    run "$demo" --set vesicle.eta_out=channel.ini --set run.steps=400 -o x.h5
expect_fail no-file "eta_out = none.h5: it is neither auto, a number nor a readable HDF5 file" \
    run "$demo" --set vesicle.eta_out=none.h5 --set run.steps=400 -o x.h5
expect_fail too-fast "wall-velocity = 1 exceeds what the limits allow" \
    reference channel.ini --wall-velocity 1 -o y.h5

# solvent.mach derives dt (through the formula): the same Mach number gives the same dt, another one another
run reference "$demo" --set solvent.mach=0.17 -o mach.h5 --max-steps 2000 > mach.txt 2>&1
if run run "$demo" --set solvent.mach=0.17 --set vesicle.eta_out=mach.h5 --set run.steps=400 -o m.h5 > m.txt 2>&1; then
    pass
else
    fail "mach 0.17 with its own reference:"; cat mach.txt m.txt
fi
expect_fail other-mach "eta_out = mach.h5 was measured with solvent.dt = " \
    run "$demo" --set solvent.mach=0.16 --set vesicle.eta_out=mach.h5 --set run.steps=400 -o x.h5

echo "test_reference: $passes passed, $fails failed"
[ $fails -eq 0 ]
