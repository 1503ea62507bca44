#!/bin/sh
# t_crash.sh - crash points: SIGKILL (of the whole process group, as a
# power cut would stop it) at moments drawn with a fixed seed, spread over
# the work, for
#   - a short sheared run with periodic checkpoints,
#   - a sweep of four points with --jobs 2,
#   - the paper's grid cut short (55 runs at N 64, 10 + 40 collisions).
# Each killed piece of work is carried on as a user would (run --resume
# when a checkpoint exists, else the run again; the same sweep or paper
# command), and may be killed again. After every kill no result file is
# partial: each one present is the finished file of an uninterrupted run
# (timing fields aside; never a summary.json that does not parse, never a
# truncated final.xyz). Every piece of work that completes, after however
# many kills, has the bits of the uninterrupted one.
#   CRASH_KILLS="RUN SWEEP PAPER" the kills of each (default "5 4 3"; 100
#   in all from tests/long_crash.sh); CRASH_SEED the seed of the moments.
#   usage: sh tests/t_crash.sh build/roughgas   (from the repo root)
# The last line is "N passed, N failed, N skipped".
# shellcheck disable=SC2086 # the commands are split on purpose
set -u

. "$(dirname "$0")/lib.sh"
. "$(dirname "$0")/faultlib.sh"
make_tmp crash
pgid=
cleanup() {
    [ -n "$pgid" ] && kill -KILL "-$pgid" 2>/dev/null
    rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 1' HUP INT TERM
# shellcheck disable=SC2086
set -- ${CRASH_KILLS:-5 4 3}
K_RUN=$1 K_SWEEP=$2 K_PAPER=$3
W=$T/w # all work happens here, so that paths inside files agree
# the moments: uniform in (0, 1), scaled by each piece's duration
awk -v s="${CRASH_SEED:-20080101}" 'BEGIN { srand(s); for (i = 0; i < 2000; i++) printf "%.4f\n", rand() }' >"$T/rand"
draw=0
kills=0

# bg ARGS...: the program in a process group of its own (its pid is the
# group's id)
bg() {
    setsid "$BIN" "$@" >"$T/bg.out" 2>"$T/bg.err" </dev/null &
    pgid=$!
}
# wall seconds of the command ARGS, run to completion in the foreground
timed() {
    rm -rf "$W"
    t_0=$(date +%s.%N)
    "$BIN" "$@" >"$T/out" 2>"$T/err"
    rc=$?
    t_1=$(date +%s.%N)
    dur=$(echo "$t_0 $t_1" | awk '{ printf "%.3f", $2 - $1 }')
}

# crash NAME KILLS START CONTINUE: START and CONTINUE are functions that
# launch the work (bg) fresh and carried on; the reference is in $T/ref
crash() {
    c_name=$1 c_kills=$2 c_start=$3 c_cont=$4
    landed=0 completions=0 bad=0 fresh=1 early=0
    rm -rf "$W"
    while [ $landed -lt "$c_kills" ]; do
        if [ $fresh -eq 1 ]; then
            rm -rf "$W"
            $c_start
        else
            $c_cont
        fi
        draw=$((draw + 1))
        u=$(sed -n "${draw}p" "$T/rand")
        sleep "$(echo "$u $dur" | awk '{ printf "%.3f", $1 * $2 }')"
        kill -KILL "-$pgid" 2>/dev/null
        wait "$pgid" 2>/dev/null
        c_rc=$?
        # every process of the group gone before looking at the files
        while kill -0 "-$pgid" 2>/dev/null; do sleep 0.01; done
        pgid=
        if [ $c_rc -eq 137 ]; then
            landed=$((landed + 1))
            fresh=0
            why=$(whole_or_absent "$W" "$T/empty" "$T/ref")
            if [ -n "$why" ]; then
                bad=$((bad + 1))
                [ $bad -le 3 ] && fail "$c_name: after kill $landed (at $u of the time)" "$why"
            fi
        else
            # the work ended before the kill: it must be the finished work
            why=$([ $c_rc -eq 0 ] || echo "exit status $c_rc: $(errtext "$T/bg.err"); ")$(same_tree "$T/ref" "$W")
            completions=$((completions + 1))
            early=$((early + 1))
            if [ -n "$why" ]; then
                bad=$((bad + 1))
                [ $bad -le 3 ] && fail "$c_name: completed after kills" "$why"
            fi
            fresh=1
            # a piece that keeps ending first is too short for its moments
            [ $early -gt $((c_kills * 3 + 3)) ] && break
        fi
    done
    kills=$((kills + landed))
    # the last piece carried on to the end
    if [ $fresh -eq 0 ]; then
        $c_cont
        wait "$pgid"
        c_rc=$?
        pgid=
        why=$([ $c_rc -eq 0 ] || echo "exit status $c_rc: $(errtext "$T/bg.err"); ")$(same_tree "$T/ref" "$W")
        completions=$((completions + 1))
        if [ -n "$why" ]; then
            bad=$((bad + 1))
            [ $bad -le 3 ] && fail "$c_name: the last resume" "$why"
        fi
    fi
    report "$c_name: $landed kills, $completions completions, no partial file after any kill, every completion the uninterrupted bits" \
        "$([ $landed -eq "$c_kills" ] || echo "only $landed kills landed (the work ended first $early times); ")$([ $bad -eq 0 ] || echo "$bad checks failed (the first above)")"
}
mkdir "$T/empty"

# --- a run ---------------------------------------------------------------
RP="--N 1000 --phi 0.05 --e 0.8 --beta 0.2 --kappa 0.5 --seed 11 --warmup 10 --collisions 60 --checkpoint-every 0.002 --quiet"
run_start() { bg run $RP --out "$W"; }
run_cont() {
    if [ -f "$W/.checkpoint" ]; then
        bg run --resume "$W" --quiet
    else
        bg run $RP --force --out "$W"
    fi
}
timed run $RP --out "$W"
mv "$W" "$T/ref"
report "run: the reference ($dur s)" "$([ "$rc" -eq 0 ] || echo "exit status $rc: $(errtext)")"
crash "run" "$K_RUN" run_start run_cont
rm -rf "$T/ref"

# --- a sweep, two points at a time ---------------------------------------
SW="sweep --N 500 --phi 0.05 --seed 5 --warmup 5 --collisions 50 --e 0.9,0.8,0.7,0.6 --jobs 2 --checkpoint-every 0.002 --quiet --out $W"
sweep_go() { bg $SW; }
timed $SW
mv "$W" "$T/ref"
report "sweep: the reference ($dur s)" "$([ "$rc" -eq 0 ] || echo "exit status $rc: $(errtext)")"
crash "sweep --jobs 2" "$K_SWEEP" sweep_go sweep_go
rm -rf "$T/ref"

# --- the paper, its grid cut short ---------------------------------------
command -v gnuplot >/dev/null 2>&1 || setup_fail "gnuplot is not installed (tools/deps.sh installs gnuplot-nox)"
PA="paper --N 64 --warmup 10 --collisions 40 --jobs 2 --quiet --out $W"
paper_go() { bg $PA; }
timed $PA
mv "$W" "$T/ref"
report "paper: the reference ($dur s)" "$([ "$rc" -eq 0 ] || echo "exit status $rc: $(errtext)")"
crash "paper (55 runs at N 64)" "$K_PAPER" paper_go paper_go

echo "kills in all: $kills"
finish
