#!/bin/sh
# cli_sweep.sh - black-box checks of roughgas sweep and roughgas collect.
#   usage: sh tests/cli_sweep.sh build/roughgas   (from the repo root)
# Each check prints "ok   name" or "FAIL name: details"; the last line is
# "N passed, N failed" and the exit status is non-zero if anything failed.
# Everything happens in a temporary directory that is removed at the end.
# The runs are tiny (N 200 to 2000, a few collisions per particle); the
# whole script takes about 10 to 20 s.
# $TINY is split into words on purpose:
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
if ! "$BIN" sweep --help >/dev/null 2>&1; then
    setup_fail "$BIN has no sweep command (src/cli/main.c must dispatch sweep and collect to cli_sweep / cli_collect)"
fi

make_tmp sweep
# background sweeps started here (killed at exit should a check fail)
bg=
cleanup() {
    for p in $bg; do
        kill -s KILL -- "-$p" 2>/dev/null || kill -s KILL "$p" 2>/dev/null
    done
    rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 1' HUP INT TERM


TINY="--N 200 --warmup 2 --collisions 5"

# points DIR: the names of the complete points in DIR, sorted, one a line
points() {
    for p_f in "$1"/*/summary.json; do
        [ -f "$p_f" ] || continue
        p_d=${p_f%/summary.json}
        echo "${p_d##*/}"
    done | sort
}
# started FILE: the names of the points a sweep's stderr says it started,
# resumed or reran, sorted
started() {
    sed -n -E 's/^roughgas sweep: (start|resume|rerun) +([^ ]+).*/\2/p' \
        "$1" | sort
}
# wait_for N GLOB SECONDS: until at least N files match GLOB; 0 or 1
wait_for() {
    w_k=0
    w_max=$(($3 * 20))
    while [ "$w_k" -lt "$w_max" ]; do
        # shellcheck disable=SC2086
        w_n=$(ls -d $2 2>/dev/null | awk 'END { print NR }')
        [ "$w_n" -ge "$1" ] && return 0
        sleep 0.05
        w_k=$((w_k + 1))
    done
    return 1
}

# ------------------------------------------------------------------
# a 2 x 2 grid, then collect

G=$T/grid
rg sweep $TINY --e 0.9,0.7 --beta 0,0.5 --jobs 2 --progress-every 1 \
    --out "$G"
cp "$T/err" "$T/grid.err"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; "
n=$(points "$G" | awk 'END { print NR }')
[ "$n" -eq 4 ] || why="${why}$n complete points, want 4; "
want="N200_e0.7_beta0
N200_e0.7_beta0.5
N200_e0.9_beta0
N200_e0.9_beta0.5"
[ "$(points "$G")" = "$want" ] ||
    why="${why}names $(points "$G" | tr '\n' ' '); "
[ -f "$G/sweep.tsv" ] && [ "$(nlines "$G/sweep.tsv")" -eq 5 ] &&
    [ "$(head -n 1 "$G/sweep.tsv")" = "$(printf 'index\tname\tN\te\tbeta\twarmup\tcollisions')" ] ||
    why="${why}sweep.tsv is not a header and 4 rows: $(errtext "$G/sweep.tsv"); "
ls "$G"/.sweep.tsv.* >/dev/null 2>&1 && why="${why}a temporary file is left; "
report "sweep: a 2x2 grid completes, named N200_e<e>_beta<beta>" \
    "$why" "stderr: $(errtext "$T/err")"

why=
grep -Eq '^roughgas sweep: done +N200_e0.9_beta0 in .* [0-9]+/4 complete, [0-9]+ running, 0 failed, [0-9]+ waiting; .* elapsed, .* left$' \
    "$T/grid.err" || why="no per-point progress line; "
grep -q '^roughgas sweep: finished in .*4/4 complete' "$T/grid.err" ||
    why="${why}no final line; "
[ "$(started "$T/grid.err" | awk 'END { print NR }')" -eq 4 ] ||
    why="${why}not 4 start lines; "
report "sweep: progress on stderr (start, done with counts and time left)" \
    "$why" "stderr: $(errtext "$T/grid.err")"

rg collect "$G"
cp "$T/out" "$T/table.tsv"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; "
[ "$(nlines "$T/table.tsv")" -eq 5 ] ||
    why="${why}$(nlines "$T/table.tsv") lines, want a header and 4 rows; "
# every row: N 200, and e and beta those of its name (compared as numbers)
bad=$(awk -F '\t' '
    NR == 1 {
        for (c = 1; c <= NF; c++) col[$c] = c
        if ($1 != "point" || $2 != "N" || $3 != "phi" || $4 != "e" ||
            $5 != "beta" || $6 != "mu" || $7 != "kappa" || $8 != "shear" ||
            $9 != "seed")
            print "header " $1 " " $2 " " $3 " " $4 " " $5 " " $6 " " $7 " " $8 " " $9
        if (!("T" in col) || !("steady" in col) || !("state" in col))
            print "no T, steady or state column"
        next
    }
    {
        split($1, part, "_")
        e = substr(part[2], 2)
        b = substr(part[3], 5)
        if ($(col["N"]) != 200) print $1 ": N " $(col["N"])
        if ($(col["e"]) + 0 != e + 0) print $1 ": e " $(col["e"])
        if ($(col["beta"]) + 0 != b + 0) print $1 ": beta " $(col["beta"])
        if ($(col["mu"]) != "inf") print $1 ": mu " $(col["mu"])
        s = $(col["steady"])
        if (s != "true" && s != "false") print $1 ": steady " s
    }' "$T/table.tsv" | head -n 3 | tr '\n' ' ')
# NF check: the header's field count
hdr=$(head -n 1 "$T/table.tsv" | awk -F '\t' '{ print NF }')
badnf=$(awk -F '\t' -v h="$hdr" 'NF != h { print NR }' "$T/table.tsv" | head -n 1)
[ -z "$bad" ] || why="${why}$bad; "
[ -z "$badnf" ] || why="${why}line $badnf has another number of fields; "
[ "$(cut -f 1 "$T/table.tsv" | tail -n 4 | tr '\n' ' ')" = "N200_e0.7_beta0 N200_e0.7_beta0.5 N200_e0.9_beta0 N200_e0.9_beta0.5 " ] ||
    why="${why}rows not sorted by name; "
report "collect: 4 rows, sorted, with the right N, e, beta" \
    "$why" "stderr: $(errtext "$T/err")"

rg collect "$G" --out "$T/table2.tsv"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; "
[ -s "$T/out" ] && why="${why}stdout not empty; "
cmp -s "$T/table.tsv" "$T/table2.tsv" || why="${why}--out differs from stdout; "
ls "$T"/.table2.tsv.* >/dev/null 2>&1 && why="${why}a temporary file is left; "
report "collect --out FILE: the same table" "$why" "stderr: $(errtext "$T/err")"

# a malformed summary.json: named, skipped, exit 1, the others still listed
mkdir "$G/broken"
printf '{"N": 200, "e": [0.9]}\n' >"$G/broken/summary.json"
rg collect "$G"
why=
[ "$rc" -eq 1 ] || why="exit status $rc, want 1; "
grep -q "$G/broken/summary.json" "$T/err" || why="${why}file not named; "
[ "$(nlines "$T/out")" -eq 5 ] || why="${why}not the 4 good rows; "
report "collect: a malformed file is named and skipped, exit 1" \
    "$why" "stderr: $(errtext "$T/err")"
rm -rf "$G/broken"

# the same command again: nothing to do, nothing touched
cksum "$G"/*/summary.json >"$T/sums1"
touch "$T/mark1"
sleep 0.05
rg sweep $TINY --e 0.9,0.7 --beta 0,0.5 --jobs 2 --out "$G"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; "
[ -z "$(started "$T/err")" ] || why="${why}started $(started "$T/err" | tr '\n' ' '); "
cksum "$G"/*/summary.json | cmp -s - "$T/sums1" || why="${why}summaries changed; "
[ -z "$(find "$G" -name summary.json -newer "$T/mark1")" ] ||
    why="${why}summaries rewritten; "
grep -q '4 complete, 0 to run' "$T/err" || why="${why}no '4 complete, 0 to run'; "
report "sweep again: complete points are skipped, untouched" \
    "$why" "stderr: $(errtext "$T/err")"

# a changed pass-through option: the old results are not taken for new ones
rg sweep --N 200 --warmup 2 --collisions 6 --e 0.9,0.7 --beta 0,0.5 \
    --out "$G" --dry-run
why=
[ "$rc" -eq 0 ] || why="exit status $rc; "
[ "$(grep -c 'conflict$' "$T/out")" -eq 4 ] || why="${why}not 4 conflicts; "
report "sweep --dry-run: a complete point with other parameters is a conflict" \
    "$why" "stdout: $(errtext "$T/out") stderr: $(errtext "$T/err")"

# ------------------------------------------------------------------
# killed (SIGKILL to the sweep and its points) and run again

K=$T/kill
KARGS="--N 1000 --warmup 2 --collisions 60 --seed 1,2,3,4,5,6 --jobs 1 --out $K"
setsid "$BIN" sweep $KARGS >"$T/kill.out" 2>"$T/kill.err" &
kpid=$!
bg="$bg $kpid"
why=
if wait_for 2 "$K/*/summary.json" 30; then
    # the sweep is a session and process group leader (setsid): this kills
    # it and every point it runs at once
    kill -s KILL -- "-$kpid"
    wait "$kpid" 2>/dev/null
    krc=$?
    [ "$krc" -eq 137 ] || why="${why}killed sweep's status $krc, want 137; "
    sleep 0.2
    points "$K" >"$T/kill.before"
    nbefore=$(nlines "$T/kill.before")
    cksum "$K"/*/summary.json >"$T/kill.sums"
    touch "$T/mark2"
    sleep 0.05
    if [ "$nbefore" -ge 6 ]; then
        skip "sweep killed and run again" "all 6 points finished before the kill"
    else
        rg sweep $KARGS
        why=
        [ "$rc" -eq 0 ] || why="exit status $rc; "
        [ "$(points "$K" | awk 'END { print NR }')" -eq 6 ] ||
            why="${why}not 6 complete points; "
        cksum $(awk '{ print $3 }' "$T/kill.sums") | cmp -s - "$T/kill.sums" ||
            why="${why}finished points' summaries changed; "
        old=$(find "$K" -name summary.json ! -newer "$T/mark2" | awk 'END { print NR }')
        [ "$old" -eq "$nbefore" ] ||
            why="${why}$old summaries older than the kill, want $nbefore; "
        # the rerun started exactly the points that were not complete
        points "$K" | comm -23 - "$T/kill.before" >"$T/kill.missing"
        started "$T/err" >"$T/kill.started"
        cmp -s "$T/kill.missing" "$T/kill.started" ||
            why="${why}ran $(tr '\n' ' ' <"$T/kill.started"), missing were $(tr '\n' ' ' <"$T/kill.missing"); "
        grep -q "$nbefore complete, $((6 - nbefore)) to run" "$T/err" ||
            why="${why}no '$nbefore complete, $((6 - nbefore)) to run'; "
        report "sweep killed (SIGKILL, $nbefore of 6 done) and run again: only the missing points run" \
            "$why" "stderr: $(errtext "$T/err")"
    fi
else
    kill -s KILL -- "-$kpid" 2>/dev/null
    wait "$kpid" 2>/dev/null
    fail "sweep killed and run again" "no 2 points done within 30 s: $(errtext "$T/kill.err")"
fi

# ------------------------------------------------------------------
# SIGINT: the running points stop cleanly (checkpoints), the sweep exits
# 130; run again, they continue from their checkpoints

I=$T/int
IARGS="--N 2000 --warmup 10 --collisions 300 --seed 1,2,3,4 --jobs 2 --out $I"
if env --default-signal=INT true 2>/dev/null; then
    # a background job of a script ignores SIGINT; give it back
    env --default-signal=INT "$BIN" sweep $IARGS >"$T/int.out" 2>"$T/int.err" &
    ipid=$!
    bg="$bg $ipid"
    if wait_for 2 "$I/*/.checkpoint" 30; then
        sleep 0.3
        kill -INT "$ipid"
        wait "$ipid"
        irc=$?
        why=
        [ "$irc" -eq 130 ] || why="status $irc, want 130; "
        grep -q '^roughgas sweep: stopped by SIGINT' "$T/int.err" ||
            why="${why}no 'stopped by SIGINT'; "
        ns=$(grep -c '^roughgas sweep: stopped N2000_seed[0-9] (checkpoint written)' "$T/int.err")
        [ "$ns" -eq 2 ] || why="${why}$ns points stopped with a checkpoint, want 2; "
        [ -z "$(points "$I")" ] || why="${why}points completed: $(points "$I" | tr '\n' ' '); "
        left=$(ps -eo args 2>/dev/null | grep -F "$I/" | grep -v grep)
        [ -z "$left" ] || why="${why}processes left: $left; "
        report "SIGINT: running points stop with checkpoints, sweep exits 130" \
            "$why" "stderr: $(errtext "$T/int.err")"
        rg sweep $IARGS
        why=
        [ "$rc" -eq 0 ] || why="exit status $rc; "
        [ "$(points "$I" | awk 'END { print NR }')" -eq 4 ] ||
            why="${why}not 4 complete points; "
        [ "$(grep -c '^roughgas sweep: resume ' "$T/err")" -eq 2 ] ||
            why="${why}not 2 points resumed; "
        [ "$(grep -c '^roughgas sweep: start ' "$T/err")" -eq 2 ] ||
            why="${why}not 2 points started; "
        report "sweep after SIGINT: stopped points resume from checkpoints" \
            "$why" "stderr: $(errtext "$T/err")"
    else
        kill -s KILL "$ipid" 2>/dev/null
        wait "$ipid" 2>/dev/null
        fail "SIGINT" "no 2 points running within 30 s: $(errtext "$T/int.err")"
    fi
else
    skip "SIGINT" "env --default-signal is missing"
fi

# ------------------------------------------------------------------
# shards: 1/2 and 2/2, at once in one directory, partition the grid

S=$T/shard
"$BIN" sweep $TINY --e 0.9,0.8,0.7 --seed 1,2 --jobs 2 --shard 1/2 \
    --out "$S" >/dev/null 2>"$T/s1.err" &
s1=$!
"$BIN" sweep $TINY --e 0.9,0.8,0.7 --seed 1,2 --jobs 2 --shard 2/2 \
    --out "$S" >/dev/null 2>"$T/s2.err" &
s2=$!
wait "$s1"
rc1=$?
wait "$s2"
rc2=$?
why=
[ "$rc1" -eq 0 ] && [ "$rc2" -eq 0 ] || why="exit statuses $rc1 $rc2; "
started "$T/s1.err" >"$T/s1"
started "$T/s2.err" >"$T/s2"
both=$(comm -12 "$T/s1" "$T/s2")
[ -z "$both" ] || why="${why}both shards ran $both; "
sort "$T/s1" "$T/s2" >"$T/s12"
tail -n +2 "$S/sweep.tsv" | cut -f 2 | sort >"$T/all"
[ "$(nlines "$T/all")" -eq 6 ] || why="${why}sweep.tsv lists $(nlines "$T/all") points; "
cmp -s "$T/s12" "$T/all" || why="${why}union $(tr '\n' ' ' <"$T/s12") is not the grid; "
points "$S" | cmp -s - "$T/all" || why="${why}not every point complete; "
# shard 1 ran the even indices (0-based, sweep.tsv order)
awk -F '\t' 'NR > 1 && ($1 % 2) == 0 { print $2 }' "$S/sweep.tsv" | sort |
    cmp -s - "$T/s1" || why="${why}shard 1/2 did not run the points i % 2 == 0; "
report "--shard 1/2 and 2/2: disjoint, their union the grid" \
    "$why" "stderr: $(errtext "$T/s1.err") $(errtext "$T/s2.err")"

# ------------------------------------------------------------------
# a failing point: reported with its stderr's last line, the others done

F=$T/fail
cp "$G/N200_e0.9_beta0/final.xyz" "$T/ok.xyz"
echo "not an xyz file" >"$T/bad.xyz"
(cd "$T" && "$BIN" sweep --from ok.xyz,bad.xyz --warmup 2 --collisions 5 \
    --jobs 2 --out "$F" >"$T/out" 2>"$T/err")
rc=$?
why=
[ "$rc" -eq 1 ] || why="exit status $rc, want 1; "
[ -f "$F/fromok.xyz/summary.json" ] || why="${why}the good point is not complete; "
[ -f "$F/frombad.xyz/summary.json" ] && why="${why}the bad point has a summary; "
line=$(grep '^roughgas sweep: FAILED frombad.xyz' "$T/err")
[ -n "$line" ] || why="${why}no FAILED line naming frombad.xyz; "
last=$(tail -n 1 "$F/frombad.xyz/run.err" 2>/dev/null)
[ -n "$last" ] && case $line in *"$last"*) ;; *) false ;; esac ||
    why="${why}the FAILED line lacks the point's last stderr line ($last); "
grep -q 'finished .* 1 failed point.*frombad.xyz' "$T/err" ||
    why="${why}no final line naming the failure; "
report "a failing point: named with its error, the others complete, exit 1" \
    "$why" "stderr: $(errtext "$T/err")"

# ------------------------------------------------------------------
# bad input: one line on stderr, status 2, nothing created or run

# refuse NAME PATTERN ARGS...: status 2, one stderr line matching the ERE
# PATTERN, $T/bad not created
refuse() {
    r_name=$1
    r_pat=$2
    shift 2
    rg "$@"
    r_why=
    [ "$rc" -eq 2 ] || r_why="exit status $rc, want 2; "
    [ "$(nlines "$T/err")" -eq 1 ] || r_why="${r_why}$(nlines "$T/err") lines on stderr, want 1; "
    grep -Eq -- "$r_pat" "$T/err" || r_why="${r_why}message lacks /$r_pat/; "
    [ -e "$T/bad" ] && r_why="${r_why}$T/bad was created; "
    report "$r_name" "$r_why" "stderr: $(errtext "$T/err")"
    rm -rf "$T/bad"
}
refuse "refused: --e 0.9,,0.7 (empty item)" 'empty item' \
    sweep $TINY --e 0.9,,0.7 --out "$T/bad"
refuse "refused: --e 0.9, (trailing comma)" 'empty item' \
    sweep $TINY --e 0.9, --out "$T/bad"
refuse "refused: --beta ,0 (leading comma)" 'empty item' \
    sweep $TINY --beta ,0 --out "$T/bad"
refuse "refused: --seed 1,2,1 (repeated item)" 'twice' \
    sweep $TINY --seed 1,2,1 --out "$T/bad"
refuse "refused: --e 0.9 0.7 (a space in a list)" 'commas' \
    sweep $TINY --e 0.9 0.7 --out "$T/bad"
refuse "refused: --e 0.9,abc (not a number)" "'abc' is not a number" \
    sweep $TINY --e 0.9,abc --out "$T/bad"
refuse "refused: --e 0.9,1.5 (out of range, the point named)" \
    'point N200_e1.5: e = 1.5 is out of range' \
    sweep $TINY --e 0.9,1.5 --out "$T/bad"
for s in 0/2 3/2 1/0 2 a/b 1/2/3 -1/2 ""; do
    refuse "refused: --shard '$s'" 'shard.*1 <= K <= M' \
        sweep $TINY --seed 1,2 --shard "$s" --out "$T/bad"
done
refuse "refused: unknown option --bogus" "unknown option '--bogus'" \
    sweep $TINY --bogus 1,2 --out "$T/bad"
refuse "refused: missing --out" '--out DIR is required' \
    sweep $TINY --seed 1,2
refuse "refused: --force" '--force' sweep $TINY --force --out "$T/bad"
refuse "refused: --jobs 0" '--jobs' sweep $TINY --jobs 0 --out "$T/bad"
printf 'e beta\n0.9 0\n0.7\n' >"$T/short.tsv"
refuse "refused: a table row with a missing field" 'short.tsv:3: 1 field' \
    sweep $TINY --table "$T/short.tsv" --out "$T/bad"
printf 'e bogus\n0.9 0\n' >"$T/badcol.tsv"
refuse "refused: a table column that is no run option" "'bogus' is not a run option" \
    sweep $TINY --table "$T/badcol.tsv" --out "$T/bad"
refuse "refused: collect without a directory" 'collect' collect

# ------------------------------------------------------------------
# a table file, combined with a list

printf '# e and beta per point\ne\tbeta\n0.9\t0\n\n0.7   0.5\n' >"$T/points.tsv"
rg sweep $TINY --table "$T/points.tsv" --seed 1,2 --out "$T/tab" --dry-run
why=
[ "$rc" -eq 0 ] || why="exit status $rc; "
want=$(printf 'index\tname\tstate\n0\tN200_e0.9_beta0_seed1\tnew\n1\tN200_e0.9_beta0_seed2\tnew\n2\tN200_e0.7_beta0.5_seed1\tnew\n3\tN200_e0.7_beta0.5_seed2\tnew')
[ "$(cat "$T/out")" = "$want" ] || why="${why}points: $(errtext "$T/out"); "
[ -e "$T/tab" ] && why="${why}--dry-run created the directory; "
report "--table rows times a list, in order (--dry-run)" \
    "$why" "stderr: $(errtext "$T/err")"

# a second sweep of the same shard in the same directory is refused (it
# would start the same points and fail on their run locks)
B=$T/busy
setsid "$BIN" sweep --N 1000 --warmup 2 --collisions 400 --seed 1,2 --jobs 1 \
    --out "$B" >/dev/null 2>"$T/b1.err" &
bpid=$!
bg="$bg $bpid"
why=
if wait_for 1 "$B/*/.lock" 30; then
    rg sweep --N 1000 --warmup 2 --collisions 400 --seed 1,2 --jobs 1 --out "$B"
    [ "$rc" -eq 2 ] || why="exit status $rc, want 2; "
    grep -q "in use by another sweep (pid $bpid)" "$T/err" ||
        why="${why}no 'in use by another sweep (pid $bpid)'; "
    [ "$(nlines "$T/err")" -eq 1 ] || why="${why}$(nlines "$T/err") lines on stderr; "
else
    why="the first sweep did not start a point"
fi
kill -s KILL -- "-$bpid" 2>/dev/null
wait "$bpid" 2>/dev/null
report "a second sweep of the same shard in one directory is refused" \
    "$why" " stderr: $(errtext "$T/err")"

# --name-by: a per-row warm-up column stays out of the names
printf 'N e beta warmup\n200 0.9 0 2\n200 0.9 0.5 3\n' >"$T/nb.tsv"
rg sweep --table "$T/nb.tsv" --collisions 3 --name-by N,e,beta --out "$T/nb" --dry-run
report "--name-by N,e,beta names by those only" \
    "$([ "$rc" -eq 0 ] && grep -q 'N200_e0.9_beta0.5	new' "$T/out" && ! grep -q warmup "$T/out" || echo "exit $rc: $(head -c 200 "$T/out")")"
rg sweep --table "$T/nb.tsv" --collisions 3 --name-by N,e --out "$T/nb" --dry-run
report "--name-by leaving out a varying option that names: refused" \
    "$([ "$rc" -eq 2 ] && grep -q 'share the directory name' "$T/err" || echo "exit $rc")"
rg sweep --table "$T/nb.tsv" --collisions 3 --name-by N,nonsense --out "$T/nb" --dry-run
report "--name-by an unknown option: refused" \
    "$([ "$rc" -eq 2 ] && grep -q nonsense "$T/err" || echo "exit $rc")"

finish
