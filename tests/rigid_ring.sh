#!/usr/bin/env bash
# The rigid ring at R0 = 3.1 cells in the paper's confinement (input/rigid_ring.ini, issue 19): the
# strip's eta_I against the resolution series of docs/stresslet.md ("A rigid ring"). A freely
# rotating no-slip disk has eta_I = 2.51 at 2 R0 / L_y = 0.345 (2 unconfined); the model's ring
# slips in its bead layer, and at this resolution the 200 k-step run gave 1.364 +- 0.082. This run
# (100 k steps, ~2 minutes of one core, quoted errors 0.02-0.13 with one random stream and another)
# must give
#   * the strip within 3 combined errors of 1.364 (a change of the coupling or of the estimator
#     moves it),
#   * the wall stress within 2.5 combined errors of the strip,
#   * and the strip more than 3 errors below 2.51: the slip the series measures at R0 = 3.1.
# Beside it, the same run (same seed, so the same trajectory) measures with the box
# (vesicle.strip_region = box, ramps of 1 cell so that the box and its wall bands fit the 18 cells),
# then with the contour (the same ramps): checks of their paths in a real run, within 0.5 of the
# strip. A wrong sign or a lost part of its strain term moves it by 2-4 here (the box and bands
# over S0); the finer differences (0.06 +- 0.02 below the strip with its bands, 0.27 without them,
# on 200 k steps: docs/stresslet.md) need paired runs longer than a test.
# Usage: rigid_ring.sh MPCVES MPIEXEC SOURCE_DIR
set -u
mpcves=$1 mpiexec=$2 src=$3
. "$(dirname "$0")/lib.sh"
# the strip and the box side by side, unbound (two `mpirun -n 1` bound by default share core 0)
ring() { timeout 600 "$mpiexec" -n 1 --bind-to none "$mpcves" run "$src/input/rigid_ring.ini" \
             --set run.steps=100000 --set run.output=none --set run.checkpoint=none "$@"; }
ring --set vesicle.strip_region=strip > run.txt 2>&1 &
strip_pid=$!
ring --set vesicle.strip_region=box --set vesicle.strip_ramp=1 > box.txt 2>&1 &
box_pid=$!
wait $strip_pid; rc=$?
wait $box_pid; rcb=$?
ring --set vesicle.strip_region=contour --set vesicle.strip_ramp=1 > contour.txt 2>&1; rcc=$?
grep -E "^  (<eta_I>|Re = )|^self-check" run.txt
echo "with the box, then the contour (ramps of 1 cell):"
grep -E "^  <eta_I> \(strip\)" box.txt contour.txt
value() { sed -n "s/^  <eta_I> ($1) = \([^ ]*\) +- \([^ ]*\) after .*/\1 \2/p" "${2:-run.txt}"; }
read -r s ss <<< "$(value strip)"
read -r w sw <<< "$(value 'wall stress')"
read -r b sb <<< "$(value strip box.txt)"
read -r c sc <<< "$(value strip contour.txt)"
if [ $rc -ne 0 ] || [ $rcb -ne 0 ] || [ $rcc -ne 0 ] || [ -z "${s:-}" ] || [ -z "${w:-}" ] ||
   [ -z "${b:-}" ] || [ -z "${c:-}" ]; then
    bad "the runs: rc $rc, $rcb and $rcc, no eta_I lines"; cat run.txt box.txt contour.txt
else
    # check CONDITION: awk's verdict on it, with s, ss, w, sw, b, sb, c set
    check() { awk -v s="$s" -v ss="$ss" -v w="$w" -v sw="$sw" -v b="$b" -v sb="$sb" -v c="$c" \
                  "function abs(x) { return x < 0 ? -x : x } BEGIN { exit ($1) ? 0 : 1 }"; }
    if check 'abs(s - 1.364) <= 3 * sqrt(ss * ss + 0.082 * 0.082)'; then
        ok "strip eta_I $s +- $ss within 3 errors of the series' 1.364 +- 0.082"
    else bad "strip eta_I $s +- $ss: not within 3 errors of the series' 1.364 +- 0.082"; fi
    if check 'abs(s - w) <= 2.5 * sqrt(ss * ss + sw * sw)'; then
        ok "the wall stress's $w +- $sw agrees with the strip within 2.5 errors"
    else bad "the wall stress's $w +- $sw and the strip's $s +- $ss differ by more than 2.5 errors"; fi
    if check 's + 3 * ss < 2.51'; then ok "below the no-slip disk's 2.51 by more than 3 errors"
    else bad "strip eta_I $s +- $ss is not below the no-slip 2.51 by 3 errors"; fi
    if check 'abs(b - s) < 0.5'; then
        ok "the box's $b +- $sb lies within 0.5 of the strip"
    else bad "the box's $b +- $sb and the strip's $s +- $ss differ by 0.5 or more"; fi
    if check 'abs(c - s) < 0.5'; then
        ok "the contour's $c +- $sc lies within 0.5 of the strip"
    else bad "the contour's $c +- $sc and the strip's $s +- $ss differ by 0.5 or more"; fi
fi
echo "rigid_ring: $fails failed"
[ $fails -eq 0 ]
