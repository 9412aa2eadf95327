#!/usr/bin/env bash
# Continues the kappa/(kT R0) = 164.5 half of campaign piece (d) on this machine, one runner; start
# it twice for two. It makes the sweep directory when it is missing (its runs were lost with the
# machines they ran on, so this has to be rebuildable from the repository alone): the sweep file is
# input/paper_kappa_lambda.sweep with only the kappa = 164.5 line, so that its point k is
# kappa_lambda's point 24 + k. It runs the reference, then the points whose rows in
# docs/data/campaign_sweep.csv are not yet "finished", from their checkpoints where they have them.
# Afterwards docs/data/campaign/update_kappa164.sh merges the finished rows into the CSV and redraws
# the figures and tables made from it.
# usage: docs/data/campaign/kappa164.sh [DIR [MPCVES]]   (defaults: /work/runs/campaign, build/mpcves)
set -eu
src=$(cd "$(dirname "$0")/../../.." && pwd)
dir=${1:-/work/runs/campaign}
bin=${2:-$src/build/mpcves}
[ -x "$bin" ] || { echo "kappa164.sh: no mpcves at $bin; build it (tools/setup) or name it" >&2; exit 2; }
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
mkdir -p "$dir"
cd "$dir"
if [ ! -d kappa164 ]; then
    grep -v "^vesicle.bending solvent.dt run.steps" "$src/input/paper_kappa_lambda.sweep" |
        sed 's/^\[vary\]$/[vary]\nvesicle.bending solvent.dt run.steps = 164.5 0.0018 776700/' > kappa164.sweep
    cp "$src/input/paper_S0.80_k6.58.ini" .
    "$bin" sweep kappa164.sweep -o kappa164
fi
kappa164/run_ref.sh 0 mpirun --bind-to none -n 1
# the points of kappa_lambda 24-47 that the CSV does not hold as finished
todo=$(awk -F, 'NR > 1 && $2 ~ /^kappa_lambda\/p00(2[4-9]|3[0-9]|4[0-7])$/ && $3 != "finished" {
                  sub(/kappa_lambda\/p00/, "", $2); print $2 - 24 }' "$src/docs/data/campaign_sweep.csv")
for k in $todo; do
    kappa164/run_point.sh "$k" mpirun --bind-to none -n 1 < /dev/null || true
done
