#!/bin/sh
# t_pip.sh - the Python package installed as Python packages are: a fresh
# venv (with the system's site packages, for Debian's numpy and
# setuptools), `pip install --no-build-isolation --no-index` of a copy of
# python/ (its setup.py builds the library and program of this tree and
# bundles them), then, from outside the tree and with no PYTHONPATH:
# import roughgas finds the bundled library and program, Sim steps,
# `python -m roughgas --version` is the program's, pyproject.toml's version
# is the library's, docs/python.md's example runs as written, the program
# finds its bundled gnuplot scripts; pip uninstall leaves no file.
#   usage: sh tests/t_pip.sh build/roughgas   (from the repo root)
# The last line is "N passed, N failed". About 20 s once built.
set -u

. "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/.." && pwd)
PY=/usr/bin/python3
[ -x "$PY" ] || setup_fail "no $PY (Debian's python3)"
"$PY" -c 'import venv, ensurepip' 2>/dev/null ||
    setup_fail "$PY has no venv or ensurepip (tools/deps.sh installs python3-venv)"
for m in numpy setuptools matplotlib; do
    "$PY" -c "import $m" 2>/dev/null ||
        setup_fail "$PY cannot import $m (tools/deps.sh installs python3-$m)"
done
make_tmp pip
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM
unset MAKEFLAGS MAKELEVEL MFLAGS PYTHONPATH ROUGHGAS_LIB ROUGHGAS_BIN
export PYTHONDONTWRITEBYTECODE=1
V=$(sed -n 's/^#define RG_VERSION "\(.*\)"/\1/p' "$ROOT/src/lib/base/version.h")

pv=$(sed -n 's/^version = "\(.*\)"/\1/p' "$ROOT/python/pyproject.toml")
report "python/pyproject.toml's version is the library's ($V)" "$([ "$pv" = "$V" ] || echo "pyproject says '$pv'")"

"$PY" -m venv --system-site-packages "$T/venv" >"$T/venv.log" 2>&1
report "a venv with the system's site packages" "$([ -x "$T/venv/bin/python" ] || tail -c 300 "$T/venv.log")"
VPY=$T/venv/bin/python
cp -r "$ROOT/python" "$T/src"
rm -rf "$T/src/tests"
(cd "$T" && ROUGHGAS_SRC="$ROOT" "$VPY" -m pip install --no-build-isolation --no-index \
    --disable-pip-version-check -q "$T/src") >"$T/pip.log" 2>&1
report "pip install --no-build-isolation --no-index ./python" "$([ $? -eq 0 ] || tail -c 600 "$T/pip.log")"

SITE=$("$VPY" -c 'import sysconfig; print(sysconfig.get_path("purelib"))')
out=$(cd "$T" && "$VPY" -c 'import roughgas
s = roughgas.Sim(N=200, phi=0.05, seed=2)
s.step(1000)
print(roughgas.__file__, roughgas.library_path(), roughgas.program_path(), s.events)' 2>&1)
want="$SITE/roughgas/__init__.py $SITE/roughgas/_bundled/lib/libroughgas.so.0 $SITE/roughgas/_bundled/bin/roughgas 1000"
report "import roughgas from the venv: its own library and program, Sim steps" \
    "$([ "$out" = "$want" ] || echo "$out")"

out=$(cd "$T" && "$VPY" -m roughgas --version 2>&1)
report "python -m roughgas --version is the program's" "$([ "$out" = "roughgas $V" ] || echo "$out")"
(cd "$T" && "$VPY" -m roughgas run --N 8 --phi 2 >/dev/null 2>"$T/err")
rc=$?
report "python -m roughgas passes the program's exit status on (bad input: 2)" \
    "$([ $rc -eq 2 ] && grep -q '^roughgas: ' "$T/err" || echo "exit $rc: $(head -c 200 "$T/err")")"
(cd "$T" && "$VPY" -m roughgas paper --dry-run --N 64 --warmup 1 --collisions 2 \
    --out "$T/pp") >"$T/out" 2>"$T/err"
report "the bundled program finds its bundled gnuplot scripts" "$([ $? -eq 0 ] || errtext)"

# docs/python.md's example, as written, with the venv's python
"$VPY" - "$ROOT/docs/python.md" "$T/example.py" <<'PYEOF'
import re, sys
text = open(sys.argv[1]).read()
open(sys.argv[2], "w").write(re.findall(r"```python\n(.*?)```", text, re.S)[0])
PYEOF
mkdir -p "$T/ex"
(cd "$T/ex" && MPLBACKEND=Agg MPLCONFIGDIR="$T/mpl" timeout 600 "$VPY" "$T/example.py") >"$T/ex.out" 2>"$T/ex.err"
rc=$?
report "docs/python.md's example runs in the venv and draws its figure" \
    "$([ $rc -eq 0 ] && grep -q 'theta/T' "$T/ex.out" && ls "$T/ex"/*.png >/dev/null 2>&1 ||
        echo "exit $rc: $(tail -c 400 "$T/ex.err")")"
left=$(find "$T/ex" -maxdepth 2 -name 'roughgas-*' | head -3)
report "... and leaves no temporary directory behind" "$left"

"$VPY" -m pip uninstall -y -q roughgas >"$T/un.log" 2>&1
left=$(find "$SITE" -path "$SITE/roughgas*" ! -type d | head -5)
report "pip uninstall roughgas leaves no file" "$( [ -z "$left" ] || echo "$left")"
finish
