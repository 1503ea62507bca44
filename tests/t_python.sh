#!/bin/sh
# t_python.sh - the Python package (python/roughgas) with python3-pytest:
# python/tests/ (the same event stream from Python as from C, load reads
# every file a run writes, errors carry the library's message, run and
# sweep, the docs/python.md example). Debian's /usr/bin/python3 with
# python3-numpy, python3-pytest and python3-matplotlib (tools/deps.sh;
# python3-pandas too, without which the pandas cases skip);
# the shared library of the tree (make shared).
#   usage: sh tests/t_python.sh build/roughgas   (from the repo root)
# Prints pytest's summary, a line "skip FILE:LINE: why" for each skipped
# pytest case (so tests/run.sh lists it and, under CI, holds it against
# tests/allowed-skips), then "N passed, N failed, N skipped" (pytest's
# counts).
set -u

. "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/.." && pwd)
PY=/usr/bin/python3
[ -x "$PY" ] || setup_fail "no $PY (Debian's python3)"
for m in numpy pytest matplotlib; do
    "$PY" -c "import $m" 2>/dev/null ||
        setup_fail "$PY cannot import $m (tools/deps.sh installs python3-$m)"
done
[ -e "$ROOT/build/libroughgas.so.0" ] ||
    setup_fail "no build/libroughgas.so.0 (make shared)"
make_tmp python
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

# the tree's library and program, whatever is installed; no bytecode or
# pytest cache written into the tree
cd "$ROOT" || setup_fail "cd $ROOT"
ROUGHGAS_LIB="$ROOT/build/libroughgas.so.0" ROUGHGAS_BIN="$BIN" \
    PYTHONDONTWRITEBYTECODE=1 MPLBACKEND=Agg MPLCONFIGDIR="$T/mpl" \
    "$PY" -m pytest -q -p no:cacheprovider --basetemp="$T/pytest" \
    -o console_output_style=classic -rfEs python/tests >"$T/log" 2>&1
rc=$?
cat "$T/log"
line=$(grep -E '^=* *[0-9]+ (passed|failed|error)' "$T/log" | tail -n 1)
[ -n "$line" ] || line=$(grep -E '[0-9]+ (passed|failed)' "$T/log" | tail -n 1)
count() { # WORD: the number before WORD in pytest's summary line
    echo "$line" | tr ',=' '  ' |
        awk -v w="$1" '{ for (i = 2; i <= NF; i++) if ($i ~ "^" w) n += $(i - 1) } END { print n + 0 }'
}
passed=$(count passed)
failed=$(count failed)
errors=$(count error)
skipped=$(count skipped)
# pytest -rs: "SKIPPED [n] python/tests/test_x.py:12: why", one a reason
sed -n 's/^SKIPPED \[[0-9]*\] /skip /p' "$T/log"
passed=${passed:-0}
failed=$((${failed:-0} + ${errors:-0}))
if [ "$rc" -ne 0 ] && [ "$failed" -eq 0 ]; then
    echo "FAIL pytest: exit status $rc"
    failed=1
fi
finish
