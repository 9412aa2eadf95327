#!/usr/bin/env bash
# One results path: every line of a run's summary (between "summary over" and "self-check") is an
# observable's line of the registry, and every observable with a summary label that the scene
# measures has its line. The registry is read from `mpcves observables` (its summary and "written
# when" columns); a Couette, a Poiseuille and a vesicle scene are run on one rank. The notes under
# a line start with "(", the vesicle's facts line with "vesicle:" (the coupling's counts, no mean).
# A line derived from other means (the bulk-slope viscosity) has an error bar exactly when they do.
# Usage: summary_lines.sh MPCVES MPIEXEC SOURCE_DIR
set -u
mpcves=$1 mpiexec=$2 src=$3
. "$(dirname "$0")/lib.sh"

# "label<TAB>when" for every entry with a summary label
"$mpcves" observables | awk -F' [|] ' 'NR > 2 && $8 != "-" && $8 != "kept" { print $8 "\t" $5 }' > labels.tsv
[ "$(wc -l < labels.tsv)" -ge 10 ] || bad "the registry lists $(wc -l < labels.tsv) summary labels"

# from_registry LINE: whether LINE starts with a label of labels.tsv
from_registry() {
    local label
    while IFS=$'\t' read -r label _; do
        [ "${1#"$label"}" != "$1" ] && return 0
    done < labels.tsv
    return 1
}

# summarize NAME RUN ARGS: runs the scene on one rank; NAME.summary gets its summary's lines
summarize() {
    local name=$1
    shift
    if ! timeout 300 "$mpiexec" -n 1 "$mpcves" run "$@" > "$name.txt" 2>&1; then
        bad "$name: the run failed"; tail -5 "$name.txt"; return 1
    fi
    sed -n '/^summary over/,/^self-check/p' "$name.txt" | sed '1d;$d' | sed 's/^ *//' > "$name.summary"
}

# check NAME FEATURES... -- RUN ARGS: FEATURES are the "written when" values the scene has
check() {
    local name=$1 line label when missing=0 stray=0
    shift
    local features=()
    while [ "$1" != "--" ]; do features+=("$1"); shift; done
    shift
    summarize "$name" "$@" || return
    cp "$name.summary" lines.txt
    while IFS= read -r line; do
        case $line in "("*|"vesicle:"*|"strip box:"*|"strip contour:"*) continue ;; esac
        from_registry "$line" && continue
        echo "  not from the registry: $line"; stray=$((stray + 1))
    done < lines.txt
    while IFS=$'\t' read -r label when; do
        for f in "${features[@]}"; do
            if [ "$when" = "$f" ] && ! grep -qF -- "$label" lines.txt; then
                echo "  no line for: $label ($when)"; missing=$((missing + 1))
            fi
        done
    done < labels.tsv
    if [ $stray = 0 ] && [ $missing = 0 ] && [ -s lines.txt ]; then
        ok "$name: $(wc -l < lines.txt) summary lines, all from the registry, none missing"
    else
        bad "$name: $stray lines not from the registry, $missing labels without a line"
    fi
}

check couette always "walls in motion" walls -- "$src/input/demo.ini" --set run.steps=2000 \
    --set run.output=none
check poiseuille always walls "body force" -- "$src/input/demo.ini" --set run.steps=2000 \
    --set walls.velocity=0 --set solvent.body_force=0.001 --set run.output=none
check vesicle always "walls in motion" walls vesicle -- "$src/input/vesicle_demo.ini" \
    --set run.steps=2000 --set run.output=none
# the demo vesicle (R0 = 3) has viscous stress / pressure gamma_dot* kappa/(kT R0) / (n R0^2) =
# 6.58 / 90 = 0.073, above 0.05: the banner and a note under the strip's line say so; at n = 20,
# 0.037, neither
if grep -qx "  viscous stress / pressure eta_out gamma_dot / (n kT) = 0.0731: the flow compresses the solvent near the vesicle (the summary says what it does to eta_I)" vesicle.txt &&
   grep -A2 "^<eta_I> (strip)" vesicle.summary | grep -q "^(but the flow's viscous stress is 0.0731 of the pressure" &&
   timeout 300 "$mpiexec" -n 1 "$mpcves" run "$src/input/vesicle_demo.ini" --set run.steps=2000 \
       --set run.output=none --set solvent.density=20 > dense.txt 2>&1 &&
   grep -qx "  viscous stress / pressure eta_out gamma_dot / (n kT) = 0.0366" dense.txt &&
   ! grep -q "compresses" dense.txt; then
    ok "viscous stress / pressure: 0.073 with the banner's and the strip's notes, 0.037 (n = 20) without"
else
    bad "viscous stress / pressure notes"; grep -h "pressure\|compresses" vesicle.txt dense.txt
fi
# derived NAME with|without DERIVED INPUTS... -- RUN ARGS: a line derived from others' means (a
# ratio of means) has an error bar exactly when every line it comes from has one; the run is long
# enough for them (with) or too short (without), so that both cases are seen
derived() {
    local name=$1 expect=$2 label=$3 inputs=() have=1 line
    shift 3
    while [ "$1" != "--" ]; do inputs+=("$1"); shift; done
    shift
    summarize "$name" "$@" || return
    for l in "${inputs[@]}"; do
        grep -qF -- "$l" "$name.summary" || { bad "$name: no line for $l"; return; }
        grep -F -- "$l" "$name.summary" | grep -q -- " +- " || have=0
    done
    line=$(grep -F -- "$label" "$name.summary")
    if [ "$expect" = with ] && [ $have = 0 ]; then bad "$name: its inputs have no error bars; lengthen the run"
    elif [ "$expect" = without ] && [ $have = 1 ]; then bad "$name: its inputs have error bars; shorten the run"
    elif [ -z "$line" ]; then bad "$name: no line for $label"
    elif [ $have = 1 ] && [ "${line#*" +- "}" = "$line" ]; then bad "$name: its inputs have error bars, it has none: $line"
    elif [ $have = 0 ] && [ "${line#*"too short"}" = "$line" ]; then bad "$name: an input has no error bar, it has one: $line"
    else ok "$name: $label has an error bar exactly when its inputs do ($([ $have = 1 ] && echo with || echo without))"
    fi
}
bulk="viscosity (wall stress / bulk slope) eta"
derived bulk_long with "$bulk" "viscosity (wall stress)  eta" "profile slope" -- "$src/input/demo.ini" \
    --set run.steps=20000 --set run.output=none
derived bulk_short without "$bulk" "viscosity (wall stress)  eta" "profile slope" -- "$src/input/demo.ini" \
    --set run.steps=2000 --set run.output=none
exit $((fails > 0))
