#!/bin/sh
# Runs test binaries and scripts in parallel and prints one closing line
# "N passed, N failed, N skipped" that adds up all of them.
#
#   sh tests/run.sh test "TESTS" "UNIT"   (make test)
#       tools/layers.sh; each UNIT test in build-asan/ (AddressSanitizer +
#       UBSan); each TESTS binary in build/; every tests/cli_*.sh and
#       tests/t_*.sh with build/roughgas (a new script is picked up by its
#       name alone)
#   sh tests/run.sh long "LONG"           (make check-long)
#       each LONG binary in build/ with --long (its long statistical
#       cases), and every tests/long_*.sh with build/roughgas
#
# Jobs run JOBS at a time (default: the cores, nproc), longest first; each
# job's output is printed whole when it ends ("== name (seconds)"), never
# interleaved with another's. A job counts as failed when its closing line
# is missing or it exits non-zero without a failure.
#
# Skips: every "skip NAME: why" line is shown again at the end. With
# CI=true a skip fails unless tests/allowed-skips lists it (a line
# "JOB: NAME", matched as a prefix of "JOB: NAME: why").
set -u
here=$(cd "$(dirname "$0")" && pwd)
cd "$here/.." || exit 1

# --one DIR ID: one job (run by xargs): output to DIR/ID.log, status to
# DIR/ID.rc, then the whole log printed under a lock
if [ "${1:-}" = "--one" ]; then
    d=$2
    id=$3
    label=$(sed -n 1p "$d/$id.job")
    t0=$(date +%s.%N)
    sh "$d/$id.cmd" >"$d/$id.log" 2>&1 </dev/null
    echo $? >"$d/$id.rc"
    t1=$(date +%s.%N)
    secs=$(echo "$t0 $t1" | awk '{ printf "%.1f", $2 - $1 }')
    echo "$secs" >"$d/$id.secs"
    {
        flock 9
        printf '== %s (%s s)\n' "$label" "$secs"
        cat "$d/$id.log"
    } 9>"$d/lock"
    exit 0
fi

mode=${1:-test}
d=$(mktemp -d "${TMPDIR:-/tmp}/roughgas-tests.XXXXXX") || exit 1
trap 'rm -rf "$d"' EXIT INT TERM
n=0
# add LABEL CMD...: one job (the command words are quoted for sh)
add() {
    n=$((n + 1))
    id=$(printf '%03d' "$n")
    printf '%s\n' "$1" >"$d/$id.job"
    shift
    q=
    for a in "$@"; do
        q="$q '$(printf '%s' "$a" | sed "s/'/'\\\\''/g")'"
    done
    printf 'exec%s\n' "$q" >"$d/$id.cmd"
}
ASAN="env ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1"
# the longest first (wall time measured on 2 loaded cores), so that the
# cores stay busy to the end; whatever is not named follows in list order
first="long_crash.sh long_faults.sh long_transport.sh t_faults.sh t_crash.sh cli_checkpoint.sh asan/test_checkpoint test_physics cli_paper.sh test_engine cli_sweep.sh asan/test_engine cli_analyse.sh test_checkpoint"
case $mode in
test)
    tests=${2:-}
    unit=${3:-}
    list=
    for t in $unit; do list="$list asan/$t"; done
    for t in $tests; do list="$list $t"; done
    for s in "$here"/cli_*.sh "$here"/t_*.sh; do
        [ -f "$s" ] && list="$list $(basename "$s")"
    done
    list="$list layers"
    ;;
long)
    list=
    for t in ${2:-}; do list="$list $t"; done
    for s in "$here"/long_*.sh; do
        [ -f "$s" ] && list="$list $(basename "$s")"
    done
    ;;
*)
    echo "usage: tests/run.sh test \"TESTS\" \"UNIT\" | long \"LONG\"" >&2
    exit 2
    ;;
esac
ordered=
for f in $first; do
    case " $list " in *" $f "*) ordered="$ordered $f" ;; esac
done
for t in $list; do
    case " $ordered " in *" $t "*) ;; *) ordered="$ordered $t" ;; esac
done
for t in $ordered; do
    case $t in
    layers) add "layers (tools/layers.sh)" sh tools/layers.sh ;;
    asan/*)
        # shellcheck disable=SC2086 # $ASAN is several words on purpose
        add "$t (AddressSanitizer + UBSan)" $ASAN "build-asan/${t#asan/}"
        ;;
    *.sh) add "tests/$t" sh "tests/$t" build/roughgas ;;
    *)
        if [ "$mode" = long ]; then
            add "$t --long" "build/$t" --long
        else
            add "$t" "build/$t"
        fi
        ;;
    esac
done

jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
t0=$(date +%s)
# shellcheck disable=SC2012 # the names are ours: 001.job, 002.job, ...
ls "$d" | sed -n 's/\.job$//p' | xargs -P "$jobs" -n 1 sh "$here/run.sh" --one "$d"
t1=$(date +%s)

passed=0
failed=0
skipped=0
for jf in "$d"/*.job; do
    id=$(basename "$jf" .job)
    label=$(sed -n 1p "$jf")
    log=$d/$id.log
    rc=$(cat "$d/$id.rc" 2>/dev/null || echo 127)
    line=$(grep -E '^[0-9]+ passed, [0-9]+ failed(, [0-9]+ skipped)?$' "$log" 2>/dev/null | tail -n 1)
    if [ -n "$line" ]; then
        # shellcheck disable=SC2046 # split into its words on purpose
        set -- $(echo "$line" | tr -d ',')
        p=$1
        f=$3
        s=${5:-0}
    else
        echo "$label: no closing \"N passed, N failed\" line (status $rc)"
        p=0
        f=1
        s=0
    fi
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        echo "$label exited with status $rc"
        f=1
    fi
    passed=$((passed + p))
    failed=$((failed + f))
    skipped=$((skipped + s))
    # the job's name without the decoration, for tests/allowed-skips
    job=${label%% *}
    grep '^skip ' "$log" 2>/dev/null | sed "s|^skip |$job: |" >>"$d/skips"
done
if [ -s "$d/skips" ]; then
    echo "skipped:"
    sed 's/^/  /' "$d/skips"
    if [ "${CI:-}" = true ]; then
        allowed=$(grep -v '^[[:space:]]*#' "$here/allowed-skips" 2>/dev/null | grep -v '^[[:space:]]*$')
        while IFS= read -r k; do
            okk=0
            while IFS= read -r a; do
                [ -n "$a" ] || continue
                case $k in "$a"*) okk=1 ;; esac
            done <<EOF
$allowed
EOF
            if [ "$okk" -eq 0 ]; then
                echo "FAIL (CI) a skip not in tests/allowed-skips: $k"
                failed=$((failed + 1))
            fi
        done <"$d/skips"
    fi
fi
# CPU time of every job (the children of this shell, user + system)
times >"$d/times" # here, not in $(...): a subshell has no children
cpu=$(tail -n 1 "$d/times" | awk '{
    s = 0
    for (i = 1; i <= 2; i++) { split($i, a, "m"); s += a[1] * 60 + a[2] }
    printf "%.0f", s }')
echo "$n jobs, $jobs at a time: $((t1 - t0)) s wall, $cpu s CPU"
echo "$passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ]
