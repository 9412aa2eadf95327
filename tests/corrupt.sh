#!/usr/bin/env bash
# Checkpoint corruption (issue 13) on 2 ranks, with a vesicle and a fields file: every damaged or
# edited checkpoint is refused by --restart with exit 1 and one line naming the file (never a hang:
# each run has a time limit; never a crash):
#  - truncated at three lengths;
#  - one byte flipped in each dataset (the CRC-32 per block, checkpoint.c): every dataset of the
#    sections run, solvent, rng, membrane, window and fields, and every 10th of the ~100 of series/
#    (kept observables, all written and read by the same two calls; CORRUPT_ALL=1 flips them all);
#  - edited with its checksums recomputed, so that only the meaning of the values can tell
#    (state.c): a NaN velocity, a particle outside the box, species 5, a count of -1, a zeroed
#    random state, a NaN membrane bead.
# The edits need h5py and numpy in Debian's /usr/bin/python3 (or $MPCVES_PYTHON): without them
# those cases print "skipped: ..." and the truncations still run.
# Usage: corrupt.sh MPCVES MPIEXEC
set -u
mpcves=$(realpath "$1") mpiexec=$2
py=${MPCVES_PYTHON-/usr/bin/python3}
here=$(cd "$(dirname "$0")" && pwd)
scene="$here/../input/vesicle_demo.ini"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
passes=0 fails=0
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
F=(--set run.sample_every=100 --set run.fields_every=200)
timeout 120 "$mpiexec" -n 2 "$mpcves" run "$scene" "${F[@]}" --set run.steps=400 -o base.h5 > base.txt 2>&1 ||
    { echo "FAIL: the base run"; cat base.txt; exit 1; }

# refused NAME [PATTERN]: c.ckpt.h5 (prepared by the caller) must be refused with exit 1 and one
# "mpcves:" line naming it (and holding PATTERN)
refused() {
    local name=$1 pattern=${2:-}
    cp base.h5 c.h5
    cp base.fields.h5 c.fields.h5
    timeout -k 5 60 "$mpiexec" -n 2 "$mpcves" run "$scene" "${F[@]}" --set run.steps=800 -o c.h5 \
        --restart c.ckpt.h5 > out.txt 2> err.txt
    local rc=$? lines
    lines=$(grep -c "^mpcves" err.txt)
    if [ $rc -eq 1 ] && [ "$lines" -eq 1 ] && grep -q "^mpcves: error: c.ckpt.h5: .*${pattern}" err.txt; then
        passes=$((passes + 1))
    else
        bad "$name: rc $rc, $lines mpcves lines, want '${pattern}':"; head -5 err.txt
    fi
}

size=$(stat -c %s base.ckpt.h5)
for cut in 3000 $((size / 2)) $((size - 100)); do
    head -c "$cut" base.ckpt.h5 > c.ckpt.h5
    refused "truncated to $cut bytes"
done

if [ -z "$py" ] || ! "$py" -c 'import h5py, numpy' > /dev/null 2>&1; then
    echo "skipped: flipped bytes and edits (h5py or numpy not available in ${py:-no python})"
else
    cat > edit.py <<'PY'
import sys, zlib, h5py, numpy as np
f = h5py.File(sys.argv[1], "r+")
what = sys.argv[2]
def crc(a):
    return zlib.crc32(np.ascontiguousarray(a).tobytes()) & 0xffffffff
def reblock(group, name):
    """recomputes NAME_crc32 the way checkpoint.c writes it"""
    d = f[group][name]
    c = f[group][name + "_crc32"]
    if name + "_counts" in f[group]:
        bounds = np.concatenate([[0], np.cumsum(f[group][name + "_counts"][...])])
        c[...] = [crc(d[bounds[k]:bounds[k + 1]]) for k in range(len(bounds) - 1)]
    elif d.ndim == 2:
        c[...] = [crc(d[k]) for k in range(d.shape[0])]
    else:
        c[...] = [crc(d[...])]
if what == "list":
    f.visititems(lambda n, o: print(n) if isinstance(o, h5py.Dataset) and o.size else None)
elif what == "flip":
    d = f[sys.argv[3]]
    raw = d[...].copy()
    b = raw.view(np.uint8).reshape(-1)
    b[len(b) // 2] ^= 0x10
    d[...] = raw
elif what == "nan_velocity":
    f["solvent/vx"][5] = np.nan; reblock("solvent", "vx")
elif what == "outside":
    f["solvent/x"][7] = 1e3; reblock("solvent", "x")
elif what == "species5":
    f["solvent/species"][3] = 5; reblock("solvent", "species")
elif what == "count_minus_one":
    f["solvent/x_counts"][0] = -1
elif what == "zero_rng":
    f["rng/local"][0, :] = 0; reblock("rng", "local")
elif what == "nan_bead":
    f["membrane/y"][2] = np.nan; reblock("membrane", "y")
PY
    datasets=$("$py" edit.py base.ckpt.h5 list 2>/dev/null)
    k=0
    for d in $datasets; do
        k=$((k + 1))
        case $d in series/*) [ "${CORRUPT_ALL:-0}" = 1 ] || [ $((k % 10)) -eq 0 ] || continue ;; esac
        cp base.ckpt.h5 c.ckpt.h5
        "$py" edit.py c.ckpt.h5 flip "$d" || { bad "cannot flip a byte of $d"; continue; }
        refused "flipped byte in $d"
    done
    for e in nan_velocity:non-finite outside:"outside the box" species5:"species this scene has not" \
             count_minus_one:"do not add up" zero_rng:"random generator state" nan_bead:"membrane bead"; do
        cp base.ckpt.h5 c.ckpt.h5
        "$py" edit.py c.ckpt.h5 "${e%%:*}" || { bad "cannot edit: ${e%%:*}"; continue; }
        refused "edited: ${e%%:*}" "${e#*:}"
    done
fi
# the unchanged checkpoint still restarts (so that the refusals above are the edits' doing)
cp base.ckpt.h5 c.ckpt.h5
cp base.h5 c.h5
cp base.fields.h5 c.fields.h5
if timeout 60 "$mpiexec" -n 2 "$mpcves" run "$scene" "${F[@]}" --set run.steps=800 -o c.h5 --restart c.ckpt.h5 > ok.txt 2>&1 &&
   grep -q "restarted from c.ckpt.h5 at step 400" ok.txt; then passes=$((passes + 1)); else bad "the intact checkpoint"; cat ok.txt; fi
echo "corrupt: $passes passed, $fails failed"
[ $fails -eq 0 ]
