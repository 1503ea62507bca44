#!/bin/sh
# cli_box.sh - boxes of three sides from the command line (--box LX,LY,LZ):
# N from phi or phi from N, the pressure of a dilute elastic gas at the
# box's true volume, a gravitating column's weight on the floor per unit
# of the floor's area, the density profile's integral, final.xyz carrying
# the box to --from and to the Python reader, a killed run resumed with
# the same bits, and one clear line for each impossible box.
#   usage: sh tests/cli_box.sh build/roughgas   (from the repo root)
# Each check prints "ok   name", "FAIL name: details" or "skip name: why";
# the last line is "N passed, N failed, N skipped".
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
make_tmp box
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

PY=
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3


# json KEY FILE: a number of summary.json by its Python path
json() {
    $PY -c "import json,sys; d=json.load(open(sys.argv[2])); print(eval('d' + sys.argv[1]))" "$1" "$2"
}

# ------------------------------------------------------------------
# impossible boxes

refuse "a box of two sides" "--box '10,10'.*three sides" -- run --box 10,10 --shear 0 --out "$T/x"
refuse "a box with both N and phi" "both --N and --phi" -- run --box 10,10,10 --N 100 --phi 0.1 --shear 0 --out "$T/x"
refuse "a box too small for N" "cannot hold N = 100" -- run --box 4,4,4 --N 100 --shear 0 --out "$T/x"
refuse "a box of unequal x and y sides under shear" "x and y sides must be equal" -- run --box 20,10,20 --N 200 --shear 1 --out "$T/x"
refuse "a mixture's box without N" "mixture.*give --N" -- run --box 20,10,20 --species a:0.5,b:0.5:1.5 --shear 0 --out "$T/x"
refuse "a box side out of range" "box-z" -- run --box-x 10 --box-y 10 --box-z -1 --shear 0 --out "$T/x"

if [ -z "$PY" ]; then
    skip "box runs" "no /usr/bin/python3 to read summary.json"
    finish
fi

# ------------------------------------------------------------------
# a periodic box of three sides: N from phi, Z at the box's volume

rg run --box 30,8,15 --phi 0.05 --shear 0 --e 1 --beta -1 --seed 3 \
    --warmup 20 --collisions 400 --quiet --out "$T/long"
why=
if [ "$rc" -ne 0 ]; then
    why="exit status $rc, stderr: $(errtext)"
else
    why=$($PY - "$T/long/summary.json" <<'EOF'
import json, math, sys
d = json.load(open(sys.argv[1]))
why = []
N = round(0.05 * 30 * 8 * 15 / (math.pi / 6))
if d["N"] != N: why.append("N %s, want %d" % (d["N"], N))
phi = N * math.pi / 6 / (30 * 8 * 15)
if abs(d["phi"] / phi - 1) > 1e-12: why.append("phi %r, want %r" % (d["phi"], phi))
if d["box"] != {"x": 30, "y": 8, "z": 15}: why.append("box %s" % d["box"])
# elastic smooth spheres: Z = 1 + 4 phi chi, Carnahan-Starling
chi = (1 - phi / 2) / (1 - phi) ** 3
Z = 1 + 4 * phi * chi
if abs(d["Z"] / Z - 1) > 0.02: why.append("Z %g, Carnahan-Starling %g" % (d["Z"], Z))
print("; ".join(why))
EOF
)
fi
report "a box of three sides: N from phi, Z of its volume" "$why"

# ------------------------------------------------------------------
# a gravitating column between flat walls: the floor holds the weight

rg run --box 14,10,9 --N 400 --shear 0 --walls flat --gravity 0.5 --e 1 \
    --beta -1 --seed 4 --warmup 20 --collisions 400 --profile-bins 20 \
    --quiet --out "$T/col"
why=
if [ "$rc" -ne 0 ]; then
    why="exit status $rc, stderr: $(errtext)"
else
    why=$($PY - "$T/col/summary.json" "$T/col/profile_y.tsv" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
w = d["walls"]
why = []
# the walls' net force per area along y is the weight N m g / (LX LZ)
f = w["bottom"]["force_per_area"]["y"] + w["top"]["force_per_area"]["y"]
want = 400 * 0.5 / (14 * 9)
if abs(f / want - 1) > 0.03: why.append("net force per area %g, weight per area %g" % (f, want))
if abs(d["phi"] - 400 * 3.141592653589793 / 6 / (14 * 10 * 9)) > 1e-12: why.append("phi %r" % d["phi"])
if w["height"] != 10: why.append("height %s" % w["height"])
rows = [l.split("\t") for l in open(sys.argv[2]) if not l.startswith("#")]
head, rows = rows[0], rows[1:]
y, n = head.index("y"), head.index("n")
dy = float(rows[1][y]) - float(rows[0][y])
total = sum(float(r[n]) for r in rows) * dy * 14 * 9
if abs(total / 400 - 1) > 0.01: why.append("the profile holds %g spheres, not 400" % total)
print("; ".join(why))
EOF
)
fi
report "a column in a box of three sides: weight per floor area, profile" "$why"

# final.xyz carries the box: --from rebuilds it
rg run --from "$T/col/final.xyz" --warmup 0 --collisions 5 --quiet --out "$T/from"
why=
if [ "$rc" -ne 0 ]; then
    why="exit status $rc, stderr: $(errtext)"
else
    b=$(json '["box"]' "$T/from/summary.json")
    [ "$b" = "{'x': 14, 'y': 10, 'z': 9}" ] || why="box $b, want x 14, y 10, z 9"
    [ "$(json '["N"]' "$T/from/summary.json")" = 400 ] || why="${why}N $(json '["N"]' "$T/from/summary.json")"
fi
report "--from a box of three sides keeps its box" "$why"

# the Python package reads the box's three sides (the engine's: the gap
# above the ceiling in y) and positions within them
why=$(PYTHONPATH="$(dirname "$0")/../python" PYTHONDONTWRITEBYTECODE=1 $PY - "$T/col/final.xyz" 2>&1 <<'EOF'
import sys
import numpy as np
import roughgas
x = roughgas.read_xyz(sys.argv[1])
why = []
if list(x["box"]) != [14, 11, 9] or x["L"] != 14:
    why.append("box %s, L %s" % (list(x["box"]), x["L"]))
if not (np.abs(x["positions"]) <= x["box"] / 2).all():
    why.append("positions outside the box")
print("; ".join(why))
EOF
)
report "roughgas.read_xyz gives the three sides" "$why"

# ------------------------------------------------------------------
# killed and resumed: the same bits as the uninterrupted run

kill_resume "box of three sides" "" --box 16,9,11 --N 500 --shear 0 \
    --walls thermal --wall-speed 1 --e 0.9 --beta 0.3 --seed 7 --warmup 10 \
    --collisions 3000 --quiet

finish
