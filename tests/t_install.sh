#!/bin/sh
# t_install.sh - make install and make uninstall: into a staging tree
# (DESTDIR, PREFIX /usr/local) every file lands where it should, the shared
# library has its versioned soname, the umbrella header and each public
# header compile alone, a 20-line C program built with `pkg-config --cflags
# --libs roughgas` creates a system and runs 1000 events, the man page has
# every command and option of the --help texts, bash completion completes;
# into a plain PREFIX the installed program finds the installed gnuplot
# scripts and the installed Python package the installed library; uninstall
# leaves no file behind. The same program and docs/api.md's example
# (examples/shear.c) build and run as C and C++; the shared library exports
# exactly the installed headers' rg-prefixed declarations; docs/api.md is
# what tools/apidoc.py writes from the headers; the man page's ENVIRONMENT
# names every ROUGHGAS_ variable the sources read.
#   usage: sh tests/t_install.sh build/roughgas   (from the repo root)
# The last line is "N passed, N failed". About 10 s once built.
set -u

. "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/.." && pwd)
command -v pkg-config >/dev/null 2>&1 || setup_fail "pkg-config is not installed"
make_tmp install
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM
# a make of our own, not the jobserver of a make test that runs us
unset MAKEFLAGS MAKELEVEL MFLAGS
mk() {
    make -C "$ROOT" --no-print-directory "$@" >"$T/make.log" 2>&1
}

S=$T/stage
P=/usr/local
V=$(sed -n 's/^#define RG_VERSION "\(.*\)"/\1/p' "$ROOT/src/lib/base/version.h")
M=${V%%.*}

# --- install into DESTDIR -----------------------------------------------
if mk install DESTDIR="$S" PREFIX="$P"; then
    ok "make install DESTDIR=... PREFIX=/usr/local"
else
    fail "make install DESTDIR=... PREFIX=/usr/local" "$(tail -c 600 "$T/make.log")"
    finish
    exit 1
fi
PYDIR=$(find "$S$P/lib" -maxdepth 3 -type d -name roughgas -path '*-packages/*' | head -n 1)
missing=""
for f in bin/roughgas lib/libroughgas.a "lib/libroughgas.so.$V" \
    include/roughgas.h include/roughgas/sim.h include/roughgas/capi.h \
    include/roughgas/run.h include/roughgas/status.h include/roughgas/version.h \
    lib/pkgconfig/roughgas.pc share/roughgas/plots/fig1a.gp \
    share/roughgas/plots/common.gp share/man/man1/roughgas.1 \
    share/bash-completion/completions/roughgas; do
    [ -f "$S$P/$f" ] || missing="$missing $f"
done
[ -n "$PYDIR" ] && [ -f "$PYDIR/__init__.py" ] && [ -f "$PYDIR/_config.py" ] ||
    missing="$missing python-package"
report "every file installed" "$missing" " missing"
report "libroughgas.so.$M -> libroughgas.so.$V, libroughgas.so -> libroughgas.so.$M" \
    "$([ "$(readlink "$S$P/lib/libroughgas.so.$M")" = "libroughgas.so.$V" ] &&
        [ "$(readlink "$S$P/lib/libroughgas.so")" = "libroughgas.so.$M" ] ||
        ls -l "$S$P/lib" | tr '\n' '|')"
soname=$(readelf -d "$S$P/lib/libroughgas.so.$V" 2>/dev/null |
    sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
report "soname libroughgas.so.$M" "$([ "$soname" = "libroughgas.so.$M" ] || echo "soname '$soname'")"
report "Python _config.py names the installed paths, not DESTDIR" \
    "$(grep -q "LIBDIR = \"$P/lib\"" "$PYDIR/_config.py" &&
        ! grep -q "$S" "$PYDIR/_config.py" || cat "$PYDIR/_config.py" | tr '\n' '|')"

# --- pkg-config and the headers -------------------------------------------
export PKG_CONFIG_PATH="$S$P/lib/pkgconfig"
export PKG_CONFIG_SYSROOT_DIR="$S"
pv=$(pkg-config --modversion roughgas 2>&1)
report "pkg-config --modversion roughgas is $V" "$([ "$pv" = "$V" ] || echo "$pv")"
CF=$(pkg-config --cflags roughgas)
LIBS=$(pkg-config --libs roughgas)
report "pkg-config --cflags --libs point into the tree" \
    "$(echo "$CF $LIBS" | grep -q -- "-L$S$P/lib" && echo "$CF" | grep -q -- "-I$S$P/include" ||
        echo "cflags '$CF' libs '$LIBS'")"
printf '#include <roughgas.h>\nint main(void) { return RG_OK; }\n' >"$T/umb.c"
gcc -std=c11 -Wall -Wextra -Werror -pedantic $CF -c "$T/umb.c" -o "$T/umb.o" 2>"$T/err"
report "<roughgas.h> alone compiles (-std=c11 -pedantic -Werror)" \
    "$([ $? -eq 0 ] || errtext)"
bad=""
for h in "$S$P"/include/roughgas/*.h; do
    printf '#include <roughgas/%s>\n' "$(basename "$h")" >"$T/one.c"
    gcc -std=c11 -Wall -Wextra -Werror $CF -fsyntax-only "$T/one.c" 2>/dev/null ||
        bad="$bad $(basename "$h")"
done
report "each installed header compiles alone" "$bad"

# --- a program against the installed library -----------------------------
cat >"$T/prog.c" <<'EOF'
#include <stdio.h>
#include <roughgas.h>
int main(void)
{
    rg_params p;
    rgs_params_default(&p);
    p.N = 1000;
    p.phi = 0.05;
    p.seed = 3;
    char err[256];
    rg_sim *s = NULL;
    if (rgs_create(&p, &s, err, sizeof err) != RG_OK) {
        fprintf(stderr, "rgs_create: %s\n", err);
        return 1;
    }
    for (int k = 0; k < 1000; k++)
        if (rgs_step(s, NULL) != RG_OK) return 1;
    int bad = rgs_check(s, err, sizeof err);
    printf("%s events %llu check %s\n", RG_VERSION,
           (unsigned long long)rgs_events(s), bad ? err : "ok");
    rgs_destroy(s);
    return bad;
}
EOF
# shellcheck disable=SC2086
gcc -std=c11 -Wall -Wextra -Werror "$T/prog.c" $CF $LIBS -o "$T/prog" 2>"$T/err"
report "the C program builds with pkg-config --cflags --libs roughgas" "$([ $? -eq 0 ] || errtext)"
out=$(LD_LIBRARY_PATH="$S$P/lib" "$T/prog" 2>&1)
report "it creates a system and runs 1000 events" \
    "$([ "$out" = "$V events 1000 check ok" ] || echo "$out")"
report "... against the shared library (NEEDED libroughgas.so.$M)" \
    "$(readelf -d "$T/prog" | grep -q "NEEDED.*\[libroughgas.so.$M\]" || echo "not linked to libroughgas.so.$M")"
# shellcheck disable=SC2086
gcc -std=c11 "$T/prog.c" $CF "$S$P/lib/libroughgas.a" -lm -o "$T/prog_static" 2>"$T/err" &&
    out2=$("$T/prog_static" 2>&1)
report "... and statically against libroughgas.a, the same output" \
    "$([ "${out2:-}" = "$out" ] || echo "${out2:-no program}: $(errtext)")"

# --- C++ callers and the exported symbols ---------------------------------
if command -v g++ >/dev/null 2>&1; then
    cp "$T/prog.c" "$T/prog.cpp"
    # shellcheck disable=SC2086
    g++ -std=c++17 -Wall -Wextra -Werror "$T/prog.cpp" $CF $LIBS -o "$T/progxx" 2>"$T/err"
    report "the same program builds as C++ (g++ -std=c++17 -Werror) and links" "$([ $? -eq 0 ] || errtext)"
    outxx=$(LD_LIBRARY_PATH="$S$P/lib" "$T/progxx" 2>&1)
    report "... and runs with the same output" "$([ "$outxx" = "$out" ] || echo "$outxx")"
else
    skip "the same program builds as C++" "g++ is not installed"
fi
# the shared library exports exactly the functions and data declared in
# the installed headers, each prefixed rg
nm -D --defined-only "$S$P/lib/libroughgas.so.$V" | awk '$2 ~ /^[TDBR]$/ { print $3 }' |
    sort -u >"$T/exported"
cat "$S$P"/include/roughgas/*.h | sed 's,/\*.*\*/,,' |
    grep -o '\brg[a-zA-Z0-9_]*[[:space:]]*(' | tr -d ' (' | sort -u >"$T/declared"
report "every exported symbol is prefixed rg" \
    "$(grep -v '^rg' "$T/exported" | head -5 | tr '\n' ' ')"
report "every exported symbol is declared in an installed header" \
    "$(comm -23 "$T/exported" "$T/declared" | head -5 | tr '\n' ' ')"
ndecl=$(wc -l <"$T/declared")
nexp=$(wc -l <"$T/exported")
report "the library exports what it declares ($nexp exported, $ndecl declared names, of which macros and types are not symbols)" \
    "$([ "$nexp" -ge $((ndecl * 3 / 4)) ] || comm -13 "$T/exported" "$T/declared" | head -8 | tr '\n' ' ')"

# --- docs/api.md and its example program ---------------------------------
if command -v python3 >/dev/null 2>&1; then
    msg=$(python3 "$ROOT/tools/apidoc.py" --check 2>&1)
    report "docs/api.md is the reference the installed headers give (tools/apidoc.py)" "$msg"
else
    skip "docs/api.md is the reference the installed headers give" "python3 is not installed"
fi
# shellcheck disable=SC2086
gcc -std=c11 -Wall -Wextra -Werror "$ROOT/examples/shear.c" $CF $LIBS -o "$T/shear" 2>"$T/err"
report "docs/api.md's example (examples/shear.c) builds against the installed library" "$([ $? -eq 0 ] || errtext)"
ex=$(LD_LIBRARY_PATH="$S$P/lib" "$T/shear" 2>&1)
# theta/T of a sheared rough gas lies between 0 and 1 whatever the sample
exok=$(echo "$ex" | awk '/^state /{s=1} /^theta\/T /{ if ($2 > 0 && $2 < 1 && $4 > 0) t=1 }
    /^Lambda /{ if ($2 > 0.2 && $2 < 0.3334) l=1 } END { print (s && t && l) ? "yes" : "no" }')
report "... and runs: a state, theta/T in (0, 1) with an error, Lambda below 1/3" \
    "$([ "$exok" = yes ] || echo "$ex" | tr '\n' ' ')"
if command -v g++ >/dev/null 2>&1; then
    cp "$ROOT/examples/shear.c" "$T/shear.cpp"
    # shellcheck disable=SC2086
    g++ -std=c++17 -Wall -Wextra -Werror "$T/shear.cpp" $CF $LIBS -o "$T/shearxx" 2>"$T/err"
    report "... and as C++, with the same output" \
        "$([ $? -eq 0 ] && [ "$(LD_LIBRARY_PATH="$S$P/lib" "$T/shearxx" 2>&1)" = "$ex" ] || errtext)"
fi

# --- the man page and completion -----------------------------------------
MAN=$S$P/share/man/man1/roughgas.1
if command -v man >/dev/null 2>&1; then
    LC_ALL=C.UTF-8 MANWIDTH=100 man --warnings -l "$MAN" >"$T/man.txt" 2>"$T/err"
    report "man -l roughgas.1 renders without warnings" \
        "$([ -s "$T/man.txt" ] && [ ! -s "$T/err" ] || errtext)"
else
    skip "man -l roughgas.1 renders without warnings" "man is not installed"
fi
# every command of --help and every option of each command's --help
cmds=$("$BIN" --help | awk '/^commands:/ { on = 1; next } /^$/ { on = 0 } on && /^  [a-z]/ { print $1 }')
nopt=0
miss=""
for c in $cmds; do
    grep -q "^\.SS \"roughgas $c" "$MAN" || miss="$miss $c"
    [ "$c" = help ] && continue
    for o in $("$BIN" "$c" --help 2>&1 | grep -oE -- '--[a-zA-Z][a-zA-Z0-9-]*' | sort -u); do
        [ "$o" = --OPTION ] && continue
        nopt=$((nopt + 1))
        # in the page dashes are written \-
        pat=$(printf '%s' "$o" | sed 's/-/\\\\-/g')
        grep -q -- "$pat" "$MAN" || miss="$miss $c:$o"
    done
done
report "man page: every command ($(echo $cmds | wc -w)) and option ($nopt) of the --help texts" "$miss" " missing"
report "man page: EXIT STATUS, FILES, ENVIRONMENT" \
    "$(for s in 'EXIT STATUS' FILES ENVIRONMENT; do grep -q "^\.SH $s" "$MAN" || echo "no $s"; done)"
# every variable the program and the Python package read is in ENVIRONMENT
envs=$(cat "$ROOT"/src/*/*.c "$ROOT"/src/lib/*/*.c "$ROOT"/python/roughgas/*.py |
    grep -o 'ROUGHGAS_[A-Z_]*' | sort -u)
report "man page: ENVIRONMENT names every ROUGHGAS_ variable read ($(echo $envs | wc -w))" \
    "$(for v in $envs; do sed -n '/^\.SH ENVIRONMENT/,/^\.SH /p' "$MAN" | grep -q "^\.B $v" || echo "$v"; done | tr '\n' ' ')"
if command -v bash >/dev/null 2>&1; then
    comp() { # WORDS...: what completing the last word offers
        bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1));
                 _roughgas; echo "${COMPREPLY[*]}"' \
            _ "$S$P/share/bash-completion/completions/roughgas" "$@"
    }
    c1=$(comp roughgas pa)
    c2=$(comp roughgas run --snap)
    c3=$(comp roughgas bench --case "")
    report "bash completion: commands, a command's options, an option's values" \
        "$([ "$c1" = paper ] && [ "$c2" = --snapshot-every ] && [ "$c3" = "a b c d e f g" ] ||
            echo "'$c1' '$c2' '$c3'")"
else
    skip "bash completion" "no bash"
fi

# --- uninstall leaves nothing ---------------------------------------------
mk uninstall DESTDIR="$S" PREFIX="$P"
report "make uninstall DESTDIR=... exits 0" "$([ $? -eq 0 ] || tail -c 300 "$T/make.log")"
left=$(find "$S" ! -type d | head -5)
report "uninstall leaves no file" "$left"

# --- an installed program and package, in a plain PREFIX --------------------
Q=$T/prefix
if mk install PREFIX="$Q"; then
    "$Q/bin/roughgas" paper --dry-run --N 64 --warmup 1 --collisions 2 \
        --out "$T/pp" >"$T/out" 2>"$T/err"
    report "the installed program finds the installed gnuplot scripts" \
        "$([ $? -eq 0 ] || errtext)"
    if /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
        py=$(cd "$T" && PYTHONDONTWRITEBYTECODE=1 \
            PYTHONPATH=$(find "$Q/lib" -maxdepth 2 -type d -name '*-packages' | head -n 1) \
            /usr/bin/python3 -c 'import roughgas
s = roughgas.Sim(N=200, phi=0.05, seed=2); s.step(1000)
print(roughgas.library_path(), roughgas.program_path(), s.events)' 2>&1)
        report "the installed Python package loads the installed library and program" \
            "$([ "$py" = "$Q/lib/libroughgas.so.$M $Q/bin/roughgas 1000" ] || echo "$py")"
    else
        skip "the installed Python package" "no numpy for /usr/bin/python3 (python3-numpy)"
    fi
    mk uninstall PREFIX="$Q"
    left=$(find "$Q" ! -type d | head -5)
    report "make uninstall PREFIX=... leaves no file" "$left"
else
    fail "make install PREFIX=..." "$(tail -c 600 "$T/make.log")"
fi

# --- PREFIX=$HOME/.local, as docs/usage.md shows: Python finds the package
# with no PYTHONPATH (the user site)
H=$T/home
mkdir -p "$H"
if /usr/bin/python3 -c 'import numpy' 2>/dev/null && HOME="$H" mk install PREFIX="$H/.local"; then
    py=$(cd "$T" && HOME="$H" PYTHONDONTWRITEBYTECODE=1 PYTHONPATH= \
        /usr/bin/python3 -c 'import roughgas; print(roughgas.__file__)' 2>&1)
    report "make install PREFIX=\$HOME/.local: /usr/bin/python3 imports it with no PYTHONPATH" \
        "$(case "$py" in "$H"/.local/lib/python3*/site-packages/roughgas/__init__.py) ;; *) echo "$py" ;; esac)"
    HOME="$H" mk uninstall PREFIX="$H/.local"
    left=$(find "$H/.local" ! -type d 2>/dev/null | head -5)
    report "make uninstall PREFIX=\$HOME/.local leaves no file" "$left"
else
    skip "make install PREFIX=\$HOME/.local" "no numpy for /usr/bin/python3, or the install failed: $(tail -c 300 "$T/make.log")"
fi

finish
