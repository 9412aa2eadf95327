# Sourced by shell tests (plan.sh, target.sh, sweep.sh): Open MPI as root and oversubscribed, a
# scratch directory $work (the current directory, removed at exit), and the ok/bad report with
# its failure count $fails.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fails=0
ok() { echo "ok:   $*"; }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
