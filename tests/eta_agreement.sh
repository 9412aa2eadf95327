#!/usr/bin/env bash
# The strip estimator of eta_I against the wall stress (issue 19), at three bead-layer thicknesses
# r_v = 0.5, 1, 2 r0 and at lambda = 1 and 4: the strip's eta_I (the Irving-Kirkwood stress of a
# strip around the vesicle, docs/stresslet.md) and the wall-stress eta_I = (eta - eta_out) /
# (eta_out phi), eta_out measured by `mpcves reference` on the same channel, agree within 2.5
# combined standard errors, each error below 0.15. The membrane's stresslet is printed beside them:
# it is only the membrane's part and misses the layer's (1.7-5 times off at r_v = r0, the wrong sign
# at 2 r0), so it is not tested against them.
#
# The setting is chosen so that the wall estimator can discriminate: its error
# sigma(eta_I) ~ sqrt(2 kT F / (eta V T)) / (gamma_dot phi) falls with the shear rate and the area
# fraction and rises with the channel area. The demo's vesicle (R0 = 3, 96 beads, S* = 0.8,
# kappa/(kT R0) = 6.58) sits in a 14 x 10 channel (phi = 0.16), dt = 0.008 raises eta
# (collisional, ~1/dt) so that the Reynolds limit allows gamma_dot = 0.062 (Re 0.14, Ma 0.22,
# gamma_dot* = 3.4). The reference runs at Ma 0.25 to 0.8 % (about 30 s of one core). Each vesicle
# run is 200 k steps (26 tau_c, about 60 s of one core; two run side by side, unbound). The errors
# are then 0.07-0.09 (the reference's 0.7 % gives 0.045 of each), so a difference of 0.3 is more
# than 2.5 combined errors; here the strip covers most of the period, so the two see nearly the
# same momentum balance and agree far better than that (docs/stresslet.md has the table).
#
# Measured (seed 1):
#   lambda = 1: r_v = 0.5 r0  strip 0.555 +- 0.071, wall 0.556 +- 0.087, stresslet 0.686
#               r_v = r0      strip 0.326 +- 0.072, wall 0.328 +- 0.086, stresslet 0.574
#               r_v = 2 r0    strip -0.402 +- 0.083, wall -0.401 +- 0.086, stresslet 0.542
#   lambda = 4: r_v = 0.5 r0  strip 1.267 +- 0.077, wall 1.268 +- 0.089, stresslet 1.186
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
cells_y = 10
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
        if [ -z "${w:-}" ] || [ -z "${s:-}" ] || ! grep -q "^self-check: .*leaks 0 (ok)" $f; then
            fail "lambda = $lam, r_v = $rv r0: no result (or a failed self-check) in:"; cat $f
            continue
        fi
        verdict=$(awk -v w="$w" -v sw="$sw" -v s="$s" -v ss="$ss" -v t="$t" -v lam="$lam" -v rv="$rv" 'BEGIN {
            d = s - w; c = sqrt(sw * sw + ss * ss)
            printf "lambda = %s, r_v = %s r0: eta_I strip %.3f +- %.3f, wall %.3f +- %.3f: %+.2f combined sigma (stresslet, the membrane part: %.3f)\n", lam, rv, s, ss, w, sw, d / c, t
            exit ((d < 0 ? -d : d) <= 2.5 * c && sw < 0.15 && ss < 0.15) ? 0 : 1 }')
        rc=$?
        echo "$verdict"
        [ $rc -eq 0 ] || fail "$verdict (or an error bar above 0.15)"
    done
done
echo "eta_agreement: $fails failed"
[ $fails -eq 0 ]
