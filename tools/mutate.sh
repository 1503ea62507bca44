#!/bin/sh
# mutate.sh - the mutation score: each entry of tests/mutations/ changes one
# line of the source, and the tests it names must fail on the changed code.
#
#   sh tools/mutate.sh [DIR]        (make mutate; DIR = tests/mutations)
#   MUT=name sh tools/mutate.sh     (make mutate MUT=name: one entry)
#
# An entry is a file DIR/NAME.mut of "key: value" lines (a line starting
# with # is a comment; the value is everything after the key, its colon
# and one space, kept byte for byte, leading blanks included):
#
#   file: src/lib/run/run_result.c        the source file, from the root
#   before:     int flat = flatT && flatth && flatL;
#   after:     int flat = flatT && flatL;
#   tests: test_steady test_summary:case_a,case_b cli_basic.sh
#   what: runs whose spins still relax are called steady
#
# `before` must equal exactly one line of the file (else the entry is
# broken); `after` replaces it (an empty `after:` deletes the line). Each
# word of `tests` is a test that must fail on the mutated code:
#   test_X              build/test_X, every case of its quick table
#   test_X:a,b          build/test_X run with the cases a and b only
#   NAME.sh             sh tests/NAME.sh build/roughgas
#   NAME.sh:V=x,W=y     the same with the variables V=x and W=y set
# The entry is caught when every listed test fails (a non-zero exit); it
# is missed when any of them passes, and broken when the line is not found
# exactly once, the line after equals it, the mutated code does not
# build, or a key is missing.
#
# Steps: each listed test is first run on the unmutated tree (a test that
# fails there stops the harness: it would catch everything). Then for
# each entry: the file is saved aside, rewritten with the mutation, only
# the targets its tests need are rebuilt (nice make -j2), its tests run,
# and the file is put back. A test that runs more than ten times as long
# as on the unmutated tree (at least 30 s, at most MUT_TIMEOUT, 600 s) is
# stopped and counts as failed, shown "(timeout)". MUT_LOGS=DIR keeps each
# test's output on each mutant there. The restored file gets a fresh mtime, newer than the
# objects built from the mutation, so that make rebuilds them; at the end
# those targets are rebuilt from the restored sources. A trap restores the
# file on any exit, Ctrl-C and kill included; the run fails if the tree's
# `git status` differs from the one it started with.
#
# Prints one row per entry (entry, caught/MISSED/broken, the tests that
# failed, seconds) and the closing line "caught N / total M"; exits
# non-zero when any entry is missed or broken.
# shellcheck disable=SC2086,SC2046 # lists of tests and targets split on purpose
set -u
here=$(cd "$(dirname "$0")" && pwd)
cd "$here/.." || exit 2
dir=${1:-tests/mutations}
one=${MUT:-}
tmo_max=${MUT_TIMEOUT:-600}
J=${MUT_JOBS:-2}

w=$(mktemp -d "${TMPDIR:-/tmp}/roughgas-mutate.XXXXXX") || exit 2
saved_file= # the source file now mutated (empty when none is)
restore() {
    if [ -n "$saved_file" ]; then
        cp "$w/orig" "$saved_file" && touch "$saved_file"
        saved_file=
    fi
}
trap 'restore; rm -rf "$w"' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM HUP

git_state() {
    git status --porcelain 2>/dev/null >"$1" || : >"$1"
}
git_state "$w/git0"

# key FILE KEY: the value of the first "KEY: " line of FILE (status 1 if
# there is none); the value is printed exactly, without a newline added
key() {
    awk -v k="$2" '
        BEGIN { n = length(k) + 2 }
        substr($0, 1, n) == k ": " { printf "%s", substr($0, n + 1); f = 1; exit }
        $0 == k ":" { f = 1; exit }
        END { exit !f }' "$1"
}

if [ -n "$one" ]; then
    entries=$dir/$one.mut
    [ -f "$entries" ] || { echo "mutate: no entry $entries" >&2; exit 2; }
else
    entries=$(ls "$dir"/*.mut 2>/dev/null)
    [ -n "$entries" ] || { echo "mutate: no entries in $dir" >&2; exit 2; }
fi

# targets WORDS: the make targets the tests need
targets() {
    t=
    for x in "$@"; do
        case $x in
        *.sh*) t="$t build/roughgas build/faultshim.so" ;;
        *) t="$t build/${x%%:*}" ;;
        esac
    done
    printf '%s\n' $t | sort -u | tr '\n' ' '
}

# run_test WORD LOG: runs one test word, status 0 when it passed
run_test() {
    x=$1
    case $x in
    *.sh*)
        s=${x%%:*}
        vars=
        case $x in *:*) vars=$(printf '%s' "${x#*:}" | tr ',' ' ') ;; esac
        env $vars nice timeout "$tmo" sh "tests/$s" build/roughgas >"$2" 2>&1
        ;;
    *:*)
        cases=$(printf '%s' "${x#*:}" | tr ',' ' ')
        nice timeout "$tmo" "build/${x%%:*}" $cases >"$2" 2>&1
        ;;
    *) nice timeout "$tmo" "build/$x" >"$2" 2>&1 ;;
    esac
}

# every entry's tests, once each, and every target they need
all_tests=
for e in $entries; do
    all_tests="$all_tests $(key "$e" tests)"
done
uniq_tests=$(printf '%s\n' $all_tests | sort -u | tr '\n' ' ')
all_targets=$(targets $uniq_tests)

now() { date +%s.%N; }
t_start=$(now)
echo "mutate: building $all_targets"
if ! nice make -j"$J" $all_targets >"$w/build.log" 2>&1; then
    tail -n 20 "$w/build.log"
    echo "mutate: the unmutated tree does not build" >&2
    exit 2
fi
echo "mutate: the tests on the unmutated tree: $uniq_tests"
tmo=$tmo_max
for x in $uniq_tests; do
    b0=$(now)
    if ! run_test "$x" "$w/base.log"; then
        tail -n 20 "$w/base.log"
        echo "mutate: $x fails on the unmutated tree" >&2
        exit 2
    fi
    echo "$x $b0 $(now)" | awk '{ print $1, $3 - $2 }' >>"$w/base.times"
done

# the time limit of test x on a mutant: ten times its time on the
# unmutated tree, at least 30 s, at most MUT_TIMEOUT
limit() {
    awk -v x="$1" -v m="$tmo_max" '$1 == x {
        t = 10 * $2; if (t < 30) t = 30; if (t > m) t = m
        printf "%.0f", t }' "$w/base.times"
}

n=0
caught=0
printf '%-28s %-7s %6s  %s\n' entry result secs "failed (passed)"
for e in $entries; do
    n=$((n + 1))
    name=$(basename "$e" .mut)
    t0=$(now)
    res=broken
    why=
    if ! file=$(key "$e" file) || ! before=$(key "$e" before) ||
        ! after=$(key "$e" after) || ! tests=$(key "$e" tests) ||
        ! key "$e" what >/dev/null || [ -z "$tests" ]; then
        why="a key (file, before, after, tests, what) is missing"
    elif [ "$before" = "$after" ]; then
        why="the line after is the line before"
    elif [ ! -f "$file" ]; then
        why="no file $file"
    else
        hits=$(B="$before" awk '$0 == ENVIRON["B"] { n++ } END { print n + 0 }' "$file")
        if [ "$hits" -ne 1 ]; then
            why="the line before matches $hits lines of $file"
        fi
    fi
    if [ -z "$why" ]; then
        cp "$file" "$w/orig"
        saved_file=$file
        B="$before" A="$after" awk '
            $0 == ENVIRON["B"] { if (ENVIRON["A"] != "") print ENVIRON["A"]; next }
            { print }' "$w/orig" >"$w/mutant"
        cp "$w/mutant" "$file"
        if ! nice make -j"$J" $(targets $tests) >"$w/build.log" 2>&1; then
            why="the mutated code does not build: $(grep -m 1 'error' "$w/build.log")"
        else
            failed=
            passed=
            for x in $tests; do
                tmo=$(limit "$x")
                if run_test "$x" "$w/test.log"; then
                    passed="$passed $x"
                elif [ $? -eq 124 ]; then
                    failed="$failed $x(timeout)"
                else
                    failed="$failed $x"
                fi
                [ -z "${MUT_LOGS:-}" ] ||
                    cp "$w/test.log" "$MUT_LOGS/$name.$(printf '%s' "$x" | tr '/:,=' '____').log"
            done
            if [ -z "$passed" ]; then
                res=caught
                caught=$((caught + 1))
                why=${failed# }
            else
                res=MISSED
                why="${failed# } (${passed# })"
            fi
        fi
        restore
    fi
    t1=$(now)
    printf '%-28s %-7s %6.0f  %s\n' "$name" "$res" \
        "$(echo "$t0 $t1" | awk '{ print $2 - $1 }')" "$why"
done

echo "mutate: rebuilding from the restored sources"
nice make -j"$J" $all_targets >"$w/build.log" 2>&1 ||
    echo "mutate: the restored tree does not build" >&2
git_state "$w/git1"
status=0
if ! cmp -s "$w/git0" "$w/git1"; then
    echo "mutate: the tree's git status changed:" >&2
    diff "$w/git0" "$w/git1" >&2
    status=2
fi
t_end=$(now)
echo "caught $caught / total $n ($(echo "$t_start $t_end" | awk '{ printf "%.0f", $2 - $1 }') s)"
[ "$caught" -eq "$n" ] || status=1
exit $status
