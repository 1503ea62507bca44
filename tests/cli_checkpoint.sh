#!/bin/sh
# cli_checkpoint.sh - runs that survive: checkpoints and --resume, faults at
# run time, hostile input (checkpoints, --from XYZ files), roughgas check.
#   usage: sh tests/cli_checkpoint.sh build/roughgas   (from the repo root)
# Each check prints "ok   name", "FAIL name: details" or "skip name: why";
# the last line is "N passed, N failed", the exit status non-zero on any
# failure. Everything happens in a temporary directory removed at the end.
# $P, $SHORT are split into words on purpose:
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
make_tmp ck
MNT=
cleanup() {
    [ -n "$MNT" ] && umount "$MNT" 2>/dev/null
    chmod -R u+w "$T" 2>/dev/null
    rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 1' HUP INT TERM



# refuse NAME STATUS PATTERN -- ARGS: exit status STATUS, one line on
# stderr matching the ERE PATTERN, no crash
refuse() {
    r_name=$1 r_want=$2 r_pat=$3
    shift 4
    rg "$@"
    r_why=
    [ "$rc" -eq "$r_want" ] || r_why="exit status $rc, want $r_want; "
    [ "$(nlines "$T/err")" -eq 1 ] || r_why="${r_why}$(nlines "$T/err") lines on stderr, want 1; "
    head -n 1 "$T/err" | grep -Eq -- "$r_pat" || r_why="${r_why}message lacks /$r_pat/; "
    [ -n "$r_why" ] && r_why="${r_why}stderr: $(errtext)"
    report "$r_name" "$r_why"
}


inode() { stat -c %i "$1" 2>/dev/null || echo none; }
# wait_new_checkpoint DIR INODE PID: until DIR/.checkpoint has been replaced
# (another inode) or PID has ended; 0 if replaced while PID runs
wait_new_checkpoint() {
    w_k=0
    while [ $w_k -lt 600 ]; do
        kill -0 "$3" 2>/dev/null || return 1
        i=$(inode "$1/.checkpoint")
        [ "$i" != none ] && [ "$i" != "$2" ] && return 0
        sleep 0.05
        w_k=$((w_k + 1))
    done
    return 1
}
# start_run DIR ARGS...: a run in the background, its pid in $pid, once its
# first (initial) checkpoint exists; then waits for a periodic one
start_run() {
    s_dir=$1
    shift
    "$BIN" "$@" >"$T/bg.out" 2>"$T/bg.err" &
    pid=$!
    s_k=0
    while [ ! -f "$s_dir/.checkpoint" ] && [ $s_k -lt 600 ]; do
        sleep 0.02
        s_k=$((s_k + 1))
    done
    wait_new_checkpoint "$s_dir" "$(inode "$s_dir/.checkpoint")" "$pid"
}
# set_byte FILE OFFSET: changes the byte at OFFSET (adds 1 modulo 256)
set_byte() {
    b=$(od -An -tu1 -j "$2" -N1 "$1" | tr -d ' ')
    n=$(((b + 1) % 256))
    # shellcheck disable=SC2059
    printf "\\$(printf %o "$n")" | dd of="$1" bs=1 seek="$2" conv=notrunc 2>/dev/null
}

# a run of about 3 s here: long enough to be interrupted several times
P="--N 1000 --phi 0.05 --e 0.8 --beta 0.2 --kappa 0.5 --seed 11 --warmup 20 --collisions 2000 --quiet"
CK="--checkpoint-every 0.005"

# ------------------------------------------------------------------
# the reference: the same run, never interrupted

rg run $P --out "$T/ref"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
report "reference run completes" "$why"
rg check "$T/ref"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(grep FAIL "$T/out" | tr '\n' '|')"
grep -q 'ok   checkpoint' "$T/out" || why="${why}no ok checkpoint line; "
report "check passes on a complete run (checkpoint, summary, series, final.xyz)" "$why"

# ------------------------------------------------------------------
# SIGKILL at an arbitrary moment after a checkpoint, then --resume

if start_run "$T/kill" run $P $CK --out "$T/kill"; then
    sleep 0.37
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    krc=$?
    why=
    [ "$krc" -eq 137 ] || why="the run was not killed mid-way (exit status $krc): make it longer; "
    [ -f "$T/kill/summary.json" ] && why="${why}summary.json exists after the kill; "
    rg run --resume "$T/kill"
    [ "$rc" -eq 0 ] || why="${why}resume: exit status $rc, stderr: $(errtext); "
    report "SIGKILL mid-run, --resume completes" "$why"
    report "killed and resumed run is bit-identical to the uninterrupted one" \
        "$(same_results "$T/ref" "$T/kill")"
else
    wait "$pid"
    fail "SIGKILL mid-run, --resume completes" "no periodic checkpoint before the run ended"
fi

# ------------------------------------------------------------------
# SIGINT: a checkpoint, status 130, a message saying how to resume

if start_run "$T/int" run $P $CK --out "$T/int"; then
    sleep 0.21
    kill -INT "$pid" 2>/dev/null
    wait "$pid"
    irc=$?
    why=
    [ "$irc" -eq 130 ] || why="exit status $irc, want 130; "
    grep -q -- "--resume $T/int" "$T/bg.err" || why="${why}no 'roughgas run --resume DIR' in: $(tr '\n' '|' <"$T/bg.err"); "
    report "SIGINT writes a checkpoint, exits 130 and says how to resume" "$why"
    rg run --resume "$T/int" --quiet
    why=
    [ "$rc" -eq 0 ] || why="exit status $rc, stderr: $(errtext); "
    report "SIGINT, --resume completes" "$why"
    report "interrupted (SIGINT) and resumed run is bit-identical" \
        "$(same_results "$T/ref" "$T/int")"
else
    wait "$pid"
    fail "SIGINT writes a checkpoint, exits 130 and says how to resume" "the run ended first"
fi

# ------------------------------------------------------------------
# killed twice: resume, SIGTERM during the resumed run, resume again

if start_run "$T/twice" run $P $CK --out "$T/twice"; then
    sleep 0.13
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    if start_run "$T/twice" run --resume "$T/twice" $CK --quiet; then
        sleep 0.29
        kill -TERM "$pid" 2>/dev/null
        wait "$pid"
        trc=$?
        why=
        [ "$trc" -eq 143 ] || why="SIGTERM: exit status $trc, want 143; "
        grep -q 'resuming' "$T/bg.err" && why="${why}--quiet resume printed: $(tr '\n' '|' <"$T/bg.err"); "
        rg run --resume "$T/twice" --quiet
        [ "$rc" -eq 0 ] || why="${why}second resume: exit status $rc, $(errtext); "
        report "kill, resume, SIGTERM, resume again completes" "$why"
        report "twice interrupted run is bit-identical" \
            "$(same_results "$T/ref" "$T/twice")"
    else
        wait "$pid"
        fail "kill, resume, SIGTERM, resume again completes" "the resumed run ended before a checkpoint"
    fi
else
    wait "$pid"
    fail "kill, resume, SIGTERM, resume again completes" "the run ended first"
fi

# ------------------------------------------------------------------
# resuming a finished run is harmless: the same files, status 0

mkdir "$T/save"
cp "$T/ref"/* "$T/save/"
rg run --resume "$T/ref" --quiet
why=
[ "$rc" -eq 0 ] || why="exit status $rc, stderr: $(errtext); "
for f in summary.json timeseries.tsv profile.tsv final.xyz; do
    cmp -s "$T/save/$f" "$T/ref/$f" || why="${why}$f changed; "
done
report "resuming a finished run rewrites byte-identical files" "$why"

# ------------------------------------------------------------------
# --resume refuses what it cannot do

refuse "--resume with a different physics flag is refused" 2 \
    '(^|[^a-z])e[^a-z].*0\.8' -- run --resume "$T/ref" --e 0.7
refuse "--resume with --out is refused" 2 'out' -- run --resume "$T/ref" --out "$T/x"
refuse "--resume with --from is refused" 2 'from' -- run --resume "$T/ref" --from "$T/ref/final.xyz"
mkdir "$T/empty"
refuse "--resume of a directory without a checkpoint is refused" 2 \
    'checkpoint' -- run --resume "$T/empty"
refuse "--resume of a missing directory is refused" 2 'no such' \
    -- run --resume "$T/nowhere"
rg run --resume "$T/ref" --e 0.8 --quiet
report "--resume with the same physics flag is accepted" \
    "$([ "$rc" -eq 0 ] || echo "exit status $rc: $(errtext)")"
refuse "a new run into a directory holding a run points to --resume" 2 \
    'resume' -- run $P --out "$T/ref"

# ------------------------------------------------------------------
# damaged checkpoints: refused with one line, never a crash

CKF=$T/ref/.checkpoint
size=$(wc -c <"$CKF" | tr -d ' ')
damage() { # damage NAME PATTERN: copy $T/ref, apply $T/bad, resume and check
    rm -rf "$T/dmg"
    mkdir "$T/dmg"
    cp "$T/bad" "$T/dmg/.checkpoint"
    refuse "resume refuses a checkpoint: $1" 2 "$2" -- run --resume "$T/dmg"
    rg check "$T/dmg"
    why=
    [ "$rc" -eq 1 ] || why="check: exit status $rc, want 1; "
    grep -q '^FAIL checkpoint' "$T/out" || why="${why}no 'FAIL checkpoint' line; "
    report "check reports a checkpoint: $1" "$why"
}
cp "$CKF" "$T/bad"
set_byte "$T/bad" $((size / 2))
damage "one byte changed in the middle" 'corrupt|checksum'
cp "$CKF" "$T/bad"
set_byte "$T/bad" $((size - 1))
damage "its last byte changed" 'corrupt|checksum'
head -c $((size / 3)) "$CKF" >"$T/bad"
damage "truncated to a third" 'truncated'
head -c 20 "$CKF" >"$T/bad"
damage "truncated inside the header" 'truncated'
: >"$T/bad"
damage "empty" 'truncated'
cp "$CKF" "$T/bad"
set_byte "$T/bad" 8
damage "another format version" 'version'
cp "$CKF" "$T/bad"
set_byte "$T/bad" 0
damage "another magic" 'not a roughgas checkpoint'
head -c 100000 /dev/urandom >"$T/bad"
damage "random bytes" 'not a roughgas checkpoint|truncated'
cp "$CKF" "$T/bad"
printf 'x' >>"$T/bad"
damage "a byte appended" 'corrupt|too long'
for k in 1 2 3 4 5 6 7 8; do # bytes anywhere: the header, the run, the engine
    cp "$CKF" "$T/bad"
    set_byte "$T/bad" $(((size - 1) * k / 9 + 3))
    rm -rf "$T/dmg"
    mkdir "$T/dmg"
    cp "$T/bad" "$T/dmg/.checkpoint"
    rg run --resume "$T/dmg"
    if [ "$rc" -eq 2 ] && [ "$(nlines "$T/err")" -eq 1 ]; then
        ok "changed byte at $k/9 of the checkpoint refused in one line"
    else
        fail "changed byte at $k/9 refused" "exit status $rc, $(errtext)"
    fi
done

# ------------------------------------------------------------------
# roughgas check finds tampered results

cp -r "$T/ref" "$T/tam"
sed 's/^  "T": \([0-9]\)/  "T": 1\1/' "$T/ref/summary.json" >"$T/tam/summary.json"
rg check "$T/tam"
why=
[ "$rc" -eq 1 ] || why="exit status $rc, want 1; "
grep -Eq '^FAIL T ' "$T/out" || why="${why}no 'FAIL T' line: $(tr '\n' '|' <"$T/out"); "
report "check finds a summary T that is not the mean of the series" "$why"
cp "$T/ref/summary.json" "$T/tam/summary.json"
# the second particle next to the first, 0.3 apart
awk 'NR == 3 { split($0, a, " ") } NR == 4 { $0 = "S " a[2] + 0.3 " " a[3] " " a[4] " 0 0 0 0 0 0 0.5 0 0 0" } { print }' \
    "$T/ref/final.xyz" >"$T/tam/final.xyz"
rg check "$T/tam"
why=
[ "$rc" -eq 1 ] || why="exit status $rc, want 1; "
grep -Eq '^FAIL no overlaps' "$T/out" || why="${why}no 'FAIL no overlaps' line: $(tr '\n' '|' <"$T/out"); "
report "check finds overlapping spheres in final.xyz" "$why"
refuse "check of a missing directory" 2 'not a directory' -- check "$T/nowhere"

# ------------------------------------------------------------------
# --from: start from an extended XYZ configuration

SHORT="--warmup 1 --collisions 4 --quiet --checkpoint-every 0"
rg run --N 300 --phi 0.05 --shear 0 --e 0.9 --seed 3 $SHORT --out "$T/cool"
rg run --from "$T/cool/final.xyz" --shear 0 $SHORT --out "$T/from"
why=
[ "$rc" -eq 0 ] || why="exit status $rc, stderr: $(errtext); "
grep -Eq '"N": 300,' "$T/from/summary.json" 2>/dev/null || why="${why}N is not 300; "
[ "$(grep '"phi"' "$T/from/summary.json" 2>/dev/null)" = "$(grep '"phi"' "$T/cool/summary.json")" ] ||
    why="${why}phi is not the original run's; "
report "--from final.xyz of an unsheared run starts there (N, phi from the file)" "$why"
rg run --from "$T/cool/final.xyz" --shear 0 $SHORT --out "$T/from2"
report "--from is deterministic" "$(same_results "$T/from" "$T/from2")"
rg check "$T/from"
report "check passes on a --from run" "$([ "$rc" -eq 0 ] || grep FAIL "$T/out" | tr '\n' '|')"
# a --from run survives a kill too
rg run --from "$T/cool/final.xyz" --shear 0 --warmup 1 --collisions 4 --quiet --out "$T/fromk"
fk=$T/fromk
rm -f "$fk/summary.json" "$fk/timeseries.tsv" "$fk/final.xyz" "$fk/profile.tsv"
rg run --resume "$fk" --quiet
report "a --from run's final checkpoint rebuilds its results" \
    "$([ "$rc" -eq 0 ] || echo "exit $rc $(errtext)")$(same_results "$T/from" "$fk")"

# a sheared run goes on from its final.xyz at that file's shear offset: at
# the end of the new run, offset = (the file's offset + shear L t) mod L
xyz_field() { # xyz_field FILE KEY: KEY=value of the comment line
    sed -n 2p "$1" | tr ' ' '\n' | sed -n "s/^$2=//p" | tr -d '"'
}
rg run --N 400 --phi 0.2 --shear 1 --e 0.9 --seed 4 $SHORT --out "$T/sh"
rg run --from "$T/sh/final.xyz" $SHORT --out "$T/shfrom"
why=
[ "$rc" -eq 0 ] || why="exit status $rc, stderr: $(errtext); "
d0=$(xyz_field "$T/sh/final.xyz" shear_offset)
d1=$(xyz_field "$T/shfrom/final.xyz" shear_offset)
t1=$(xyz_field "$T/shfrom/final.xyz" Time)
L=$(xyz_field "$T/shfrom/final.xyz" Lattice)
awk -v d0="$d0" -v d1="$d1" -v t="$t1" -v L="$L" 'BEGIN {
    if (d0 == "" || d1 == "" || t == "" || L == "" || d0 + 0 == 0) exit 1
    e = d0 + L * t; e -= L * int(e / L); x = e - d1
    if (x < 0) x = -x; if (L - x < x) x = L - x
    exit !(x < 1e-9 * L) }' ||
    why="${why}offset at the end $d1, want ($d0 + $L t) mod L with t $t1; "
report "--from a sheared final.xyz goes on at the file's shear offset" "$why"
rg check "$T/shfrom"
report "check passes on a sheared --from run (the engine takes it at its offset)" \
    "$([ "$rc" -eq 0 ] || grep FAIL "$T/out" | tr '\n' '|')"
rg run --from "$T/sh/final.xyz" --warmup 1 --collisions 4 --quiet --out "$T/shk"
rm -f "$T/shk/summary.json" "$T/shk/timeseries.tsv" "$T/shk/final.xyz" "$T/shk/profile.tsv"
rg run --resume "$T/shk" --quiet
report "a sheared --from run's checkpoint keeps the offset (resume rebuilds its results)" \
    "$([ "$rc" -eq 0 ] || echo "exit $rc $(errtext)")$(same_results "$T/shfrom" "$T/shk")"

X=$T/cool/final.xyz
bad_xyz() { # bad_xyz NAME PATTERN: --from $T/b.xyz is refused
    refuse "--from refuses $1" 2 "$2" -- run --from "$T/b.xyz" --shear 0 $SHORT --out "$T/bx"
    [ -e "$T/bx" ] && fail "--from refuses $1 (no directory)" "$T/bx created" && rm -rf "$T/bx"
}
head -n 100 "$X" >"$T/b.xyz"
bad_xyz "a truncated file" 'truncated'
: >"$T/b.xyz"
bad_xyz "an empty file" 'line 1'
sed '2s/Lattice="[^"]*"//' "$X" >"$T/b.xyz"
bad_xyz "a file without Lattice" 'Lattice'
sed '2s/Lattice="\([^ ]*\) 0 /Lattice="\1 1 /' "$X" >"$T/b.xyz"
bad_xyz "a tilted (non-diagonal) Lattice" 'Lattice|cube'
sed '2s/Properties=[^ ]*//' "$X" >"$T/b.xyz"
bad_xyz "a file without Properties" 'Properties'
sed '7s/^S [^ ]*/S abc/' "$X" >"$T/b.xyz"
bad_xyz "a word where a number belongs" 'line 7'
sed '8s/^S [^ ]*/S nan/' "$X" >"$T/b.xyz"
bad_xyz "NaN" 'line 8'
sed '9s/^S [^ ]*/S inf/' "$X" >"$T/b.xyz"
bad_xyz "infinity" 'line 9'
sed '10s/ [^ ]*$//' "$X" >"$T/b.xyz"
bad_xyz "a missing column" 'line 10'
sed '11s/$/ 7/' "$X" >"$T/b.xyz"
bad_xyz "an extra column" 'line 11'
# (another radius is another species of a mixture: tests/cli_species.sh)
sed '12s/ 0.5 / -0.5 /' "$X" >"$T/b.xyz"
bad_xyz "a negative radius" 'radius'
sed '1s/.*/301/; 2s/ N=[0-9]*//' "$X" >"$T/b.xyz"
bad_xyz "a count larger than the lines" 'truncated'
sed '1s/.*/299/; 2s/ N=[0-9]*//' "$X" >"$T/b.xyz"
bad_xyz "more lines than the count" 'line 302'
sed '1s/.*/299/' "$X" >"$T/b.xyz"
bad_xyz "a count that disagrees with N=" 'N=300'
sed '1s/.*/-5/' "$X" >"$T/b.xyz"
bad_xyz "a negative count" 'line 1'
awk 'NR == 4 { split($0, a, " ") } NR == 5 { $0 = "S " a[2] + 0.3 " " a[3] " " a[4] " 0 0 0 0 0 0 0.5 0 0 0" } { print }' "$X" >"$T/b.xyz"
bad_xyz "overlapping spheres" 'overlap'
awk 'NR == 6 { $2 = 1e3 } { print }' "$X" >"$T/b.xyz"
bad_xyz "a sphere outside the box" 'outside'
awk 'NR == 6 { $5 = 1e200 } { print }' "$X" >"$T/b.xyz"
bad_xyz "a velocity of 1e200" 'velocity'
printf '2\nLattice="10 0 0 0 10 0 0 0 10" Properties=pos:R:3\n\0\0\0\n1 1 1\n' >"$T/b.xyz"
bad_xyz "a binary file" 'NUL|text'
head -c 5000 /dev/urandom >"$T/b.xyz"
bad_xyz "random bytes" '.'
refuse "--from refuses a directory" 2 'regular' -- run --from "$T" $SHORT --out "$T/bx"
refuse "--from refuses /dev/zero" 2 'regular' -- run --from /dev/zero $SHORT --out "$T/bx"
refuse "--from refuses a missing file" 2 'No such' -- run --from "$T/nofile.xyz" $SHORT --out "$T/bx"
refuse "--from with a conflicting --N is refused" 2 '300' \
    -- run --from "$X" --N 400 --shear 0 $SHORT --out "$T/bx"
refuse "--from with a conflicting --phi is refused" 2 'phi' \
    -- run --from "$X" --phi 0.1 --shear 0 $SHORT --out "$T/bx"
refuse "a config file that is a device is refused" 2 'regular' \
    -- run /dev/zero $SHORT --out "$T/bx"
printf 'N = 200\n\0\0junk\n' >"$T/nul.ini"
refuse "a config file with NUL bytes is refused" 2 'NUL' -- run "$T/nul.ini" $SHORT --out "$T/bx"
printf 'resume = %s\n' "$T/ref" >"$T/res.ini"
refuse "resume as a config key is refused" 2 'resume' -- run "$T/res.ini" $SHORT --out "$T/bx"

# ------------------------------------------------------------------
# ranges of the new options

refuse "--checkpoint-every -1 is refused with its range" 2 'checkpoint-every.*0\.001' \
    -- run $SHORT --checkpoint-every -1 --out "$T/bx"
refuse "--checkpoint-every 0.0001 is refused with its range" 2 'checkpoint-every.*0\.001' \
    -- run $SHORT --checkpoint-every 0.0001 --out "$T/bx"
refuse "--tc -1 is refused with its range" 2 'tc.*0' -- run $SHORT --tc -1 --out "$T/bx"
refuse "--collapse-factor 5 is refused with its range" 2 'collapse-factor.*10' \
    -- run $SHORT --collapse-factor 5 --out "$T/bx"
refuse "--progress-every 0 is refused with its range" 2 'progress-every.*1' \
    -- run $SHORT --progress-every 0 --out "$T/bx"
refuse "--resume with --collapse-factor 1 is refused with its range" 2 \
    'collapse-factor.*10' -- run --resume "$T/ref" --collapse-factor 1

# ------------------------------------------------------------------
# faults at run time

# inelastic collapse: a known case stops advancing time within ~20 cpp
rg run --N 8000 --phi 0.3 --e 0.5 --beta 0 --warmup 50 --collisions 50 --quiet --out "$T/coll"
why=
[ "$rc" -eq 1 ] || why="exit status $rc, want 1; "
grep -Eq 'inelastic collapse at event [0-9]+' "$T/err" || why="${why}no 'inelastic collapse at event N'; "
grep -q -- '--tc' "$T/err" || why="${why}no --tc remedy; "
grep -q -- "--resume $T/coll" "$T/err" || why="${why}does not name the kept checkpoint; "
[ -f "$T/coll/summary.json" ] && why="${why}summary.json written; "
[ -n "$why" ] && why="${why}stderr: $(errtext)"
report "inelastic collapse (N 8000, phi 0.3, e 0.5) is detected with its event" "$why"
rg check "$T/coll"
report "after a collapse the last good checkpoint is intact" \
    "$(grep -q '^ok   checkpoint' "$T/out" || errtext)"
rg run --N 8000 --phi 0.3 --e 0.5 --beta 0 --warmup 40 --collisions 10 --tc 1e-5 --quiet --out "$T/tc"
why=
[ "$rc" -eq 0 ] || why="exit status $rc, stderr: $(errtext)"
report "the TC model (--tc 1e-5) carries the same system past the collapse" "$why"

# NaN at run time (the test hook poisons one collision): stop with the
# event, keep the last good checkpoint
ROUGHGAS_DEBUG_NAN_EVENT=2500000 "$BIN" run $P $CK --out "$T/nan" >"$T/out" 2>"$T/err"
rc=$?
why=
[ "$rc" -eq 1 ] || why="exit status $rc, want 1; "
grep -Eq 'event 25[0-9]{5}: .*non-finite' "$T/err" || why="${why}no 'event N: ... non-finite'; "
grep -q 'last good checkpoint' "$T/err" || why="${why}no word of the kept checkpoint; "
[ -n "$why" ] && why="${why}stderr: $(errtext)"
report "a NaN at run time stops the run naming the event" "$why"
rg check "$T/nan"
why=
grep -q '^ok   checkpoint' "$T/out" || why="checkpoint not intact: $(head -n 1 "$T/out"); "
report "after a NaN the last good checkpoint (not the bad state) is kept" "$why"
rg run --resume "$T/nan" --quiet
report "the run resumed from before the NaN completes and matches" \
    "$([ "$rc" -eq 0 ] || echo "exit $rc $(errtext); ")$(same_results "$T/ref" "$T/nan")"

# spheres that never meet: no endless loop
printf '2\nLattice="10 0 0 0 10 0 0 0 10" Origin="-5 -5 -5" Properties=pos:R:3:velo:R:3\n0 -1 0 1 0 0\n0 1 0 1 0 0\n' >"$T/par.xyz"
rg run --from "$T/par.xyz" --shear 0 --warmup 0 --collisions 10 --quiet --out "$T/par"
why=
[ "$rc" -eq 1 ] || why="exit status $rc, want 1; "
grep -q 'no collision' "$T/err" || why="${why}stderr: $(errtext)"
report "spheres on parallel paths stop the run (no collision) instead of looping" "$why"

# unwritable checkpoint: the temporary name (durable.c:
# .<name>.<host>.<pid>.tmp) is taken by a directory (works as root too); at
# the start (exec keeps the shell's pid), and in the middle of a run
mkdir -p "$T/unw"
sh -c 'mkdir "$1/..checkpoint.$(uname -n).$$.tmp" && exec "$2" run $3 --checkpoint-every 10 --force --out "$1"' \
    sh "$T/unw" "$BIN" "$SHORT" >"$T/out" 2>"$T/err"
rc=$?
why=
[ "$rc" -eq 1 ] || why="exit status $rc, want 1; "
grep -q 'cannot .*checkpoint' "$T/err" || why="${why}stderr: $(errtext)"
report "an unwritable checkpoint at the start is a clear error" "$why"
if start_run "$T/unw2" run $P $CK --out "$T/unw2"; then
    utmp="$T/unw2/..checkpoint.$(uname -n).$pid.tmp"
    mkdir "$utmp"
    wait "$pid"
    urc=$?
    why=
    [ "$urc" -eq 1 ] || why="exit status $urc, want 1; "
    grep -q 'cannot .*checkpoint' "$T/bg.err" || why="${why}stderr: $(tr '\n' '|' <"$T/bg.err"); "
    grep -q 'last good checkpoint' "$T/bg.err" || why="${why}no word of the kept checkpoint; "
    report "an unwritable checkpoint mid-run stops the run with a clear error" "$why"
    rmdir "$utmp"
    rg run --resume "$T/unw2" --quiet
    report "the kept checkpoint resumes to the same results" \
        "$([ "$rc" -eq 0 ] || echo "exit $rc $(errtext); ")$(same_results "$T/ref" "$T/unw2")"
else
    wait "$pid"
    fail "an unwritable checkpoint mid-run stops the run with a clear error" "the run ended first"
fi
# read-only directories (chmod): as ourselves, or as nobody when root
# (root writes anywhere)
AS=
if [ "$(id -u)" -eq 0 ]; then
    if command -v setpriv >/dev/null 2>&1 &&
        setpriv --reuid=65534 --regid=65534 --clear-groups true 2>/dev/null; then
        AS="setpriv --reuid=65534 --regid=65534 --clear-groups"
        chmod 755 "$T"
    else
        AS=none
    fi
fi
if [ "$AS" != none ]; then
    mkdir "$T/ro" "$T/ro2"
    [ -n "$AS" ] && chown 65534:65534 "$T/ro2"
    chmod 555 "$T/ro"
    $AS "$BIN" run $SHORT --force --out "$T/ro" >"$T/out" 2>"$T/err"
    rc=$?
    why=
    [ "$rc" -eq 2 ] || why="exit status $rc, want 2; "
    grep -Eq 'not writable|Permission' "$T/err" || why="${why}stderr: $(errtext)"
    report "a read-only output directory is refused before the run" "$why"
    # mid-run: the directory turns read-only after a periodic checkpoint
    $AS "$BIN" run $P $CK --out "$T/ro2/run" >"$T/bg.out" 2>"$T/bg.err" &
    pid=$!
    k=0
    while [ ! -f "$T/ro2/run/.checkpoint" ] && [ $k -lt 600 ]; do
        sleep 0.02
        k=$((k + 1))
    done
    if wait_new_checkpoint "$T/ro2/run" "$(inode "$T/ro2/run/.checkpoint")" "$pid"; then
        chmod 555 "$T/ro2/run"
        wait "$pid"
        prc=$?
        why=
        [ "$prc" -eq 1 ] || why="exit status $prc, want 1; "
        grep -q 'Permission denied' "$T/bg.err" || why="${why}stderr: $(tr '\n' '|' <"$T/bg.err"); "
        report "a directory made read-only mid-run stops it with a clear error" "$why"
        chmod 755 "$T/ro2/run"
        $AS "$BIN" run --resume "$T/ro2/run" --quiet >"$T/out" 2>"$T/err"
        rc=$?
        report "the checkpoint kept in the read-only directory resumes to the same results" \
            "$([ "$rc" -eq 0 ] || echo "exit $rc $(errtext); ")$(same_results "$T/ref" "$T/ro2/run")"
    else
        wait "$pid"
        fail "a directory made read-only mid-run stops it with a clear error" \
            "the run ended first: $(tr '\n' '|' <"$T/bg.err")"
    fi
    chmod 755 "$T/ro"
else
    skip "read-only directories" "root, and setpriv cannot drop to nobody"
fi

# a full disk: a small tmpfs (root only)
mkdir "$T/fs"
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=3m tmpfs "$T/fs" 2>/dev/null; then
    MNT=$T/fs
    if start_run "$T/fs/run" run $P $CK --out "$T/fs/run"; then
        dd if=/dev/zero of="$T/fs/filler" bs=64k 2>/dev/null
        wait "$pid"
        frc=$?
        why=
        [ "$frc" -eq 1 ] || why="exit status $frc, want 1; "
        grep -q 'No space left' "$T/bg.err" || why="${why}stderr: $(tr '\n' '|' <"$T/bg.err"); "
        report "a full disk stops the run with a clear error" "$why"
        rm -f "$T/fs/filler"
        rg run --resume "$T/fs/run" --quiet
        report "after a full disk the kept checkpoint resumes to the same results" \
            "$([ "$rc" -eq 0 ] || echo "exit $rc $(errtext); ")$(same_results "$T/ref" "$T/fs/run")"
    else
        wait "$pid"
        fail "a full disk stops the run with a clear error" "the run ended first"
    fi
    umount "$T/fs" && MNT=
else
    skip "a full disk stops the run with a clear error" "needs root and mount -t tmpfs"
fi

# one run per directory at a time
if start_run "$T/lock" run $P $CK --out "$T/lock"; then
    refuse "a second process on a running directory is refused" 2 'in use' \
        -- run --resume "$T/lock"
    kill -KILL "$pid" 2>/dev/null
fi
wait "$pid" 2>/dev/null

finish
