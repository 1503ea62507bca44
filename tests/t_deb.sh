#!/bin/sh
# t_deb.sh - make deb: four packages (roughgas, libroughgas0,
# libroughgas-dev, python3-roughgas), each with the files and dependencies
# it should have (bash-completion a dependency of the program). Under CI
# (root, CI=true) or with RG_TEST_APT=1 they are installed for real with
# `apt-get install ./build/deb/*.deb`, used (the program, a C program built
# with pkg-config, /usr/bin/python3 importing the package), and removed
# again; otherwise that part is a skip.
#   usage: sh tests/t_deb.sh build/roughgas   (from the repo root)
# The last line is "N passed, N failed".
set -u

. "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/.." && pwd)
command -v dpkg-deb >/dev/null 2>&1 || setup_fail "no dpkg-deb (not a Debian system)"
make_tmp deb
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM
unset MAKEFLAGS MAKELEVEL MFLAGS
V=$(sed -n 's/^#define RG_VERSION "\(.*\)"/\1/p' "$ROOT/src/lib/base/version.h")
MA=$(gcc -print-multiarch)
D=$T/deb
# tools/deb.sh writes build/deb/ of the tree; a copy of its output is tested
make -C "$ROOT" --no-print-directory deb >"$T/make.log" 2>&1
report "make deb exits 0" "$([ $? -eq 0 ] || tail -c 400 "$T/make.log")"
mkdir -p "$D"
cp "$ROOT"/build/deb/*.deb "$D"/ 2>/dev/null
has() { # PKG PATH...: the package holds every PATH
    f=$D/$1_$V-1_$(dpkg --print-architecture).deb
    [ -f "$f" ] || { echo "no $f"; return; }
    list=$(dpkg-deb -c "$f" | awk '{ print $6 }' | sed 's,^\./,/,; s,/$,,')
    shift
    for p in "$@"; do
        echo "$list" | grep -qx "$p" || echo "$p missing"
    done
}
dep() { # PKG WORD: its Depends names WORD
    f=$D/$1_$V-1_$(dpkg --print-architecture).deb
    dpkg-deb -f "$f" Depends 2>/dev/null | tr ',' '\n' | grep -q "^ *$2\b" || echo "Depends: $(dpkg-deb -f "$f" Depends 2>&1)"
}
report "roughgas: the program, man page, plot scripts, completion" \
    "$(has roughgas /usr/bin/roughgas /usr/share/man/man1/roughgas.1 \
        /usr/share/roughgas/plots/fig1b.gp /usr/share/bash-completion/completions/roughgas)"
report "roughgas depends on bash-completion and libinih1" "$(dep roughgas bash-completion)$(dep roughgas libinih1)"
report "libroughgas0: the shared library under its soname" \
    "$(has libroughgas0 "/usr/lib/$MA/libroughgas.so.$V" "/usr/lib/$MA/libroughgas.so.0")"
report "libroughgas-dev: headers, static library, roughgas.pc, the .so link; depends on libroughgas0" \
    "$(has libroughgas-dev /usr/include/roughgas.h /usr/include/roughgas/sim.h "/usr/lib/$MA/libroughgas.a" \
        "/usr/lib/$MA/libroughgas.so" "/usr/lib/$MA/pkgconfig/roughgas.pc")$(dep libroughgas-dev libroughgas0)"
report "python3-roughgas: the package for /usr/bin/python3; depends on python3-numpy" \
    "$(has python3-roughgas /usr/lib/python3/dist-packages/roughgas/__init__.py \
        /usr/lib/python3/dist-packages/roughgas/_config.py)$(dep python3-roughgas python3-numpy)"
pc=$(dpkg-deb --fsys-tarfile "$D/libroughgas-dev_$V-1_$(dpkg --print-architecture).deb" |
    tar -xO "./usr/lib/$MA/pkgconfig/roughgas.pc" 2>/dev/null)
report "roughgas.pc points at /usr" "$(echo "$pc" | grep -q "^libdir=/usr/lib/$MA" || echo "$pc" | head -3 | tr '\n' ' ')"

if [ "$(id -u)" -eq 0 ] && { [ "${CI:-}" = true ] || [ "${RG_TEST_APT:-}" = 1 ]; } &&
    command -v apt-get >/dev/null 2>&1; then
    PKGS="roughgas libroughgas0 libroughgas-dev python3-roughgas"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq -o DPkg::Lock::Timeout=300 "$D"/*.deb >"$T/apt.log" 2>&1
    report "apt-get install ./build/deb/*.deb" "$([ $? -eq 0 ] || tail -c 500 "$T/apt.log")"
    out=$(cd "$T" && /usr/bin/roughgas --version 2>&1)
    report "the installed /usr/bin/roughgas runs" "$([ "$out" = "roughgas $V" ] || echo "$out")"
    # shellcheck disable=SC2046
    gcc -std=c11 -Wall -Werror "$ROOT/examples/shear.c" $(pkg-config --cflags --libs roughgas) \
        -o "$T/shear" 2>"$T/err" && "$T/shear" >"$T/shear.out" 2>&1
    report "examples/shear.c builds with pkg-config against the package and runs" \
        "$([ $? -eq 0 ] && grep -q '^theta/T' "$T/shear.out" || errtext)"
    out=$(cd "$T" && PYTHONPATH= ROUGHGAS_LIB= ROUGHGAS_BIN= /usr/bin/python3 -c 'import roughgas
s = roughgas.Sim(N=200, phi=0.05, seed=2); s.step(1000)
print(roughgas.library_path(), roughgas.program_path(), s.events)' 2>&1)
    report "/usr/bin/python3 imports the packaged roughgas: its library and program" \
        "$([ "$out" = "/usr/lib/$MA/libroughgas.so.0 /usr/bin/roughgas 1000" ] || echo "$out")"
    # shellcheck disable=SC2086
    DEBIAN_FRONTEND=noninteractive apt-get remove -y -qq -o DPkg::Lock::Timeout=300 $PKGS >"$T/rm.log" 2>&1
    left=$(for p in $PKGS; do dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null | grep -q '^install ok installed' && echo "$p"; done)
    report "apt-get remove takes them away again" "$left"
else
    skip "apt install of the packages" "needs root and CI=true or RG_TEST_APT=1 (it installs into /usr)"
fi
finish
