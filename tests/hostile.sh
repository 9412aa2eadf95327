#!/usr/bin/env bash
# Hostile-input corpus: every case in tests/hostile/ is a bad scene (NAME.ini) or command line
# (NAME.args, one argument per line; @SCENE@ stands for NAME.ini) with its expected first line of
# stderr (NAME.expect). Each runs through the real binary on 2 ranks in a fresh directory and must
# end within LIMIT seconds, exit non-zero (not by a signal: rc < 124), print exactly the expected
# first line and no other (mpirun's own report of the exit after it aside), and leave every file
# that was there untouched (sha256 before and after).
# NAME.pending marks a case whose right message needs the driver side (sim.c, main.c,
# checkpoint.c); it must still end in time without a crash and without touching a file, and its
# message is reported, not required.
# Usage: hostile.sh MPCVES MPIEXEC [CASE_DIR]     (HOSTILE_UPDATE=1 writes missing .expect files)
set -u
mpcves=$(realpath "$1") mpiexec=$2
dir=$(realpath "${3:-$(dirname "$0")/hostile}")
limit=${HOSTILE_LIMIT:-20}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cases=0 clean=0 hangs=0 crashes=0 touched=0 wrong=0 pending=0 pending_ok=0 slow=0
for ini in "$dir"/*.ini; do
    name=$(basename "$ini" .ini)
    cases=$((cases + 1))
    run="$work/$name"
    mkdir -p "$run"
    cp "$ini" "$run/$name.ini"
    echo "keep me" > "$run/bystander.txt"
    args=(run "$name.ini")
    if [ -f "$dir/$name.args" ]; then
        args=()
        while IFS= read -r a || [ -n "$a" ]; do args+=("${a//@SCENE@/$name.ini}"); done < "$dir/$name.args"
    fi
    before=$(cd "$run" && find . -type f -print0 | sort -z | xargs -0 sha256sum)
    t0=$(date +%s.%N)
    (cd "$run" && timeout -k 5 "$limit" "$mpiexec" -n 2 "$mpcves" "${args[@]}" > stdout.txt 2> stderr.txt)
    rc=$?
    secs=$(echo "$(date +%s.%N) - $t0" | bc)
    after=$(cd "$run" && find . -type f ! -name stdout.txt ! -name stderr.txt -print0 | sort -z | xargs -0 sha256sum)
    first=$(head -n 1 "$run/stderr.txt")
    problem=""
    if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
        problem="hang (no end within ${limit} s)"; hangs=$((hangs + 1))
    elif [ $rc -ge 128 ] || grep -q -e "AddressSanitizer" -e "runtime error:" -e "LeakSanitizer" "$run/stderr.txt"; then
        problem="crash (rc $rc)"; crashes=$((crashes + 1))
    elif [ $rc -eq 0 ]; then
        problem="accepted (rc 0)"
    elif [ "$(awk '/^-----/ { exit } NF { n++ } END { print n + 0 }' "$run/stderr.txt")" -gt 1 ]; then
        problem="more than one line on stderr (before mpirun's own report)"
    fi
    if [ -z "$problem" ] && [ "$before" != "$after" ]; then
        # only new files written by a refused run are allowed to be absent; any change is a finding
        if [ -n "$(diff <(echo "$before") <(echo "$after") | grep '^<')" ]; then
            problem="a pre-existing file changed"; touched=$((touched + 1))
        fi
    fi
    if [ -f "$dir/$name.pending" ]; then
        pending=$((pending + 1))
        if [ -z "$problem" ]; then pending_ok=$((pending_ok + 1)); fi
        echo "pending $name ($(cat "$dir/$name.pending")): ${problem:-rc $rc}: $first"
        continue
    fi
    if [ -z "$problem" ]; then
        if [ ! -f "$dir/$name.expect" ]; then
            if [ "${HOSTILE_UPDATE:-0}" = 1 ]; then
                printf '%s\n' "$first" > "$dir/$name.expect"
                echo "new expect $name: $first"
            else
                problem="no $name.expect"
            fi
        elif [ "$first" != "$(head -n 1 "$dir/$name.expect")" ]; then
            problem="wrong message"; wrong=$((wrong + 1))
        fi
    fi
    if [ -n "$problem" ]; then
        echo "FAIL $name: $problem"
        echo "  got:  $first"
        [ -f "$dir/$name.expect" ] && echo "  want: $(head -n 1 "$dir/$name.expect")"
    else
        clean=$((clean + 1))
        if [ "$(echo "$secs > 5" | bc)" = 1 ]; then slow=$((slow + 1)); echo "slow $name: ${secs} s"; fi
    fi
done
echo "hostile corpus: $cases cases, $clean clean refusals, $hangs hangs, $crashes crashes," \
     "$touched with files changed, $wrong wrong messages, $pending pending on the driver" \
     "($pending_ok of them ending cleanly), $slow slower than 5 s"
[ $((clean + pending)) -eq $cases ] && [ $hangs -eq 0 ] && [ $crashes -eq 0 ] && [ $touched -eq 0 ]
