# Sourced by restart.sh and signals.sh. ranks_of LAUNCHER EXE: the children of LAUNCHER whose
# executable is EXE (Open MPI's mpirun forks the local ranks itself), one PID per line; the tests
# signal the ranks by PID, as SLURM's --signal does.
ranks_of() {
    local c
    for c in $(pgrep -P "$1"); do
        [ "$(readlink -f "/proc/$c/exe" 2> /dev/null)" = "$2" ] && echo "$c"
    done
}
