/* sweep_scripts.c — see sweep_scripts.h. */
#include "sweep_scripts.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "textfile.h"

/* What Open MPI prints when a srun without its PMI plugin starts it, and the scripts' hint then
 * (a shell string: $* the launcher). */
#define SWEEP_PMI_FAILURE "direct launched using|PMI support|PMIX ERROR|PMIx_Init"
#define SWEEP_PMI_HINT "the launcher '$*' could not start the MPI ranks; under SLURM without " \
                       "MpiDefault=pmix set [sweep] launcher = srun --mpi=pmix (or MPCVES_LAUNCH)"
/* SLURM's SIGUSR1 comes this many seconds before --time, at most: after run.max_hours, which
 * stops the points first (time_limit less a quarter of it, at most 10 minutes), so it is the
 * second line (and the only one of a reference run). */
#define SWEEP_SIGNAL_LEAD 300

/* path joined: a/b (fails when too long). */
static int join(char *out, size_t len, const char *a, const char *b)
{
    int n = snprintf(out, len, "%s/%s", a, b);
    return n < 0 || (size_t)n >= len ? -1 : 0;
}

static void format_hms(double hours, char *buf, size_t len)
{
    long minutes = (long)ceil(hours * 60 - 1e-9);
    snprintf(buf, len, "%ld:%02ld:00", minutes / 60, minutes % 60);
}

/* s as one shell word in single quotes (a ' as '\''): nothing in it is expanded or run. */
static void text_quoted(mpc_text *t, const char *s)
{
    text_add(t, "'");
    for (; *s; s++)
        text_add(t, *s == '\'' ? "'\\''" : "%c", *s);
    text_add(t, "'");
}

/* The shell functions of a claim on the file $claimfile, one runner per point or reference, as
 * the ensemble claims a point (sweep_scripts.h): a claim whose process is gone from this host, or that an
 * earlier run of this SLURM job left (a requeue), is stale and taken over. */
#define CLAIM_FUNCTIONS \
    "me=\"$(basename \"$0\") on $(hostname), pid $$${SLURM_JOB_ID:+, slurm job $SLURM_JOB_ID restart ${SLURM_RESTART_COUNT:-0}}\"\n" \
    "claim() { (set -o noclobber; printf '%s\\n' \"$me\" > \"$claimfile\") 2> /dev/null; }\n" \
    "stale() {\n" \
    "    if [ -n \"${SLURM_JOB_ID:-}\" ] && [[ $1 =~ ,\\ slurm\\ job\\ ([^ ]+)\\ restart\\ ([0-9]+) ]] &&\n" \
    "       [ \"${BASH_REMATCH[1]}\" = \"$SLURM_JOB_ID\" ] && [ \"${BASH_REMATCH[2]}\" != \"${SLURM_RESTART_COUNT:-0}\" ]; then\n" \
    "        return 0\n" \
    "    fi\n" \
    "    [[ $1 =~ \\ on\\ ([^,]*),\\ pid\\ ([0-9]+) ]] && [ \"${BASH_REMATCH[1]}\" = \"$(hostname)\" ] &&\n" \
    "        [ -d /proc/self ] || return 1\n" \
    "    # gone, or a zombie (a rank killed by MPI_Abort, not reaped yet)\n" \
    "    [ ! -d \"/proc/${BASH_REMATCH[2]}\" ] || [[ $(cat \"/proc/${BASH_REMATCH[2]}/stat\" 2> /dev/null) =~ \\)\\ Z ]]\n" \
    "}\n" \
    "# One takeover at a time, under a lock (mkdir is atomic): the claim must still be the one that\n" \
    "# was read. The lock is held for two commands; one that a killed runner left is cleared after a\n" \
    "# minute.\n" \
    "take_stale() {\n" \
    "    if ! mkdir \"$claimfile.takeover\" 2> /dev/null; then\n" \
    "        [ -n \"$(find \"$claimfile.takeover\" -maxdepth 0 -mmin +1 2> /dev/null)\" ] &&\n" \
    "            rmdir \"$claimfile.takeover\" 2> /dev/null && mkdir \"$claimfile.takeover\" 2> /dev/null || return 1\n" \
    "    fi\n" \
    "    local taken=1\n" \
    "    if [ \"$(head -n 1 \"$claimfile\" 2> /dev/null)\" = \"$1\" ]; then rm -f \"$claimfile\"; claim && taken=0; fi\n" \
    "    rmdir \"$claimfile.takeover\"\n" \
    "    return $taken\n" \
    "}\n" \
    "take_claim() { # $1 names the point or reference, $2 what its holder does: exit 73 if one holds it\n" \
    "    if ! claim; then\n" \
    "        old=$(head -n 1 \"$claimfile\" 2> /dev/null)\n" \
    "        if stale \"$old\" && take_stale \"$old\"; then\n" \
    "            echo \"$1: took over the stale claim '$old' (its process is gone)\"\n" \
    "        else\n" \
    "            echo \"$1: $2 by $old; it runs there (if that job is gone, remove $PWD/$claimfile)\" >&2\n" \
    "            exit 73\n" \
    "        fi\n" \
    "    fi\n" \
    "    trap 'rm -f \"$claimfile\"' EXIT\n" \
    "}\n"

/* The start of run_point.sh and run_ref.sh: the usage comment, the program, and the ID's entry of
 * TSV (column 2) in $VAR, which must match the pattern (a name inside the sweep directory); what
 * names the entries in messages. */
static void script_head(mpc_text *t, const char *usage, const char *mpcves, const char *script,
                        const char *what, const char *tsv, const char *var, const char *pattern)
{
    text_add(t, "#!/usr/bin/env bash\n# %s\n# Written by mpcves sweep.\nset -u\n"
                "here=$(CDPATH='' cd -- \"$(dirname -- \"${BASH_SOURCE[0]}\")\" > /dev/null && pwd)\n"
                "# the program's path, single-quoted: nothing in it is expanded\n"
                "# shellcheck disable=SC2016\nprogram=", usage);
    text_quoted(t, mpcves);
    text_add(t, "\nMPCVES=${MPCVES:-$program}\n"
                "if [ $# -lt 1 ]; then echo \"usage: $0 ID [LAUNCHER...]\" >&2; exit 2; fi\n"
                "id=$1\nshift\n"
                "%s=$(awk -F'\\t' -v id=\"$id\" 'NR > 1 && $1 == id { print $2 }' \"$here/%s\")\n"
                "if [ -z \"$%s\" ]; then echo \"%s: no %s $id in $here/%s\" >&2; exit 2; fi\n"
                "if ! [[ $%s =~ %s ]]; then\n"
                "    echo \"%s: $here/%s: %s $id names '$%s', not a name inside the sweep; write the "
                "directory again with mpcves sweep\" >&2\n    exit 2\nfi\n",
             var, tsv, var, script, what, tsv, var, pattern, script, tsv, what, var);
}

/* run_point.sh: the claim the ensemble takes too (the markers above), then one leg of the point. */
static void point_script(mpc_text *t, const char *mpcves)
{
    script_head(t, "run_point.sh ID [LAUNCHER...]: runs point ID of points.tsv in its directory with\n"
                   "# LAUNCHER (srun; mpirun -n 8; nothing for one process): its first leg, or the next one from\n"
                   "# its checkpoint. Exit status: 0 finished (marker 'done'), 75 stopped with a checkpoint to\n"
                   "# continue from (a signal or run.max_hours), 73 another runner holds the point's claim,\n"
                   "# other: failed (marker 'failed' says why).",
                mpcves, "run_point.sh", "point", "points.tsv", "dir", "^p[0-9]+$");
    text_add(t, "%s",
             "cd \"$here/$dir\" || exit 2\n"
             "if [ -f \"" SWEEP_DONE "\" ]; then echo \"point $id ($dir): finished before\"; exit 0; fi\n"
             "claimfile=" SWEEP_CLAIM "\n"
             CLAIM_FUNCTIONS
             "take_claim \"point $id ($dir)\" \"claimed\"\n"
             "# a runner that finished it may have let go of its claim just before this one took it\n"
             "if [ -f \"" SWEEP_DONE "\" ]; then echo \"point $id ($dir): finished before\"; exit 0; fi\n"
             "sets=()\n"
             "# (a last line without its newline counts too)\n"
             "while IFS= read -r line || [ -n \"$line\" ]; do [ -n \"$line\" ] && sets+=(--set \"$line\"); done < point.args\n"
             "while IFS= read -r ref || [ -n \"$ref\" ]; do\n"
             "    # auto or a number (a decimal real, as the scene reads it) names no file\n"
             "    [ \"$ref\" = auto ] && continue\n"
             "    [[ $ref =~ ^[+-]?([0-9]+\\.?[0-9]*|\\.[0-9]+)([eE][+-]?[0-9]+)?$ ]] && continue\n"
             "    if [ ! -f \"$ref\" ] && [ -f \"${ref%.h5}.claim\" ]; then\n"
             "        echo \"point $id ($dir): its reference $ref is being measured ($(head -n 1 \"${ref%.h5}.claim\")); run it after that\" >&2\n"
             "        exit 73\n"
             "    fi\n"
             "    if [ ! -f \"$ref\" ]; then\n"
             "        echo \"its reference $ref is missing; run run_ref.sh first\" > " SWEEP_FAILED "\n"
             "        echo \"point $id ($dir): its reference $ref is missing; run $here/run_ref.sh first\" >&2\n"
             "        exit 2\n"
             "    fi\n"
             "done < <(sed -n 's/^vesicle\\.eta_out=//p' point.args)\n"
             "restart=()\n"
             "[ -f out.ckpt.h5 ] && restart=(--restart out.ckpt.h5)\n"
             "first=1\n"
             "[ -f run.log ] && first=$(($(wc -l < run.log) + 1))\n"
             "rm -f " SWEEP_FAILED "\n"
             "\"$@\" \"$MPCVES\" run scene.ini \"${sets[@]}\" ${restart[@]+\"${restart[@]}\"} >> run.log 2>&1\n"
             "rc=$?\n"
             "# a leg that wrote its stop line stopped with a checkpoint, whatever the launcher says\n"
             "# (Open MPI's mpirun exits 1 when it is itself sent the SIGTERM it passes on)\n"
             "# (anywhere in the line: a launcher may tag each line, as mpirun --tag-output and srun --label do)\n"
             "if tail -n +\"$first\" run.log | grep -q '" SWEEP_STOPPED_LINE "'; then\n"
             "    echo \"point $id ($dir): stopped with a checkpoint; run it again to continue\"\n"
             "    exit 75\n"
             "fi\n"
             "if [ $rc -ne 0 ]; then\n"
             "    echo \"exit status $rc; see $dir/run.log\" > " SWEEP_FAILED "\n"
             "    echo \"point $id ($dir): failed with exit status $rc (see $here/$dir/run.log)\" >&2\n"
             "    # Open MPI started by a srun without its PMI plugin: one line on the fix\n"
             "    if [ $# -gt 0 ] && tail -n +\"$first\" run.log | grep -Eq '" SWEEP_PMI_FAILURE "'; then\n"
             "        hint=\"" SWEEP_PMI_HINT "\"\n"
             "        echo \"$hint\" >> " SWEEP_FAILED "\n"
             "        echo \"point $id ($dir): hint: $hint\" >&2\n"
             "    fi\n"
             "    exit $rc\n"
             "fi\n"
             "date '+finished %F %T' > \"" SWEEP_DONE "\"\n"
             "echo \"point $id ($dir): finished\"\n");
}

static void ref_script(mpc_text *t, const sweep_settings *sp, const char *mpcves)
{
    script_head(t, "run_ref.sh ID [LAUNCHER...]: the reference run ID of refs.tsv (mpcves reference: eta_out of\n"
                   "# the points' solvent), in refs/. Exit status 0 when refs/rNN.h5 is written, 75 when a\n"
                   "# signal stopped it with a checkpoint (run it again to continue), 73 when another runner\n"
                   "# measures it (its claim refs/rNN.claim).",
                mpcves, "run_ref.sh", "reference", "refs.tsv", "file", "^r[0-9]+\\.h5$");
    text_add(t, "%s",
             "cd \"$here/refs\" || exit 2\n"
             "stem=${file%.h5}\n"
             "if [ -f \"$stem.done\" ]; then echo \"reference $id ($file): measured before\"; exit 0; fi\n"
             "claimfile=$stem.claim\n"
             CLAIM_FUNCTIONS
             "take_claim \"reference $id ($file)\" \"measured\"\n"
             "if [ -f \"$stem.done\" ]; then echo \"reference $id ($file): measured before\"; exit 0; fi\n"
             "sets=()\n"
             "while IFS= read -r line || [ -n \"$line\" ]; do [ -n \"$line\" ] && sets+=(--set \"$line\"); done < \"$stem.args\"\n");
    if (sp->reference_error > 0) /* [sweep] reference_error */
        text_add(t, "sets+=(--target-error %g)\n", sp->reference_error);
    text_add(t, "%s",
             "first=1\n"
             "[ -f \"$stem.log\" ] && first=$(($(wc -l < \"$stem.log\") + 1))\n"
             "\"$@\" \"$MPCVES\" reference ../scene.ini ${sets[@]+\"${sets[@]}\"} -o \"$file\" >> \"$stem.log\" 2>&1\n"
             "rc=$?\n"
             "# 3: --max-steps ended it above its target error; the file holds the error reached, which\n"
             "# enters the points' error bars\n"
             "if [ $rc -eq 3 ]; then echo \"reference $id ($file): above its target error (see refs/$stem.log)\"; rc=0; fi\n"
             "if [ $rc -eq 75 ]; then echo \"reference $id ($file): stopped with a checkpoint; run it again to continue\"; exit 75; fi\n"
             "if [ $rc -ne 0 ]; then\n"
             "    echo \"reference $id ($file): failed with exit status $rc (see $here/refs/$stem.log)\" >&2\n"
             "    # Open MPI started by a srun without its PMI plugin: one line on the fix\n"
             "    if [ $# -gt 0 ] && tail -n +\"$first\" \"$stem.log\" | grep -Eq '" SWEEP_PMI_FAILURE "'; then\n"
             "        echo \"reference $id ($file): hint: " SWEEP_PMI_HINT "\" >&2\n"
             "    fi\n"
             "    exit $rc\n"
             "fi\n"
             "date '+measured %F %T' > \"$stem.done\"\n"
             "echo \"reference $id ($file): measured\"\n");
}

/* slurm.sh (the points) or refs.slurm: one array task per entry, the same resources per task. The
 * directory's absolute path is written in, so that sbatch may be called from anywhere. */
static void slurm_script(mpc_text *t, const sweep_settings *sp, int refs, int n, const char *hms,
                         const char *absdir)
{
    text_add(t, "#!/bin/bash\n");
    text_add(t, "#SBATCH --job-name=%s\n", refs ? "mpcves-refs" : "mpcves-sweep");
    text_add(t, "#SBATCH --array=0-%d\n", n - 1);
    text_add(t, "#SBATCH --ntasks=%d\n", sp->ranks);
    if (hms[0])
        text_add(t, "#SBATCH --time=%s\n", hms);
    /* an eighth of a short limit, so that the signal does not stop every leg at its start */
    long lead = sp->time_limit > 0 ? (long)fmin(SWEEP_SIGNAL_LEAD, sp->time_limit * 3600 / 8) : SWEEP_SIGNAL_LEAD;
    text_add(t, "#SBATCH --signal=USR1@%ld\n#SBATCH --requeue\n#SBATCH --open-mode=append\n",
             lead > 1 ? lead : 1);
    /* #SBATCH lines take no quotes: a path with other characters relies on the submit directory */
    if (strspn(absdir, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789/._+-") ==
        strlen(absdir))
        text_add(t, "#SBATCH --chdir=%s\n", absdir);
    else
        text_add(t, "# (no --chdir: the sweep's path has characters an #SBATCH line cannot hold; "
                    "submit from the sweep directory, as submit.sh does)\n");
    text_add(t, "#SBATCH --output=logs/%s-%%A_%%a.out\n", refs ? "ref" : "point");
    if (refs)
        text_add(t, "# One task per reference run of refs.tsv (submit.sh submits it before the "
                    "points).\n");
    else
        text_add(t, "# One task per point of points.tsv (submit.sh makes it wait for the references). "
                    "A task\n# whose run stops with a checkpoint (SIGUSR1 300 s before --time, or "
                    "run.max_hours) requeues\n# itself and continues from the checkpoint; a finished "
                    "point ends at once.\n");
    text_add(t, "# MPCVES_LAUNCH (default: [sweep] launcher) starts the ranks, MPCVES the program. Written "
                "by mpcves sweep.\nset -u\n# SLURM sends its USR1 to the job steps (the ranks under srun); one sent to\n"
                "# this shell too (scancel --full, --signal=B:USR1) must not end it: the run stops with its\n"
                "# checkpoint, and this script requeues the task (srun, mpirun and mpcves set their own handlers)\n"
                "trap '' USR1\n# the sweep directory, single-quoted: nothing in it is "
                "expanded\n# shellcheck disable=SC2016\nhere=");
    text_quoted(t, absdir);
    text_add(t, "\nlaunch=(");
    char *words = mpc_strdup(sp->launcher);
    for (char *w = strtok(words, " \t"), *first = w; w; w = strtok(NULL, " \t")) {
        text_add(t, "%s", w == first ? "" : " ");
        text_quoted(t, w);
    }
    free(words);
    text_add(t, ")\n");
    text_add(t, "%s",
             "if [ -n \"${MPCVES_LAUNCH:-}\" ]; then read -r -a launch <<< \"$MPCVES_LAUNCH\"; fi\n"
             "id=${SLURM_ARRAY_TASK_ID:?this is a job array script: submit it with submit.sh or sbatch}\n");
    text_add(t, "if [ ! -f \"$here/%s\" ]; then echo \"%s: $here/%s is missing (was the sweep "
                "directory moved? write it again with mpcves sweep)\" >&2; exit 2; fi\n",
             refs ? "refs.tsv" : "points.tsv", refs ? "refs.slurm" : "slurm.sh",
             refs ? "refs.tsv" : "points.tsv");
    if (refs) {
        text_add(t, "%s", "\"$here/run_ref.sh\" \"$id\" \"${launch[@]}\"\n"
                          "rc=$?\n"
                          "if [ $rc -eq 75 ]; then\n"
                          "    scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\" && exit 0\n"
                          "    echo \"refs.slurm: scontrol requeue failed; run submit.sh again to continue\" >&2\n"
                          "    exit 1\n"
                          "fi\n"
                          "exit $rc\n");
    } else {
        text_add(t, "%s",
                 "\"$here/run_point.sh\" \"$id\" \"${launch[@]}\"\n"
                 "rc=$?\n"
                 "if [ $rc -eq 75 ]; then\n"
                 "    scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\" && exit 0\n"
                 "    echo \"slurm.sh: scontrol requeue failed; run submit.sh again to continue\" >&2\n"
                 "    exit 1\n"
                 "fi\n"
                 "# 73: another runner holds the point; it finishes it\n"
                 "[ $rc -eq 73 ] && exit 0\n"
                 "exit $rc\n");
    }
}

int sweep_write_scripts(const char *dir, const sweep_settings *sp, int npoints, int nrefs,
                        const char *mpcves, char *err, size_t errlen)
{
    char path[PATH_MAX + 64], hms[32] = "", absdir[PATH_MAX];
    if (sp->time_limit > 0)
        format_hms(sp->time_limit, hms, sizeof hms);
    if (!realpath(dir, absdir)) {
        snprintf(err, errlen, "%s: %s", dir, strerror(errno));
        return -1;
    }
    mpc_text t = {0};
    point_script(&t, mpcves);
    if (join(path, sizeof path, dir, "run_point.sh") || text_write(path, t.s, t.len, 1, err, errlen))
        goto fail;
    t.len = 0;
    ref_script(&t, sp, mpcves);
    if (join(path, sizeof path, dir, "run_ref.sh") || text_write(path, t.s, t.len, 1, err, errlen))
        goto fail;
    for (int refs = 0; refs < 2; refs++) {
        if (refs && !nrefs)
            break;
        t.len = 0;
        slurm_script(&t, sp, refs, refs ? nrefs : npoints, hms, absdir);
        if (join(path, sizeof path, dir, refs ? "refs.slurm" : "slurm.sh") ||
            text_write(path, t.s, t.len, 1, err, errlen))
            goto fail;
    }

    t.len = 0;
    text_add(&t, "%s",
             "#!/usr/bin/env bash\n"
             "# Submits the sweep to SLURM: the reference runs not measured yet (refs.slurm), then the job\n"
             "# array of the points (slurm.sh), which waits until every reference has succeeded. Written by\n"
             "# mpcves sweep.\n"
             "set -eu\n"
             "cd \"$(dirname \"$0\")\"\n"
             "mkdir -p logs\n"
             "dependency=()\n");
    if (nrefs)
        text_add(&t, "%s",
                 "missing=0\n"
                 "for a in refs/*.args; do [ -f \"${a%.args}.done\" ] || missing=1; done\n"
                 "if [ $missing -eq 1 ]; then\n"
                 "    refjob=$(sbatch --parsable refs.slurm)\n"
                 "    refjob=${refjob%%;*}\n"
                 "    echo \"references: job $refjob\"\n"
                 "    # a reference that fails cancels the points instead of leaving them pending\n"
                 "    dependency=(--dependency=afterok:\"$refjob\" --kill-on-invalid-dep=yes)\n"
                 "fi\n");
    text_add(&t, "%s", "sbatch ${dependency[@]+\"${dependency[@]}\"} slurm.sh\n");
    if (join(path, sizeof path, dir, "submit.sh") || text_write(path, t.s, t.len, 1, err, errlen))
        goto fail;

    t.len = 0;
    text_add(&t, "#!/usr/bin/env bash\n"
                 "# Runs the whole sweep on this machine: the references, then every point not finished yet,\n"
                 "# each on RANKS ranks started with MPIRUN (defaults: %d, mpirun --bind-to none). Run it again\n"
                 "# to continue the points that stopped. Unbound: Open MPI binds a small job to the first cores,\n"
                 "# so two runners side by side would share them. Written by mpcves sweep.\n"
                 "set -u\n"
                 "here=$(CDPATH='' cd -- \"$(dirname -- \"${BASH_SOURCE[0]}\")\" > /dev/null && pwd)\n"
                 "RANKS=${RANKS:-%d}\n", sp->ranks, sp->ranks);
    text_add(&t, "%s",
             "read -r -a mpirun <<< \"${MPIRUN:-mpirun --bind-to none}\"\n"
             "finished=0 stopped=0 busy=0 failed=0\n"
             "# the lists are read first: mpirun passes its standard input to the ranks\n"
             "mapfile -t refs < <(awk -F'\\t' 'NR > 1 { print $1 }' \"$here/refs.tsv\")\n"
             "mapfile -t points < <(awk -F'\\t' 'NR > 1 { print $1 }' \"$here/points.tsv\")\n"
             "for id in ${refs[@]+\"${refs[@]}\"}; do\n"
             "    \"$here/run_ref.sh\" \"$id\" \"${mpirun[@]}\" -n \"$RANKS\"\n"
             "    case $? in 0 | 73) ;; *) failed=$((failed + 1)) ;; esac # 73: another runner measures it\n"
             "done\n"
             "for id in \"${points[@]}\"; do\n"
             "    \"$here/run_point.sh\" \"$id\" \"${mpirun[@]}\" -n \"$RANKS\"\n"
             "    case $? in\n"
             "    0) finished=$((finished + 1)) ;;\n"
             "    75) stopped=$((stopped + 1)) ;;\n"
             "    73) busy=$((busy + 1)) ;;\n"
             "    *) failed=$((failed + 1)) ;;\n"
             "    esac\n"
             "done\n"
             "echo \"run_all.sh: $finished points finished, $stopped stopped (run again to continue), $busy run by another runner, $failed failed\"\n"
             "[ $failed -eq 0 ]\n");
    if (join(path, sizeof path, dir, "run_all.sh") || text_write(path, t.s, t.len, 1, err, errlen))
        goto fail;
    free(t.s);
    return 0;
fail:
    if (!err[0])
        snprintf(err, errlen, "%s: path too long", dir);
    free(t.s);
    return -1;
}
