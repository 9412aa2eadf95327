#!/usr/bin/env bash
# After kappa164.sh: puts the finished kappa = 164.5 points of piece (d) into the campaign's CSV
# (merge_kappa164.py), draws the campaign's figures and the strip-against-wall figure again from it,
# and replaces the two tables generated from it: the points table in docs/results.md (table.py) and
# the strip-against-wall table in docs/stresslet.md (strip_vs_wall.py). It prints strip_vs_wall.py's
# summary lines: the counts and means the docs quote in their text are then updated by hand.
# Points still running are read as they stand (HDF5 file locking off) and stay "running" in the CSV.
# usage: docs/data/campaign/update_kappa164.sh [DIR]   (default /work/runs/campaign, as kappa164.sh)
set -eu
src=$(cd "$(dirname "$0")/../../.." && pwd)
dir=${1:-/work/runs/campaign}
py=/usr/bin/python3
[ -f "$dir/kappa164/points.tsv" ] || { echo "update_kappa164.sh: no sweep at $dir/kappa164 (run kappa164.sh first)" >&2; exit 2; }
export HDF5_USE_FILE_LOCKING=FALSE
here=$src/docs/data/campaign
csv=$src/docs/data/campaign_sweep.csv
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$py" "$src/tools/sweep.py" "$dir/kappa164" --csv "$tmp/kappa164.csv" -o "$tmp/figures" > /dev/null
"$py" "$here/merge_kappa164.py" "$tmp/kappa164.csv" "$csv"
"$py" "$src/tools/sweep.py" "$csv" -o "$src/docs/img/campaign" --strip-only > /dev/null
"$py" "$here/strip_vs_wall.py" "$csv" --plot "$src/docs/img/campaign/strip_vs_wall.png" > "$tmp/strip_vs_wall.txt"
"$py" "$here/table.py" "$csv" > "$tmp/points.md"
grep '^|' "$tmp/strip_vs_wall.txt" > "$tmp/strip_vs_wall.md"
# replace_table FILE HEADER NEW: the markdown table whose first line starts with HEADER becomes NEW
replace_table() {
    "$py" - "$@" <<'EOF'
import sys
path, header, new = sys.argv[1:]
lines = open(path).read().split("\n")
starts = [i for i, l in enumerate(lines) if l.startswith(header)]
if len(starts) != 1:
    raise SystemExit("update_kappa164.sh: %d tables in %s start with %r, expected 1" % (len(starts), path, header))
end = starts[0]
while end < len(lines) and lines[end].startswith("|"):
    end += 1
lines[starts[0]:end] = open(new).read().rstrip("\n").split("\n")
open(path, "w").write("\n".join(lines))
EOF
}
replace_table "$src/docs/results.md" "| point | status |" "$tmp/points.md"
replace_table "$src/docs/stresslet.md" "| point | kappa | S* | lambda | eta_out |" "$tmp/strip_vs_wall.md"
grep -v '^|' "$tmp/strip_vs_wall.txt" | grep .
