#!/bin/sh
# tools/layers.sh - the layers of the source tree, checked. In order, each
# folder a layer that may include only its own headers and those of the
# layers before it (and the system's):
#   src/lib/base src/lib/engine src/lib/analysis src/lib/io src/lib/run
#                 the library, libroughgas
#   src/app       the application (sweeps, the paper's study), not installed
#   src/cli       the command line
# and no module (a .c/.h pair) includes, through any chain, itself. A file
# named <m>_<part> that has no partner of its own (an internal header such
# as sim_impl.h, a source such as sim_raw.c) is a part of module <m> when
# <m>.h sits beside it.
# Prints one line per violation and a closing "N passed, N failed".
set -u
cd "$(dirname "$0")/.." || exit 1
ORDER="lib/base lib/engine lib/analysis lib/io lib/run app cli"
# rank DIR: the position of a layer in ORDER (0 when it is not a layer)
rank() {
    i=0
    for l in $ORDER; do
        i=$((i + 1))
        [ "$l" = "$1" ] && { echo "$i"; return; }
    done
    echo 0
}
# module FILE: the module a file belongs to
module() {
    b=$(basename "$1" | sed 's/\.[ch]$//')
    d=$(dirname "$1")
    p=${b%%_*}
    case $1 in *.c) other=$d/$b.h ;; *) other=$d/$b.c ;; esac
    if [ "$p" != "$b" ] && [ -f "$d/$p.h" ] && [ ! -f "$other" ]; then
        echo "$p"
    else
        echo "$b"
    fi
}
bad=0
edges=$(mktemp)
trap 'rm -f "$edges"' EXIT
for layer in $ORDER; do
    lr=$(rank "$layer")
    for f in src/$layer/*.[ch]; do
        [ -f "$f" ] || continue
        mod=$(module "$f")
        for inc in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$f"); do
            # the layer that holds the header (a name is unique in the tree)
            hl=
            for l in $ORDER; do
                [ -f "src/$l/$inc" ] && { hl=$l; break; }
            done
            if [ -z "$hl" ]; then
                echo "layers: $f includes \"$inc\", which is in no layer"
                bad=$((bad + 1))
                continue
            fi
            if [ "$(rank "$hl")" -gt "$lr" ]; then
                echo "layers: $f (layer $layer) includes \"$inc\" of the later layer $hl"
                bad=$((bad + 1))
                continue
            fi
            dep="$hl/$(module "src/$hl/$inc")"
            [ "$dep" = "$layer/$mod" ] || echo "$layer/$mod $dep" >>"$edges"
        done
    done
done
# a header name used twice would make the includes ambiguous
dups=$(for l in $ORDER; do ls "src/$l" 2>/dev/null; done | grep '\.h$' | sort | uniq -d)
if [ -n "$dups" ]; then
    echo "layers: header names used in two layers: $dups" | tr '\n' ' '
    echo
    bad=$((bad + 1))
fi
if ! out=$(tsort "$edges" 2>&1 >/dev/null) || [ -n "$out" ]; then
    echo "layers: include cycle: $out" | tr '\n' ' '
    echo
    bad=$((bad + 1))
fi
if [ "$bad" -eq 0 ]; then
    echo "ok   layers: each of $ORDER includes only itself and the layers before it, no include cycle"
    echo "1 passed, 0 failed"
else
    echo "0 passed, $bad failed"
    exit 1
fi
