#!/bin/sh
# tools/deb.sh - Debian packages of roughgas (make deb), into build/deb/:
#   roughgas          the program, its man page, the gnuplot scripts, bash
#                     completion (with bash-completion as a dependency)
#   libroughgas0      the shared library (soname libroughgas.so.0)
#   libroughgas-dev   the headers, the static library, roughgas.pc and the
#                     link libroughgas.so
#   python3-roughgas  the Python package, for Debian's python3
# Each from one `make install DESTDIR=... PREFIX=/usr` with the library in
# the multiarch folder; dependencies on system libraries from
# dpkg-shlibdeps where it is installed (dpkg-dev), else written out.
#   usage: sh tools/deb.sh   (from the repo root, after make)
# Install them with: apt install ./build/deb/*.deb
set -eu
cd "$(dirname "$0")/.." || exit 1
V=$(sed -n 's/^#define RG_VERSION "\(.*\)"/\1/p' src/lib/base/version.h)
REV=1
ARCH=$(dpkg --print-architecture)
MA=$(gcc -print-multiarch)
OUT=build/deb
ST=$OUT/stage
rm -rf "$OUT"
mkdir -p "$ST"
unset MAKEFLAGS MAKELEVEL MFLAGS
make --no-print-directory install DESTDIR="$PWD/$ST" PREFIX=/usr \
    LIBDIR=/usr/lib/$MA PYDIR=/usr/lib/python3/dist-packages >"$OUT/install.log" 2>&1 || {
    tail -n 20 "$OUT/install.log" >&2
    echo "deb.sh: make install into the stage failed" >&2
    exit 1
}
# the soname's system dependencies of a binary, from dpkg-shlibdeps when
# dpkg-dev is there (it needs a debian/control of its own), else FALLBACK
shlibs() {
    bin=$1
    fallback=$2
    if command -v dpkg-shlibdeps >/dev/null 2>&1; then
        d=$(mktemp -d)
        mkdir -p "$d/debian"
        printf 'Source: x\n\nPackage: x\nArchitecture: any\n' >"$d/debian/control"
        deps=$(cd "$d" && dpkg-shlibdeps -O "$OLDPWD/$bin" 2>/dev/null |
            sed -n 's/^shlibs:Depends=//p')
        rm -rf "$d"
        [ -n "$deps" ] && { echo "$deps"; return; }
    fi
    echo "$fallback"
}
# pkg NAME SECTION DEPENDS DESCRIPTION PATH...: one package of those staged paths
pkg() {
    name=$1 section=$2 depends=$3 desc=$4
    shift 4
    r=$OUT/$name
    mkdir -p "$r/DEBIAN"
    for p in "$@"; do
        mkdir -p "$r/$(dirname "$p")"
        cp -a "$ST/$p" "$r/$p"
    done
    size=$(du -sk "$r" | cut -f1)
    {
        echo "Package: $name"
        echo "Version: $V-$REV"
        echo "Architecture: $ARCH"
        echo "Maintainer: roughgas developers <roughgas@localhost>"
        echo "Installed-Size: $size"
        echo "Section: $section"
        echo "Priority: optional"
        [ -n "$depends" ] && echo "Depends: $depends"
        echo "Homepage: https://localhost/roughgas"
        echo "Description: $desc"
        echo " roughgas simulates rough, inelastic hard spheres by event-driven"
        echo " molecular dynamics: uniform shear flow through Lees-Edwards"
        echo " boundaries, free cooling, Coulomb friction, mixtures and"
        echo " polydispersity, and the analysis of the runs."
    } >"$r/DEBIAN/control"
    dpkg-deb --build --root-owner-group "$r" "$OUT/${name}_$V-${REV}_$ARCH.deb" >/dev/null
}
L=usr/lib/$MA
P=usr/lib/python3/dist-packages
# the Python package finds the library and program where these put them
printf '# written by tools/deb.sh\nLIBDIR = "/%s"\nBINDIR = "/usr/bin"\nPLOTS = "/usr/share/roughgas/plots"\n' \
    "$L" >"$ST/$P/roughgas/_config.py"
rm -rf "$ST/$P/roughgas/__pycache__"
# the shared library's package runs ldconfig when installed or removed
mkdir -p "$OUT/libroughgas0/DEBIAN"
printf 'activate-noawait ldconfig\n' >"$OUT/libroughgas0/DEBIAN/triggers"
pkg libroughgas0 libs "$(shlibs "$ST/$L/libroughgas.so.$V" "libc6 (>= 2.34), libhdf5-103-1")" \
    "rough inelastic hard spheres by event-driven MD - shared library" \
    "$L/libroughgas.so.$V" "$L/libroughgas.so.0"
pkg libroughgas-dev libdevel "libroughgas0 (= $V-$REV), libhdf5-dev" \
    "rough inelastic hard spheres by event-driven MD - development files" \
    usr/include/roughgas.h usr/include/roughgas "$L/libroughgas.a" "$L/libroughgas.so" \
    "$L/pkgconfig/roughgas.pc"
pkg roughgas science "$(shlibs "$ST/usr/bin/roughgas" "libc6 (>= 2.34), libinih1 (>= 53), libhdf5-103-1"), bash-completion, gnuplot-nox | gnuplot" \
    "rough inelastic hard spheres by event-driven MD - the program" \
    usr/bin/roughgas usr/share/man/man1/roughgas.1 usr/share/roughgas \
    usr/share/bash-completion/completions/roughgas
pkg python3-roughgas python "python3, python3-numpy, python3-h5py, libroughgas0 (= $V-$REV), roughgas (= $V-$REV)" \
    "rough inelastic hard spheres by event-driven MD - Python package" \
    "$P/roughgas"
rm -rf "$ST"
for n in libroughgas0 libroughgas-dev roughgas python3-roughgas; do rm -rf "${OUT:?}/$n"; done
ls "$OUT"/*.deb
