# lib.sh - what the tests/cli_*.sh scripts share: the binary under test, a
# temporary directory, and the counting of checks.
#   usage (in a script, with the binary as $1): . "$(dirname "$0")/lib.sh"
# Defines BIN (absolute), ok/fail/skip/report, make_tmp NAME (sets T),
# finish, which prints the closing "N passed, N failed, N skipped" and sets
# the status, and checks several scripts make (refuse, kill_resume). A skip is counted and shown; under CI tests/run.sh fails on
# one that tests/allowed-skips does not list.
# shellcheck shell=sh disable=SC2034

BIN=${1:-build/roughgas}
case $BIN in
/*) ;;
*) BIN=$(pwd)/$BIN ;;
esac

# setup_fail WHY: the script cannot run at all
setup_fail() {
    echo "FAIL setup: $1"
    echo "0 passed, 1 failed, 0 skipped"
    exit 1
}
[ -x "$BIN" ] || setup_fail "$BIN is not an executable"

# make_tmp NAME: a fresh temporary directory in T
make_tmp() {
    T=$(mktemp -d "${TMPDIR:-/tmp}/roughgas-$1.XXXXXX") ||
        setup_fail "mktemp -d failed"
}

passed=0
failed=0
skipped=0
ok() {
    passed=$((passed + 1))
    printf 'ok   %s\n' "$1"
}
fail() {
    failed=$((failed + 1))
    printf 'FAIL %s: %s\n' "$1" "$2"
}
skip() {
    skipped=$((skipped + 1))
    printf 'skip %s: %s\n' "$1" "$2"
}
# report NAME WHY [CONTEXT]: ok if WHY is empty, else FAIL with WHY and
# CONTEXT
report() {
    if [ -z "$2" ]; then ok "$1"; else fail "$1" "$2${3:-}"; fi
}

# one_line NAME: the last command (rg) exited 2 with exactly one line on
# stderr
one_line() {
    n=$(awk 'END { print NR }' "$T/err")
    if [ "$rc" -eq 2 ] && [ "$n" -eq 1 ]; then
        ok "$1"
    else
        fail "$1" "exit $rc, $n lines: $(head -c 300 "$T/err")"
    fi
}


# rg ARGS...: runs the program, stdout in $T/out, stderr in $T/err, status
# in rc
rc=0
rg() {
    "$BIN" "$@" >"$T/out" 2>"$T/err"
    rc=$?
}
# lines of a file, counting an unterminated last line
nlines() {
    awk 'END { print NR }' "$1"
}
# the first lines of a file (stderr by default) on one line, for messages
errtext() {
    head -c 600 "${1:-$T/err}" | tr '\n' '|'
}

# same_results A B: empty when the runs in A and B agree bit for bit
# (timing fields of summary.json aside)
same_results() {
    for f in timeseries.tsv final.xyz profile.tsv; do
        cmp -s "$1/$f" "$2/$f" || printf '%s differs; ' "$f"
    done
    if [ -f "$1/summary.json" ] && [ -f "$2/summary.json" ]; then
        grep -Ev '"(wall|cpu)_seconds"' "$1/summary.json" >"$T/sa"
        grep -Ev '"(wall|cpu)_seconds"' "$2/summary.json" >"$T/sb"
        cmp -s "$T/sa" "$T/sb" || printf 'summary.json differs beyond timing; '
    else
        printf 'a summary.json is missing; '
    fi
}
# key FILE DOTTED.KEY: a value of a JSON file (nested objects)
key() {
    python3 -c 'import json,sys
d = json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."): d = d[k]
print(d)' "$1" "$2" 2>/dev/null
}

# term_resume NAME RUN-ARGS...: a run stopped by SIGTERM once it has written
# a checkpoint, then resumed, leaves the files of an uninterrupted run
# ($T/ref and $T/term); a skip when the run ended before the signal
term_resume() {
    t_name=$1
    shift
    rg run "$@" --out "$T/ref"
    "$BIN" run "$@" --out "$T/term" >/dev/null 2>&1 &
    t_pid=$!
    t_k=0
    while [ ! -f "$T/term/.checkpoint" ] && [ $t_k -lt 400 ]; do
        sleep 0.01
        t_k=$((t_k + 1))
    done
    sleep 0.3
    kill -TERM $t_pid 2>/dev/null
    wait $t_pid
    t_rc=$?
    if [ "$t_rc" -ne 143 ]; then
        skip "$t_name" "the run ended (status $t_rc) before SIGTERM"
        return
    fi
    rg run --resume "$T/term"
    t_why=
    [ "$rc" -eq 0 ] || t_why="resume: exit status $rc: $(errtext); "
    report "$t_name" "$t_why$(same_results "$T/ref" "$T/term")"
}

finish() {
    echo "$passed passed, $failed failed, $skipped skipped"
    [ "$failed" -eq 0 ]
}

# refuse NAME PATTERN -- ARGS: status 2 and one line on stderr matching
# the ERE PATTERN
refuse() {
    r_name=$1 r_pat=$2
    shift 3
    rg "$@"
    r_why=
    [ "$rc" -eq 2 ] || r_why="exit status $rc, want 2; "
    [ "$(nlines "$T/err")" -eq 1 ] || r_why="${r_why}$(nlines "$T/err") lines on stderr; "
    head -n 1 "$T/err" | grep -Eq -- "$r_pat" || r_why="${r_why}message lacks /$r_pat/; "
    [ -n "$r_why" ] && r_why="${r_why}stderr: $(errtext)"
    report "$r_name" "$r_why"
}

# kill_resume WHAT NAME ARGS...: the run ARGS to its end in $T/ref$NAME,
# and again in $T/kill$NAME killed (SIGKILL) once its first checkpoint is
# written, then resumed: the same bits
kill_resume() {
    kr_what=$1 kr_name=$2
    shift 2
    rg run "$@" --out "$T/ref$kr_name"
    why=
    [ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
    report "the $kr_what reference run completes" "$why"
    "$BIN" run "$@" --checkpoint-every 0.005 --out "$T/kill$kr_name" >"$T/bg.out" 2>"$T/bg.err" &
    pid=$!
    k=0
    while [ ! -f "$T/kill$kr_name/.checkpoint" ] && [ $k -lt 500 ]; do
        sleep 0.02
        k=$((k + 1))
    done
    sleep 0.1
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
    krc=$?
    if [ "$krc" -ne 137 ]; then
        skip "a killed $kr_what run resumes with the same bits" "the run ended before the kill (status $krc)"
        return
    fi
    rg run --resume "$T/kill$kr_name"
    why=
    [ "$rc" -eq 0 ] || why="resume: exit status $rc, stderr: $(errtext); "
    cmp -s "$T/ref$kr_name/profile_y.tsv" "$T/kill$kr_name/profile_y.tsv" || why="${why}profile_y.tsv differs; "
    report "a killed $kr_what run resumes with the same bits" "$why$(same_results "$T/ref$kr_name" "$T/kill$kr_name")"
}
