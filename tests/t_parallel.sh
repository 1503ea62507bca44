#!/bin/sh
# t_parallel.sh - the GNU parallel line of docs/sweep.md, run for real on a
# tiny grid (N 100, 5 + 20 collisions per particle, the documented 8 points
# in 4 shards): once as documented with this machine as the only "node"
# (-S : keeps the -j 1, -S and --wd of the line), once as the docs'
# one-machine variant (no -S, no --wd, -j 2). Each point must run exactly
# once (one session in its checkpoint), every line of progress be tagged
# with its shard, and the result match a single-process sweep of the same
# grid: the same sweep.tsv and the same collect table but the wall and CPU
# seconds. Installs Debian's parallel with apt-get when it is missing; when
# it cannot, it says why and counts as skipped.
#   usage: sh tests/t_parallel.sh build/roughgas   (from the repo root)
# The last line is "N passed, N failed". About 10 s.
set -u

. "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/.." && pwd)

if ! command -v parallel >/dev/null 2>&1; then
    if [ "$(id -u)" -eq 0 ]; then
        echo "t_parallel: installing parallel (apt-get)"
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq parallel >/dev/null 2>&1 ||
            { apt-get update -qq >/dev/null 2>&1 &&
              DEBIAN_FRONTEND=noninteractive apt-get install -y -qq parallel >/dev/null 2>&1; }
    fi
    if ! command -v parallel >/dev/null 2>&1; then
        skip "parallel" "GNU parallel is not installed and cannot be (apt-get install parallel, as root)"
        finish
        exit 0
    fi
fi
# GNU parallel, not moreutils' parallel of the same name
parallel --version 2>/dev/null | grep -q "GNU parallel" || {
    skip "parallel" "$(command -v parallel) is not GNU parallel"
    finish
    exit 0
}

make_tmp parallel
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM
# parallel keeps state in ~/.parallel: a home of its own
export HOME="$T/home"
mkdir -p "$HOME"

# docs/sweep.md: the indented block under "### GNU parallel", on one line
awk '/^### GNU parallel/ { f = 1; next } f && /^    / { print substr($0, 5); g = 1; next }
     f && g { exit }' "$ROOT/docs/sweep.md" | sed 's/\\$//' | tr '\n' ' ' >"$T/doc.line"
line=$(cat "$T/doc.line")
why=""
for w in "parallel " " -S " " --wd " " --tag" "sweep " "--shard {}/4" "::: 1 2 3 4" \
    "--N 8000" "--collisions 2000" "--out runs/grid" "./build/roughgas"; do
    case $line in *"$w"*) ;; *) why="$why '$w'" ;; esac
done
report "docs/sweep.md has the GNU parallel line of sweep --shard" \
    "$([ -z "$why" ] || echo "no$why in: $line")"
[ -z "$why" ] || { finish; exit 1; }
# the tiny grid
tiny() {
    sed -e "s|\./build/roughgas|$BIN|" -e 's|--N 8000|--N 100|' \
        -e 's|--collisions 2000|--warmup 5 --collisions 20|' -e "s|runs/grid|$1|"
}
# as documented, this machine as the only node (":" is the local one)
DOC=$(echo "$line" | tiny runs/grid | sed -e 's|-S [^ ]*|-S :|' -e "s|--wd [^ ]*|--wd $T/wd|")
# the docs' one-machine variant
ONE=$(echo "$line" | tiny "$T/one" | sed -e 's|-S [^ ]* ||' -e 's|--wd [^ ]* ||' -e 's|-j 1|-j 2|')
# one process: the same sweep without --shard
SINGLE=$(echo "$line" | tiny "$T/single" | sed -e 's|.*sweep |sweep |' -e 's| --shard [^ ]*||' -e 's| :::.*||')

mkdir -p "$T/wd"
cd "$T" || exit 1
# shellcheck disable=SC2086
"$BIN" $SINGLE --quiet >"$T/single.log" 2>&1
report "the single-process sweep exits 0" "$([ $? -eq 0 ] || errtext "$T/single.log")"

check() { # LABEL DIR LOG RC
    label=$1
    dir=$2
    log=$3
    report "$label: exits 0" "$([ "$4" -eq 0 ] || echo "exit $4")" ": $(errtext "$log")"
    n=$(ls "$dir"/*/summary.json 2>/dev/null | wc -l)
    report "$label: 8 complete points" "$([ "$n" -eq 8 ] || echo "$n")"
    bad=""
    for ck in "$dir"/*/.checkpoint; do
        [ "$(od -An -t u8 -j 48 -N 8 "$ck" 2>/dev/null | tr -d ' ')" = 1 ] ||
            bad="$bad $(basename "$(dirname "$ck")")"
    done
    report "$label: each point ran once (one session in each checkpoint)" "$bad"
    untag=$(grep -v -E '^[1-4]	' "$log" | head -n 3 | tr '\n' '|')
    shards=$(grep -c -E '^[1-4]	roughgas sweep: finished' "$log")
    report "$label: every line tagged with its shard, each of the 4 finished" \
        "$([ -z "$untag" ] && [ "$shards" -eq 4 ] || echo "untagged '$untag', $shards finished")"
    report "$label: sweep.tsv as the single sweep's" "$(cmp "$dir/sweep.tsv" "$T/single/sweep.tsv" 2>&1)"
    "$BIN" collect "$dir" 2>/dev/null | untimed >"$T/a.tsv"
    "$BIN" collect "$T/single" 2>/dev/null | untimed >"$T/b.tsv"
    report "$label: the collect table as the single sweep's (but wall and CPU seconds)" \
        "$([ "$(nlines "$T/a.tsv")" -eq 9 ] && cmp "$T/a.tsv" "$T/b.tsv" 2>&1 ||
            echo "$(nlines "$T/a.tsv") lines; $(cmp "$T/a.tsv" "$T/b.tsv" 2>&1)")"
}
untimed() { # a TSV table without its wall and CPU seconds
    awk -F '\t' 'NR == 1 { for (i = 1; i <= NF; i++) drop[i] = ($i ~ /^(wall|cpu)_seconds$/) }
        { s = ""; for (i = 1; i <= NF; i++) if (!drop[i]) s = s $i "\t"; print s }'
}

# shellcheck disable=SC2086
timeout 600 sh -c "$DOC" </dev/null >"$T/doc.log" 2>&1
check "as documented (-j 1 -S : --wd)" "$T/wd/runs/grid" "$T/doc.log" $?
# shellcheck disable=SC2086
timeout 600 sh -c "$ONE" </dev/null >"$T/one.log" 2>&1
check "one machine (-j 2)" "$T/one" "$T/one.log" $?

finish
