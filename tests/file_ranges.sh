#!/usr/bin/env bash
# Numbers read from files are range-checked (issue 22), each refusal one line that names the file
# and the value: a reference file's eta_out and eta_out_error (inf, NaN, 1e300, an error above
# the value), a calibration's costs (NaN, negative, inf, text, one missing), a checkpoint's step
# and ranks (covered by the header checksum). h5attr (tests/h5attr.c) damages one attribute.
# Usage: file_ranges.sh MPCVES MPIEXEC SRC H5ATTR
set -u
mpcves=$1 src=$3 h5attr=$4
. "$(dirname "$0")/lib.sh"
export HDF5_USE_FILE_LOCKING=FALSE
show() { sed 's/^/    /' "$@" | head -20; }
# refused NAME EXPECTED COMMAND...: exit 1 and one line holding EXPECTED
refused() {
    local name=$1 want=$2
    shift 2
    "$@" > out.txt 2>&1
    local rc=$?
    if [ $rc -eq 1 ] && [ "$(grep -c . out.txt)" = 1 ] && grep -qF -- "$want" out.txt; then
        ok "refused: $name"
    else
        bad "$name (rc $rc)"; show out.txt
    fi
}
cp "$src/input/vesicle_demo.ini" demo.ini
run() { "$mpcves" run demo.ini --set run.steps=200 --set run.sample_every=50 --set vesicle.accept_limits=true --quiet "$@"; }

# --- reference files ---
"$mpcves" reference demo.ini -o ref.h5 --target-error 0.3 --max-steps 2000 > ref.txt 2>&1
rc=$?
if { [ $rc -eq 0 ] || [ $rc -eq 3 ]; } && run --set vesicle.eta_out=ref.h5 -o good.h5 > good.txt 2>&1; then
    ok "a sound reference file is taken"
else
    bad "reference (rc $rc)"; show ref.txt good.txt
fi
for c in "eta_out inf not" "eta_out nan not" "eta_out -1 not" "eta_out_error inf not" "eta_out_error 1e3 not" "eta_out 1e300 formula" "eta_out 5 formula"; do
    set -- $c
    cp ref.h5 bad.h5
    "$h5attr" bad.h5 "$1" double "$2"
    [ "$3" = not ] && want="is not a measured viscosity" || want="times the formula's"
    refused "reference with $1 = $2" "[vesicle] eta_out = bad.h5" run --set vesicle.eta_out=bad.h5 -o x.h5
    grep -qF "$want" out.txt || bad "reference with $1 = $2: the line lacks '$want'"
done
# its bulk slope (the walls' slip), when the file holds one, must be a slope
for v in nan inf 0.2 1.6; do
    cp ref.h5 bad.h5
    "$h5attr" bad.h5 bulk_slope double "$v"
    refused "reference with bulk_slope = $v" "is not a bulk slope (a number in [0.5, 1.5])" run --set vesicle.eta_out=bad.h5 -o x.h5
done

# --- calibration files ---
cal() { # cal SOLVENT BEAD: a calibration with these two costs
    printf '# mpcves calibration\nsolvent_ns_per_particle_step = %s\nmembrane_ns_per_bead_substep = %s\ncouple_ns_per_bead_step = 100\nranks = 1\n' "$1" "$2" > cal.ini
}
for c in "nan 5" "-3 5" "inf 5" "fast 5" "40 -1" "40 0"; do
    set -- $c
    cal "$1" "$2"
    refused "calibration with costs $1, $2" "is not a cost (a finite number above 0)" "$mpcves" plan demo.ini --calibration cal.ini
done
cal 40 5
sed -i '/^ranks/d' cal.ini
refused "calibration lacking a cost" "cal.ini lacks some of the costs of mpcves bench" "$mpcves" plan demo.ini --calibration cal.ini
cal 40 5
if "$mpcves" plan demo.ini --calibration cal.ini > plan.txt 2>&1 && grep -q "predicted: " plan.txt; then
    ok "a sound calibration predicts"
else
    bad "sound calibration"; show plan.txt
fi

# --- checkpoint attributes ---
run -o c.h5 > c.txt 2>&1
for c in "step 100" "step -5" "ranks 2"; do
    set -- $c
    cp c.ckpt.h5 d.ckpt.h5
    "$h5attr" d.ckpt.h5 "$1" llong "$2"
    refused "checkpoint with $1 = $2" "d.ckpt.h5" run -o d.h5 --restart d.ckpt.h5
    grep -qE "fails the checksum of its run_id, step and ranks|no valid step or ranks" out.txt ||
        bad "checkpoint with $1 = $2: not refused for its attributes"
    rm -f d.h5
done
if run -o c.h5 --set run.steps=400 --restart c.ckpt.h5 > c2.txt 2>&1; then
    ok "the sound checkpoint restarts"
else
    bad "sound checkpoint"; show c2.txt
fi

echo "file_ranges: $fails failed"
[ $fails -eq 0 ]
