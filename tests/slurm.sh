#!/usr/bin/env bash
# The sweep's SLURM scripts under a real single-node SLURM (Debian's slurm-wlm and munge), with
# its own configuration in a temporary directory (SLURM_CONF): a tiny sweep of the vesicle demo
# submitted with submit.sh runs its reference, then its points after it (afterok), and each
# point is finished; with a launcher that cannot start the ranks the reference fails with the
# PMI hint and the points are cancelled, not left pending; a SIGUSR1 sent to a running task (to
# its steps and its batch shell, scancel --full) stops the run with its checkpoint, the task
# requeues itself and the next run continues from the checkpoint to the end (SLURM holds a
# requeued task about 2 minutes: this test takes 3-4 minutes).
# Opt-in, as it starts daemons: MPCVES_SLURM_TEST=1, as root, with slurmctld, slurmd and munged
# installed (apt-get install slurm-wlm munge); otherwise it is skipped (exit 77).
# Usage: slurm.sh MPCVES MPIEXEC SRC
set -u
mpcves=$(realpath "$1") src=$(realpath "$3")
if [ "${MPCVES_SLURM_TEST:-0}" != 1 ]; then
    echo "skipped: set MPCVES_SLURM_TEST=1 to run SLURM's daemons for this test"; exit 77
fi
for c in slurmctld slurmd munged sbatch scontrol; do
    command -v "$c" > /dev/null || [ -x "/usr/sbin/$c" ] ||
        { echo "skipped: $c is not installed (apt-get install slurm-wlm munge)"; exit 77; }
done
[ "$(id -u)" = 0 ] || { echo "skipped: the daemons need root"; exit 77; }
export PATH=$PATH:/usr/sbin
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d /tmp/mpcves-slurm.XXXXXX)
chmod 755 "$work"
host=$(hostname -s)
export SLURM_CONF=$work/slurm.conf
cat > "$SLURM_CONF" <<EOF
ClusterName=mpcvestest
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmdSpoolDir=$work/spool
StateSaveLocation=$work/state
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldPort=26817
SlurmdPort=26818
JobRequeue=1
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
KillWait=30
MailProg=/bin/true
NodeName=$host CPUs=$(nproc) RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
mkdir -p "$work/spool" "$work/state"
started_munge=0
if ! pgrep -x munged > /dev/null; then
    mkdir -p /run/munge && chown munge:munge /run/munge 2> /dev/null
    su -s /bin/sh munge -c /usr/sbin/munged || { echo "skipped: munged does not start"; exit 77; }
    started_munge=1
fi
cleanup() {
    scancel --quiet -u root 2> /dev/null
    for p in slurmd slurmctld; do [ -f "$work/$p.pid" ] && kill "$(cat "$work/$p.pid")" 2> /dev/null; done
    sleep 1
    [ $started_munge = 1 ] && pkill -x munged
    rm -rf "$work"
}
trap cleanup EXIT
slurmctld -f "$SLURM_CONF" && slurmd -f "$SLURM_CONF" || { echo "FAIL: the daemons do not start"; exit 1; }
for _ in $(seq 1 30); do sinfo -h -o %T 2> /dev/null | grep -q idle && break; sleep 1; done
sinfo -h -o %T | grep -q idle || { echo "FAIL: the node is not idle"; cat "$work/slurmd.log"; exit 1; }
cd "$work"
passes=0 fails=0
ok() { echo "ok:   $*"; passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
state() { scontrol show job "$1" 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | sort -u | tr '\n' ' '; }
# wait until no job of the user is left (or the seconds run out)
drain() { for _ in $(seq 1 "$1"); do [ -z "$(squeue -h -u root)" ] && return 0; sleep 1; done; return 1; }
cp "$src/input/vesicle_demo.ini" demo.ini
sweep() { # NAME LAUNCHER STEPS: a sweep of two points and their reference
    printf '[sweep]\nbase = demo.ini\nranks = 1\ntime_limit = 0.2\nreference = true\nreference_error = 0.3\nlauncher = %s\n[vary]\nrun.steps run.sample_every = %s 100\nvesicle.viscosity_contrast = 1, 2\n' \
        "$2" "$3" > "$1.sweep"
    "$mpcves" sweep "$1.sweep" -o "$1" > /dev/null
}

# 1. references, then the points
sweep ok "mpirun --bind-to none" 400
./ok/submit.sh > ok.txt 2>&1
drain 120
if [ -f ok/refs/r00.done ] && [ -f ok/p0000/done ] && [ -f ok/p0001/done ] &&
   [ "$(grep -c "finished$" ok/logs/point-*.out | awk -F: '{ s += $2 } END { print s }')" = 2 ]; then
    ok "submit.sh: the reference, then both points finished"
else
    bad "submit.sh"; cat ok.txt ok/logs/* 2> /dev/null | tail -20
fi

# 2. a launcher that cannot start Open MPI: the hint, and the points cancelled
sweep nopmi "srun" 400
./nopmi/submit.sh > nopmi.txt 2>&1
points=$(sed -n 's/^Submitted batch job //p' nopmi.txt)
drain 90
if grep -q "hint: the launcher 'srun' could not start the MPI ranks" nopmi/logs/ref-*.out &&
   [ ! -f nopmi/p0000/done ] && [ -z "$(squeue -h -u root)" ] && state "$points" | grep -q CANCELLED; then
    ok "a reference that cannot start: the PMI hint, and the points cancelled (not pending)"
else
    bad "failed reference (points: $(state "$points"))"; cat nopmi/logs/* 2> /dev/null | tail -10
fi

# 3. SIGUSR1 to a running task's steps and shell: checkpoint, requeue, continue, finish
sweep sig "mpirun --bind-to none" 60000
./sig/submit.sh > sig.txt 2>&1
points=$(sed -n 's/^Submitted batch job //p' sig.txt)
for _ in $(seq 1 120); do grep -q "^step " sig/p0000/run.log 2> /dev/null && break; sleep 1; done
sleep 3
scancel --full --signal=USR1 "${points}_0"
drain 400
log=sig/p0000/run.log
if grep -q "^stopped at step .*SIGUSR1" $log && grep -q "^restarted from out.ckpt.h5 at step" $log &&
   [ -f sig/p0000/done ] && [ -f sig/p0001/done ]; then
    ok "SIGUSR1 (scancel --full): stopped with a checkpoint, requeued, continued and finished"
else
    bad "SIGUSR1 and requeue"; grep -h "stopped\|restarted\|error" $log sig/logs/point-*_0.out | head
fi
echo "slurm: $passes passed, $fails failed"
[ $fails -eq 0 ]
