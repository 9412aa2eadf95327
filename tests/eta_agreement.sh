#!/usr/bin/env bash
# The strip estimator of eta_I, in its default box (vesicle.strip_box = true), against the wall
# stress (issue 19), at three bead-layer thicknesses r_v = 0.5, 1, 2 r0 and at lambda = 1 and 4:
# the box's eta_I (the Irving-Kirkwood stress of a region around the vesicle, bounded in y, with a
# band along each wall; docs/stresslet.md) and the wall-stress eta_I = (eta - eta_out) /
# (eta_out phi), eta_out and the bulk slope measured by `mpcves reference` on the same channel,
# agree within 2.5 combined standard errors, each error below 0.15. The membrane's stresslet is
# printed beside them: it is only the membrane's part and misses the layer's (1.7-5 times off at
# r_v = r0, the wrong sign at 2 r0), so it is not tested against them.
#
# The setting is chosen so that the wall estimator can discriminate: its error
# sigma(eta_I) ~ sqrt(2 kT F / (eta V T)) / (gamma_dot phi) falls with the shear rate and the area
# fraction and rises with the channel area. The demo's vesicle (R0 = 3, 96 beads, S* = 0.8,
# kappa/(kT R0) = 6.58) sits in a 14 x 16 channel (phi = 0.10): 16 cells, so that the box (margin
# 1.5, ramps of 1 cell, bands of 1) fits around it on most steps; where it does not, the estimator
# is the strip wall to wall on that step, and the test requires a box on at least half of all the
# steps. dt = 0.008 raises eta (collisional, ~1/dt) so that the Reynolds limit allows gamma_dot =
# 0.062 (Re 0.14, gamma_dot* = 3.4; Ma 0.35, above the default limit: vesicle.accept_limits). The
# reference runs at Ma 0.25 to 0.8 % (about 30 s of one core). Each vesicle run is 200 k steps
# (26 tau_c, about 60 s of one core; two run side by side, unbound). The errors are then 0.08-0.11
# (eta_out's 0.8 % gives 0.05 and 0.08 of them), so a difference of 0.3 is more than 2.5 combined
# errors.
#
# Measured (seed 1, 0bad8ba; the box on 79 % of the steps; eta_out 40.67 +- 0.75 %, slope 0.9915):
#   lambda = 1: r_v = 0.5 r0  box 0.590 +- 0.086, wall 0.517 +- 0.110 (+0.53 sigma)
#               r_v = r0      box 0.234 +- 0.083, wall 0.159 +- 0.100 (+0.58)
#               r_v = 2 r0    box -0.427 +- 0.082, wall -0.340 +- 0.110 (-0.64)
#   lambda = 4: r_v = 0.5 r0  box 1.004 +- 0.079, wall 1.085 +- 0.110 (-0.60)
#               r_v = r0      box 0.530 +- 0.084, wall 0.489 +- 0.095 (+0.33)
#               r_v = 2 r0    box -0.169 +- 0.081, wall -0.271 +- 0.099 (+0.80)
# (wall to wall, in the 14 x 10 channel of before 0bad8ba, the strip and the wall stress agreed
# within 0.01: docs/stresslet.md has that table.)
# ETA_AGREEMENT_SEED=N sets run.seed (default 1).
#
# Usage: eta_agreement.sh MPCVES MPIEXEC
set -u
mpcves=$1 mpiexec=$2
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fails=0
fail() { echo "FAIL $*"; fails=$((fails + 1)); }

cat > small.ini <<'INI'
[box]
cells_x = 14
cells_y = 16
[solvent]
density = 10
dt = 0.008
[vesicle]
radius = 3
beads = 96
reduced_area = 0.8
bending = 6.58
; dt_p = dt/10 = 8e-4, as the demo's 0.015/16 (omega dt_p = 0.094)
substeps = 10
area_stiffness = 0.05
reduced_shear_rate = 3.4
; ramps of 1 cell, so that the box fits the 16 cells
strip_ramp = 1
accept_limits = true
[run]
steps = 200000
sample_every = 200
seed = ${SEED}
output = none
checkpoint = none
INI
sed -i "s/\${SEED}/${ETA_AGREEMENT_SEED:-1}/" small.ini

timeout 300 "$mpiexec" -n 1 "$mpcves" reference small.ini -o ref.h5 --target-error 0.008 \
    --max-steps 800000 --quiet > ref.txt 2>&1
rc=$?
cat ref.txt
if [ $rc -ne 0 ]; then
    fail "reference: rc $rc (0: the 0.8 % target reached)"
    exit 1
fi

# six vesicle runs, two at a time side by side, one rank each and unbound (two `mpirun -n 1` bound
# by default would share core 0)
run_one() { timeout 600 "$mpiexec" -n 1 --bind-to none "$mpcves" run small.ini --set vesicle.eta_out=ref.h5 \
                --set vesicle.viscosity_contrast=$1 --set vesicle.disk_radius=$2 > "run_$1_$2.txt" 2>&1; }
for pair in "1 0.5 1 1" "1 2 4 0.5" "4 1 4 2"; do
    read -r l1 r1 l2 r2 <<< "$pair"
    run_one $l1 $r1 &
    run_one $l2 $r2 &
    wait
done

# "  <eta_I> (strip) = X +- Y after ..." -> "X Y"
value() { sed -n "s/^  <eta_I> ($2) = \([^ ]*\) +- \([^ ]*\) after .*/\1 \2/p" "$1"; }
for lam in 1 4; do
    for rv in 0.5 1 2; do
        f=run_${lam}_${rv}.txt
        read -r w sw <<< "$(value $f 'wall stress')"
        read -r s ss <<< "$(value $f 'strip')"
        read -r t st <<< "$(value $f 'stresslet')"
        if [ -z "${w:-}" ] || [ -z "${s:-}" ] || ! grep -q "^self-check: .*leaks 0 (ok)" $f ||
           ! grep -q "^  eta_I (strip): a box around the beads where it fits, bulk slope .* from the reference" $f; then
            fail "lambda = $lam, r_v = $rv r0: no result (or a failed self-check, or no box with the reference's slope) in:"; cat $f
            continue
        fi
        verdict=$(awk -v w="$w" -v sw="$sw" -v s="$s" -v ss="$ss" -v t="$t" -v lam="$lam" -v rv="$rv" 'BEGIN {
            d = s - w; c = sqrt(sw * sw + ss * ss)
            printf "lambda = %s, r_v = %s r0: eta_I box %.3f +- %.3f, wall %.3f +- %.3f: %+.2f combined sigma (stresslet, the membrane part: %.3f)\n", lam, rv, s, ss, w, sw, d / c, t
            exit ((d < 0 ? -d : d) <= 2.5 * c && sw < 0.15 && ss < 0.15) ? 0 : 1 }')
        rc=$?
        echo "$verdict"
        [ $rc -eq 0 ] || fail "$verdict (or an error bar above 0.15)"
    done
done
# the test is the box's only where the box held: on at least half of all the steps
read -r walled total <<< "$(sed -n 's/^  strip box: wall to wall on \([0-9]*\) of the \([0-9]*\) steps.*/\1 \2/p' run_*.txt |
    awk '{w += $1; t += $2} END {print w + 0, t + 0}')"
echo "the box held on $((total - walled)) of $total steps"
[ "$total" -gt 0 ] && [ $((2 * walled)) -le "$total" ] || fail "the box held on fewer than half of the steps"
echo "eta_agreement: $fails failed"
[ $fails -eq 0 ]
