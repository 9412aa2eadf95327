#!/usr/bin/env bash
# The two eta_I estimators on one small scene, at lambda = 1 and lambda = 4 (issue 9): the stresslet
# eta_I^S = <S_xy>/(eta_out gamma_dot S0) and the wall-stress eta_I = (eta - eta_out)/(eta_out phi),
# with eta_out measured by `mpcves reference` on the same channel, agree within 2.5 combined
# standard errors where the bead layer is thin: r_v = 0.5 r0 = 0.098 cells, the paper case's
# r_v = r0 = 0.0995 cells in absolute size. At the demo's default r_v = r0 = 0.196 cells they do
# not (docs/stresslet.md: the stresslet leaves out the stress deficit of the solvent in the layer,
# which grows with its thickness), and the test records that in its header, not as a pass.
#
# The setting is chosen so that the wall estimator can discriminate. Its error is
# sigma(eta_I) ~ sqrt(F 2 kT / (eta V T)) / (gamma_dot phi) (F ~ 9: the wall stress's block error is
# about 3x the Green-Kubo bound, docs/reference.md): it falls with the shear rate and the area
# fraction and rises with the channel area. The demo's vesicle (R0 = 3, 96 beads, S* = 0.8,
# kappa/(kT R0) = 6.58) sits in a 14 x 10 channel (phi = 0.16 instead of the demo's 0.044; the
# inclined vesicle keeps ~2.8 cells from each wall and ~6 from its periodic image), and dt = 0.008
# raises eta (collisional, ~1/dt) so that the Reynolds limit allows gamma_dot = 0.062 (Re 0.14, Ma
# 0.22, gamma_dot* = 3.4). The reference runs at Ma 0.25 to 0.8 % (about 20 s of one idle core).
# Each vesicle run is 200 k steps (26 tau_c, about 50 s of one idle core; the two run side by side).
# The wall estimator's error is then 0.084-0.09 (the reference's 0.75 % gives 0.045-0.05 of it),
# the stresslet's 0.024-0.075, the combined one 0.09-0.12: a disagreement of 0.3 (a factor 2 at
# lambda = 1, where eta_I^S ~ 0.5-0.6; a wrong sign anywhere) is more than 2.5 combined errors. The
# test also requires each error bar below 0.15, so that a noisy run cannot pass by luck.
#
# Measured (docs/stresslet.md, "Where the two estimators agree"), seed 1:
#   r_v = 0.5 r0: lambda = 1  wall 0.450 +- 0.088, stresslet 0.602 +- 0.030  (+1.6 sigma)
#                 lambda = 4  wall 1.092 +- 0.090, stresslet 1.202 +- 0.054  (+1.0 sigma)
#   r_v = r0:     lambda = 1  wall 0.240 +- 0.084, stresslet 0.624 +- 0.029  (+4.3 sigma, fails)
#                 lambda = 4  wall 0.764 +- 0.089, stresslet 1.330 +- 0.075  (+4.9 sigma, fails)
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
; the thin layer: r_v = 0.098 cells, as the paper case's
disk_radius = 0.5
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

# the two vesicle runs side by side, one rank each (the reference too ran on one: with two ranks
# on a busy machine it took 6x longer)
for lam in 1 4; do
    timeout 600 "$mpiexec" -n 1 "$mpcves" run small.ini --set vesicle.eta_out=ref.h5 \
        --set vesicle.viscosity_contrast=$lam > run$lam.txt 2>&1 &
done
wait

# "  <eta_I> (wall stress) = X +- Y after ..." -> "X Y"
value() { sed -n "s/^  <eta_I> ($2) = \([^ ]*\) +- \([^ ]*\) after .*/\1 \2/p" "$1"; }
for lam in 1 4; do
    grep -E "^  (Re = |<eta_I>|stresslet <S_xy>|<Theta>|viscosity \(wall stress\) )|^self-check" run$lam.txt
    read -r w sw <<< "$(value run$lam.txt 'wall stress')"
    read -r s ss <<< "$(value run$lam.txt 'stresslet')"
    if [ -z "${w:-}" ] || [ -z "${s:-}" ] || ! grep -q "^self-check: .*leaks 0 (ok)" run$lam.txt; then
        fail "lambda = $lam: no result (or a failed self-check) in:"; cat run$lam.txt
        continue
    fi
    verdict=$(awk -v w="$w" -v sw="$sw" -v s="$s" -v ss="$ss" -v lam="$lam" 'BEGIN {
        d = s - w; c = sqrt(sw * sw + ss * ss)
        printf "lambda = %s: eta_I wall %.3f +- %.3f, stresslet %.3f +- %.3f: %+.2f combined sigma\n", lam, w, sw, s, ss, d / c
        exit ((d < 0 ? -d : d) <= 2.5 * c && sw < 0.15 && ss < 0.15) ? 0 : 1 }')
    rc=$?
    echo "$verdict"
    [ $rc -eq 0 ] || fail "$verdict (or an error bar above 0.15)"
done
echo "eta_agreement: $fails failed"
[ $fails -eq 0 ]
