#!/bin/sh
# tools/layers.sh - the layers of the source tree, checked:
#   src/lib  the library: includes only its own headers (and the system's)
#   src/cli  the command line: includes the library and its own headers
# and no module (a .c/.h pair) includes, through any chain, itself.
# Prints one line per violation and a closing "N passed, N failed".
set -u
cd "$(dirname "$0")/.." || exit 1
bad=0
edges=$(mktemp)
trap 'rm -f "$edges"' EXIT
for f in src/lib/*.[ch] src/cli/*.[ch]; do
    layer=$(basename "$(dirname "$f")")
    mod=$(basename "$f" | sed 's/\.[ch]$//')
    for inc in $(sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$f"); do
        if [ -f "src/lib/$inc" ]; then
            :
        elif [ -f "src/$layer/$inc" ] && [ "$layer" = cli ]; then
            :
        else
            echo "layers: $f includes \"$inc\", which is not below it"
            bad=$((bad + 1))
            continue
        fi
        if [ -f "src/lib/$inc" ]; then dl=lib; else dl=cli; fi
        dep="$dl/$(echo "$inc" | sed 's/\.[ch]$//')"
        [ "$dep" = "$layer/$mod" ] || echo "$layer/$mod $dep" >>"$edges"
    done
done
if ! out=$(tsort "$edges" 2>&1 >/dev/null) || [ -n "$out" ]; then
    echo "layers: include cycle: $out" | tr '\n' ' '
    echo
    bad=$((bad + 1))
fi
if [ "$bad" -eq 0 ]; then
    echo "ok   layers: src/lib includes only itself, no include cycle"
    echo "1 passed, 0 failed"
else
    echo "0 passed, $bad failed"
    exit 1
fi
