#!/usr/bin/env bash
# mpcves plan: prints its figures for every shipped scene and exits 0; refuses what `run` refuses,
# with the same first line; the paper case's Pe is 82.7; a calibration gives time predictions and
# a target gives the run it needs; tools/grid_cost prices a sweep. Usage: plan.sh MPCVES MPIEXEC SRC
set -u
mpcves=$1 mpiexec=$2 src=$3
. "$(dirname "$0")/lib.sh"

# (no calibration here: the built-in costs, said on a line)
unset MPCVES_CALIBRATION
for scene in "$src"/input/*.ini; do
    name=$(basename "$scene")
    if timeout 60 "$mpcves" plan "$scene" --ranks 2 > out.txt 2> err.txt &&
       grep -q "^plan for $scene on 2 ranks" out.txt && grep -q "stages: " out.txt &&
       grep -q "no calibration in mpcves-calibration.ini" out.txt && [ ! -s err.txt ]; then
        ok "plan $name"
    else
        bad "plan $name"; cat out.txt err.txt | head -5
    fi
done
# a calibration named on the command line or in MPCVES_CALIBRATION that is not there is a typo
for how in "--calibration missing.ini" "MPCVES_CALIBRATION=missing.ini"; do
    if [ "${how%%=*}" = MPCVES_CALIBRATION ]; then
        MPCVES_CALIBRATION=missing.ini timeout 60 "$mpcves" plan "$src/input/demo.ini" > out.txt 2> err.txt
    else
        timeout 60 "$mpcves" plan "$src/input/demo.ini" --calibration missing.ini > out.txt 2> err.txt
    fi
    rc=$?
    if [ $rc -ne 0 ] && [ "$(wc -l < err.txt)" -eq 1 ] && [ ! -s out.txt ] &&
       grep -q "^mpcves: error: the calibration missing.ini (${how%%[ =]*})" err.txt &&
       grep -q "does not exist; make it with \`mpcves bench --calibration missing.ini\`" err.txt; then
        ok "refuses a missing calibration named by ${how%%[ =]*}"
    else
        bad "missing calibration by $how (rc $rc)"; cat out.txt err.txt | head -5
    fi
done
if timeout 60 "$mpcves" plan "$src/input/paper_S0.80_k6.58.ini" > out.txt 2>&1 && grep -q "Pe = 82.7," out.txt &&
   grep -qx "  viscous stress / pressure eta_out gamma_dot / (n kT) = 0.0114" out.txt; then
    ok "paper case Pe = 82.7, viscous stress / pressure 0.0114 without a note"
else
    bad "paper case Pe or stress ratio"; grep "Pe =\|pressure" out.txt
fi
# gamma_dot* kappa / (R0^3 n kT) = 164.5 * 7.6 / (7.6^3 * 10): the note that eta_I (strip) is lifted
if timeout 60 "$mpcves" plan "$src/input/paper_S0.80_k6.58.ini" --set vesicle.bending=164.5 \
       --set solvent.dt=0.0018 --set vesicle.accept_limits=true > out.txt 2>&1 &&
   grep -q "(n kT) = 0.285: above 0.05 the flow compresses the solvent enough to lift eta_I (strip)" out.txt; then
    ok "kappa = 164.5: viscous stress / pressure 0.285 with its note"
else
    bad "kappa = 164.5 stress ratio"; grep "pressure" out.txt
fi

# the same refusals as run: a bad value, an unknown key, a paper limit, too many ranks
cases=("--set solvent.dt=-1" "--set solvent.densty=10" "--set vesicle.reduced_shear_rate=50"
       "--set box.cells_x=40 --set solvent.dt=1")
ranks=(1 1 1 8)
for k in "${!cases[@]}"; do
    read -r -a extra <<< "${cases[$k]}"
    scene=$src/input/vesicle_demo.ini
    [ $k -eq 3 ] && scene=$src/input/demo.ini
    timeout 60 "$mpiexec" -n "${ranks[$k]}" "$mpcves" run "$scene" "${extra[@]}" -o r.h5 > /dev/null 2> run.txt
    timeout 60 "$mpcves" plan "$scene" --ranks "${ranks[$k]}" "${extra[@]}" > /dev/null 2> plan.txt
    rc=$?
    want=$(grep -m1 '^mpcves: error' run.txt)
    if [ $rc -ne 0 ] && [ -n "$want" ] && [ "$(head -1 plan.txt)" = "$want" ]; then
        ok "refuses like run: ${cases[$k]}"
    else
        bad "refusal differs for ${cases[$k]} (rc $rc): run '$want', plan '$(head -1 plan.txt)'"
    fi
done

# with a (hand-written) calibration: time per tau_c and the run a target needs
cat > cal.ini <<'CAL'
# mpcves calibration (its first line, as bench writes it)
solvent_ns_per_particle_step = 60
membrane_ns_per_bead_substep = 20
couple_ns_per_bead_step = 500
ranks = 2
when = test
host = test
CAL
timeout 60 "$mpcves" plan "$src/input/paper_S0.80_k6.58.ini" --ranks 2 --calibration cal.ini \
    --target inclination:0.01 > out.txt 2>&1
# the slowest slab: the split gives 59/85 columns; rank 0 63360 x 60 ns x 59/144 + 480 x (64 x 20 +
# 500) ns = 2.412 ms, rank 1 63360 x 60 ns x 85/144 = 2.244 ms per step
if grep -q "predicted: 2.41 ms per step" out.txt && grep -q "target +- 0.01: about" out.txt; then
    ok "time prediction and target from a calibration"
else
    bad "calibrated plan"; cat out.txt | head -20
fi
# the collision rule's own solvent cost; a calibration without it falls back to at+a's, and says so
printf 'solvent_ns_per_particle_step_srd = 20\n' >> cal.ini
timeout 60 "$mpcves" plan "$src/input/demo.ini" --calibration cal.ini > srd0.txt 2>&1
timeout 60 "$mpcves" plan "$src/input/demo.ini" --set solvent.collision=srd --calibration cal.ini > srd.txt 2>&1
grep -v srd cal.ini > cal_old.ini
timeout 60 "$mpcves" plan "$src/input/demo.ini" --set solvent.collision=srd --calibration cal_old.ini > srd_old.txt 2>&1
if grep -q "60 ns per particle step (at+a)" srd0.txt && grep -q "20 ns per particle step (srd)" srd.txt &&
   grep -q "60 ns per particle step (srd: not in the calibration, at+a's cost; rerun bench)" srd_old.txt; then
    ok "the solvent cost of the scene's collision rule (srd 20 ns against at+a 60 ns)"
else
    bad "per-rule solvent cost"; cat srd0.txt srd.txt srd_old.txt | grep cost
fi
# tools/grid_cost: a sweep without targets costs run.steps per point at plan's time per step
cat > nt.sweep <<SWEEP
[sweep]
base = $src/input/vesicle_demo.ini
ranks = 1
[vary]
run.steps = 30000000, 60000000
SWEEP
MPCVES=$mpcves timeout 120 "$src/tools/grid_cost" nt.sweep cal.ini > gc.txt 2>&1
if awk '/^[0-9]/ { n++; if ($3 + 0 != (n == 1 ? 3e7 : 6e7) || !($4 > 0)) bad = 1
                   want = $3 * $4 / 3.6e6; d = want - $5; if (d < 0) d = -d
                   if (d > 0.01 * want + 0.006) bad = 1 }
        /^total: 2 points/ { t = 1 } END { exit !(n == 2 && t && !bad) }' gc.txt; then
    ok "grid_cost: without targets, run.steps per point"
else
    bad "grid_cost without targets"; cat gc.txt
fi
# a calibration that is not there: one line, before any row (plan's refusal is not swallowed)
MPCVES=$mpcves timeout 120 "$src/tools/grid_cost" nt.sweep typo.ini > gc.txt 2>&1
rc=$?
if [ $rc -ne 0 ] && [ "$(wc -l < gc.txt)" -eq 1 ] && grep -q "^grid_cost: the calibration typo.ini does not exist" gc.txt; then
    ok "grid_cost refuses a missing calibration"
else
    bad "grid_cost with a missing calibration (rc $rc)"; cat gc.txt
fi
# the contour region's step: CONTOUR_STEP_COST (1.10) times the strip's
ms() { "$mpcves" plan "$src/input/paper_S0.80_k6.58.ini" --set vesicle.strip_region="$1" 2>&1 | awk '/predicted:/ { print $2 }'; }
ms_strip=$(ms strip) ms_contour=$(ms contour)
if awk -v a="$ms_strip" -v b="$ms_contour" 'BEGIN { exit !(a > 0 && b / a > 1.09 && b / a < 1.11) }'; then
    ok "plan: the contour's step is 1.1 times the strip's ($ms_contour against $ms_strip ms)"
else
    bad "plan: the contour's step ($ms_contour against $ms_strip ms)"
fi
# without a calibration file: plan's built-in costs, the time per step plan prints for the scene
builtin=$("$mpcves" plan "$src/input/vesicle_demo.ini" --ranks 1 2>&1 | awk '/predicted:/ { print $2 }')
MPCVES=$mpcves timeout 120 "$src/tools/grid_cost" nt.sweep > gc0.txt 2>&1
if [ -n "$builtin" ] && awk -v b="$builtin" '/^[0-9]/ { n++; if ($4 != b) bad = 1 }
        END { exit !(n == 2 && !bad) }' gc0.txt; then
    ok "grid_cost: without a calibration, plan's built-in $builtin ms per step"
else
    bad "grid_cost without a calibration (plan: '$builtin' ms per step)"; cat gc0.txt
fi
[ $fails -eq 0 ] && echo "plan: all passed" || echo "plan: $fails failed"
[ $fails -eq 0 ]
