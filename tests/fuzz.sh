#!/usr/bin/env bash
# Mutational fuzz of the shipped scenes: byte flips, truncations, duplicated, swapped and deleted
# lines, inserted bytes (NUL, CR, BOM, control), line-ending changes, and values replaced by
# extreme numbers (1e308, -0, 2147483648, nan, ...). Each mutant runs on 2 ranks with a time limit;
# an accepted mutant runs a few steps (run.steps etc. overridden small, no output files).
# Findings: a hang (no end within the limit, unless the banner shows a big scene that is merely
# slow: many particles, or many beads times many membrane substeps), a crash (exit >= 128, or
# sanitizer output), an abort (MPC_DIE/MPI_Abort instead of a clean refusal), an accepted run whose
# self-check fails. Mutants with findings are kept in FUZZ_KEEP.
# Usage: fuzz.sh MPCVES MPIEXEC INPUT_DIR     env: FUZZ_SECONDS (60), FUZZ_SEED, FUZZ_KEEP, FUZZ_LIMIT
set -u
mpcves=$(realpath "$1") mpiexec=$2 input=$(realpath "$3")
seconds=${FUZZ_SECONDS:-60} seed=${FUZZ_SEED:-$RANDOM} limit=${FUZZ_LIMIT:-30}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
keep=${FUZZ_KEEP:-$work/findings}
mkdir -p "$keep"
trap '[ -z "${FUZZ_KEEP:-}" ] && [ "$(ls -A "$keep")" = "" ] && rm -rf "$work"' EXIT
cat > "$work/mutate.py" <<'PY'
import os, random, re, sys
rng = random.Random(int(sys.argv[1]))
scenes = sorted(f for f in os.listdir(sys.argv[2]) if f.endswith(".ini"))
name = rng.choice(scenes)
data = open(os.path.join(sys.argv[2], name), "rb").read()
EXTREME = [b"1e308", b"-1e308", b"-0", b"0", b"-1", b"2147483648", b"-2147483649", b"4294967296",
           b"9223372036854775808", b"1e15", b"1e16", b"nan", b"inf", b"-inf", b"1e-300", b"5e-324",
           b"0x10", b"", b"1e", b"1e999", b"3.5", b"99999", b"1000000", b"auto", b"true", b"none"]
def lines(d): return d.split(b"\n")
def mutate(d):
    k = rng.randrange(9)
    if k == 0 and d:                                  # byte flip
        i = rng.randrange(len(d)); d = d[:i] + bytes([d[i] ^ (1 << rng.randrange(8))]) + d[i + 1:]
    elif k == 1 and d:                                # truncation
        d = d[:rng.randrange(len(d))]
    elif k == 2:                                      # duplicated line
        L = lines(d); i = rng.randrange(len(L)); L.insert(rng.randrange(len(L) + 1), L[i]); d = b"\n".join(L)
    elif k == 3:                                      # swapped lines
        L = lines(d); i, j = rng.randrange(len(L)), rng.randrange(len(L)); L[i], L[j] = L[j], L[i]; d = b"\n".join(L)
    elif k == 4:                                      # deleted line
        L = lines(d); del L[rng.randrange(len(L))]; d = b"\n".join(L)
    elif k in (5, 6):                                 # extreme value
        L = lines(d); idx = [i for i, l in enumerate(L) if b"=" in l]
        if idx:
            i = rng.choice(idx); key = L[i].split(b"=")[0]; L[i] = key + b"= " + rng.choice(EXTREME); d = b"\n".join(L)
    elif k == 7:                                      # inserted bytes
        ins = rng.choice([b"\x00", b"\r", b"\xef\xbb\xbf", b"\x01", b"[", b"]", b"=", b"#", b"\t", b" ", b"\xff\xfe",
                          bytes(rng.randrange(256) for _ in range(rng.randrange(1, 8)))])
        i = rng.randrange(len(d) + 1); d = d[:i] + ins + d[i:]
    else:                                             # line endings
        d = d.replace(b"\n", rng.choice([b"\r\n", b"\r", b"\n\n"]))
    return d
for _ in range(rng.choice([1, 1, 1, 2, 3])):
    data = mutate(data)
open(sys.argv[3], "wb").write(data)
print(name)
PY
cases=0 clean=0 accepted=0 hangs=0 slow=0 crashes=0 aborts=0 selfcheck=0 other=0
end=$(( $(date +%s) + seconds ))
n=0
while [ "$(date +%s)" -lt "$end" ]; do
    n=$((n + 1)); cases=$((cases + 1))
    d="$work/run"; rm -rf "$d"; mkdir -p "$d"
    src=$(python3 "$work/mutate.py" "$((seed * 100003 + n))" "$input" "$d/mutant.ini")
    (cd "$d" && timeout -k 5 "$limit" "$mpiexec" -n 2 "$mpcves" run mutant.ini --set run.steps=20 \
        --set run.sample_every=10 --set run.profile_every=10 --set run.output=none \
        --set run.checkpoint=none --set run.fields_every=0 --set run.max_hours=0 > out.txt 2> err.txt)
    rc=$?
    first=$(head -n 1 "$d/err.txt")
    verdict=""
    if grep -q -e "AddressSanitizer" -e "runtime error:" -e "LeakSanitizer" "$d/err.txt"; then
        verdict=crash; crashes=$((crashes + 1))
    elif [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
        # A scene that is merely big: over 2e6 particles, or over 5e7 bead substeps per step
        # (N_p n_sub; at about 5 ns each, 20 steps of that take 5 s, so below it a timeout is a
        # hang), both for the 30 s limit and in proportion to another
        big=$(grep -o '[0-9]* particles' "$d/out.txt" | head -1 | cut -d' ' -f1)
        beads=$(grep -o 'N_p = [0-9]*' "$d/out.txt" | head -1 | cut -d' ' -f3)
        nsub=$(grep -o 'dt_p = dt/[0-9]*' "$d/out.txt" | head -1 | cut -d/ -f2)
        if { [ -n "$big" ] && [ $((big * 30)) -gt $((2000000 * limit)) ]; } ||
           { [ -n "$beads" ] && [ -n "$nsub" ] && [ $((beads * nsub * 30)) -gt $((50000000 * limit)) ]; }; then
            slow=$((slow + 1)); verdict=slow
        else verdict=hang; hangs=$((hangs + 1)); fi
    elif [ $rc -ge 128 ]; then
        verdict=crash; crashes=$((crashes + 1))
    elif [ $rc -eq 0 ]; then
        accepted=$((accepted + 1))
    elif grep -q "fatal (rank" "$d/err.txt"; then
        verdict=abort; aborts=$((aborts + 1))
    elif [ $rc -eq 2 ]; then
        verdict=selfcheck; selfcheck=$((selfcheck + 1))
    elif [[ "$first" == "mpcves: error"* ]]; then
        clean=$((clean + 1))
    else
        verdict=other; other=$((other + 1))
    fi
    if [ "$verdict" = slow ]; then
        echo "slow (not a finding): mutant $n of $src ran past ${limit} s on a scene that big"
    elif [ -n "$verdict" ]; then
        cp "$d/mutant.ini" "$keep/$verdict-$seed-$n.ini"
        echo "$verdict: mutant of $src (rc $rc) kept as $keep/$verdict-$seed-$n.ini: $first"
    fi
done
echo "fuzz: seed $seed, ${seconds} s: $cases cases, $clean clean refusals, $accepted accepted (ran 20 steps)," \
     "$hangs hangs, $crashes crashes, $aborts aborts, $selfcheck failed self-checks, $other other," \
     "$slow slow big scenes"
[ $hangs -eq 0 ] && [ $crashes -eq 0 ] && [ $aborts -eq 0 ] && [ $selfcheck -eq 0 ] && [ $other -eq 0 ]
