#!/bin/sh
# Runs every test binary and script, then prints one closing line
# "N passed, N failed" that adds up all of them.
#   $1: test binaries in build/ (optimised), $2: unit tests also in build-asan/
set -u
tests="$1"
unit="$2"
passed=0
failed=0
log=$(mktemp)
run_one() {
    label=$1
    shift
    printf '== %s\n' "$label"
    "$@" >"$log" 2>&1
    rc=$?
    cat "$log"
    line=$(grep -E '^[0-9]+ passed, [0-9]+ failed' "$log" | tail -n 1)
    if [ -n "$line" ]; then
        p=$(echo "$line" | sed -E 's/^([0-9]+) passed, ([0-9]+) failed.*/\1/')
        f=$(echo "$line" | sed -E 's/^([0-9]+) passed, ([0-9]+) failed.*/\2/')
    else
        p=0
        f=1
    fi
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
        echo "$label exited with status $rc"
        f=1
    fi
    passed=$((passed + p))
    failed=$((failed + f))
}
run_one "layers (tools/layers.sh)" sh tools/layers.sh
for t in $unit; do
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
        run_one "$t (AddressSanitizer + UBSan)" "build-asan/$t"
done
for t in $tests; do
    run_one "$t" "build/$t"
done
for s in tests/cli_*.sh; do
    [ -f "$s" ] && run_one "$s" sh "$s" build/roughgas
done
rm -f "$log"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
