#!/bin/sh
# cli_walls.sh - walled, gravitating, vibrated and driven gases from the
# command line: every example under examples/*.ini at a small size, the
# outputs they add (profile_y.tsv, the "walls" object and energy_input of
# summary.json), one clear line and status 2 for each impossible
# combination, a walled run under gravity killed and resumed with the bits
# of the uninterrupted one, and `roughgas plot`.
#   usage: sh tests/cli_walls.sh build/roughgas   (from the repo root)
# Each check prints "ok   name", "FAIL name: details" or "skip name: why";
# the last line is "N passed, N failed, N skipped".
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
make_tmp walls
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

PY=
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3
SMALL="--N 400 --warmup 5 --collisions 20 --quiet"


# profile_ok FILE BINS: the first line names the columns (a line of names
# without '#', as pandas reads it), BINS rows of 39 fields follow
profile_ok() {
    p_why=
    if [ ! -f "$1" ]; then
        echo "$1 is missing"
        return
    fi
    h=$(head -n 1 "$1")
    want="y	n	n_err	phi	phi_err	u_x	u_x_err	u_y	u_y_err	u_z	u_z_err	T	T_err	T_xx	T_xx_err	T_yy	T_yy_err	T_zz	T_zz_err	T_xy	T_xy_err	theta	theta_err	omega_x	omega_x_err	omega_y	omega_y_err	omega_z	omega_z_err	P_xx	P_xx_err	P_yy	P_yy_err	P_zz	P_zz_err	P_xy	P_xy_err	q_y	q_y_err"
    [ "$h" = "$want" ] || p_why="header '$h'; "
    rows=$(tail -n +2 "$1" | grep -vc '^#')
    [ "$rows" -eq "$2" ] || p_why="${p_why}$rows rows, want $2; "
    bad=$(tail -n +2 "$1" | grep -v '^#' | awk -F '\t' 'NF != 39' | wc -l)
    [ "$bad" -eq 0 ] || p_why="${p_why}$bad rows without 39 fields; "
    echo "$p_why"
}

# ------------------------------------------------------------------
# the examples, small

for ini in examples/couette.ini examples/fourier.ini examples/column.ini \
    examples/vibrated.ini examples/driven.ini examples/bumpy.ini; do
    name=$(basename "$ini" .ini)
    rg run "$ini" $SMALL --out "$T/$name"
    why=
    [ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext)"
    report "example $name runs" "$why"
    if [ "$name" = driven ]; then
        grep -q '"energy_input_drive"' "$T/$name/summary.json" 2>/dev/null ||
            why="${why}no energy_input_drive; "
        [ -f "$T/$name/profile_y.tsv" ] && why="${why}a profile without walls; "
        report "example $name: summary.json has the driving's energy input" "$why"
        continue
    fi
    report "example $name: profile_y.tsv has its header and 16 bins" \
        "$(profile_ok "$T/$name/profile_y.tsv" 16)"
    why=
    for k in '"walls"' '"bottom"' '"top"' '"force_per_area"' \
        '"force_per_area_err"' '"heat_per_area"' '"energy_input"'; do
        grep -q "$k" "$T/$name/summary.json" || why="${why}no $k; "
    done
    report "example $name: summary.json has the walls' forces and heat" "$why"
done

# the column's floor carries the weight: the walls' y forces per unit area
# add up to N m g / L^2, within their error bars (momentum balance)
if [ -n "$PY" ]; then
    why=$("$PY" - "$T/column/summary.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
w = d["walls"]
L = d["L"] if "L" in d else None
N, g = d["N"], w["gravity"]
f = w["bottom"]["force_per_area"]["y"] + w["top"]["force_per_area"]["y"]
e = (w["bottom"]["force_per_area_err"]["y"] ** 2 +
     w["top"]["force_per_area_err"]["y"] ** 2) ** 0.5
phi, H = d["phi"], w["height"]
import math
# L from phi = N (pi/6) / (L^2 H)
L = math.sqrt(N * math.pi / 6 / (phi * H))
want = N * g / L ** 2
if not (abs(f - want) < 4 * e + 1e-3 * want):
    print("walls' force %g +- %g, weight per area %g" % (f, e, want))
EOF
)
    [ $? -eq 0 ] || why="${why}the check's script failed (its message is above)"
    report "the column's walls carry its weight (within 4 sigma)" "$why"
else
    skip "the column's walls carry its weight (within 4 sigma)" "no /usr/bin/python3"
fi

# a binary mixture (d 1.5, m 3.375) on a vibrated floor under gravity: the
# walls carry the weight of both species, sum m g / L^2 (momentum
# balance), and the profile's phi averages to the run's
rg run --N 600 --phi 0.03 --shear 0 --e 0.9 --beta 0 --walls flat \
    --species small:0.5:1:1,big:0.5:1.5:3.375 --gravity 0.05 \
    --vibrate-A 0.5 --vibrate-F 0.3 --warmup 50 --collisions 200 \
    --profile-bins 8 --quiet --out "$T/mixcol"
if [ -n "$PY" ] && [ "$rc" -eq 0 ]; then
    why=$("$PY" - "$T/mixcol" <<'EOF'
import json, math, sys
d = json.load(open(sys.argv[1] + "/summary.json"))
w = d["walls"]
N, g, phi, H = d["N"], w["gravity"], d["phi"], w["height"]
M = N * (0.5 * 1.0 + 0.5 * 3.375)
vol = N * math.pi / 6 * (0.5 * 1.0 + 0.5 * 1.5 ** 3)
L = math.sqrt(vol / (phi * H))
f = w["bottom"]["force_per_area"]["y"] + w["top"]["force_per_area"]["y"]
e = (w["bottom"]["force_per_area_err"]["y"] ** 2 +
     w["top"]["force_per_area_err"]["y"] ** 2) ** 0.5
out = []
if not abs(f - M * g / L ** 2) < 4 * e + 1e-3 * M * g / L ** 2:
    out.append("walls' force %g +- %g, weight per area %g" % (f, e, M * g / L ** 2))
rows = [l.split("\t") for l in open(sys.argv[1] + "/profile_y.tsv")
        if not l.startswith(("#", "y\t"))]
mphi = sum(float(r[3]) for r in rows) / len(rows)
if abs(mphi / phi - 1) > 1e-6:
    out.append("mean phi of the bins %g, the run's %g" % (mphi, phi))
print("; ".join(out))
EOF
)
    [ $? -eq 0 ] || why="${why}the check's script failed (its message is above)"
    report "a walled mixture: the walls carry both species' weight, the bins' phi averages to phi" "$why"
elif [ "$rc" -ne 0 ]; then
    report "a walled mixture runs" "exit status $rc: $(errtext)"
else
    skip "a walled mixture: the walls carry both species' weight" "no /usr/bin/python3"
fi

# Couette flow: P_xy the same in every bin, the walls' bins included, and
# equal to the x force of the floor per unit area (momentum balance)
rg run --N 3000 --phi 0.02 --shear 0 --e 1 --beta -1 --walls thermal \
    --wall-speed 2 --warmup 50 --collisions 300 --profile-bins 16 --quiet \
    --out "$T/pxy"
if [ -n "$PY" ] && [ "$rc" -eq 0 ]; then
    why=$("$PY" - "$T/pxy" <<'EOF2'
import json, sys
d = json.load(open(sys.argv[1] + "/summary.json"))
fb = d["walls"]["bottom"]["force_per_area"]["x"]
eb = d["walls"]["bottom"]["force_per_area_err"]["x"]
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1] + "/profile_y.tsv")
        if not l.startswith(("#", "y\t"))]
out = []
for b, r in enumerate(rows):
    p, e = float(r[35]), float(r[36])
    if abs(p - fb) > 4 * (e * e + eb * eb) ** 0.5:
        out.append("bin %d: P_xy %g +- %g, floor %g +- %g" % (b, p, e, fb, eb))
print("; ".join(out))
EOF2
)
    [ $? -eq 0 ] || why="${why}the check's script failed (its message is above)"
    report "Couette: P_xy uniform and equal to the floor's force (4 sigma)" "$why"
else
    skip "Couette: P_xy uniform and equal to the floor's force (4 sigma)" "no /usr/bin/python3"
fi

# inelastic rough spheres sheared between moving flat walls of the same
# law, and between moving bumpy walls (the bumps met by that law): in the
# steady state the walls put in what the collisions dissipate (the
# walls' heat over their area, summed, is energy_input), and the profiles
# are symmetric about the mid-plane (n and T even, u_x odd)
for kind in flat bumpy; do
rg run --N 1500 --phi 0.05 --shear 0 --e 0.9 --beta 0 --walls $kind \
    --wall-speed 3 --warmup 100 --collisions 300 --profile-bins 8 --quiet \
    --out "$T/rough-$kind"
if [ -n "$PY" ] && [ "$rc" -eq 0 ]; then
    why=$("$PY" - "$T/rough-$kind" <<'EOF2'
import json, math, sys
d = json.load(open(sys.argv[1] + "/summary.json"))
out = []
if not (d["steady"] and abs(d["energy_input"] / d["dissipation_rate"] - 1) < 0.02):
    out.append("input %g, dissipation %g, steady %s" % (
        d["energy_input"], d["dissipation_rate"], d["steady"]))
w = d["walls"]
L2 = d["N"] * math.pi / 6 / (d["phi"] * w["height"])
heat = (w["bottom"]["heat_per_area"] + w["top"]["heat_per_area"]) * L2 / d["N"]
if abs(heat / d["energy_input"] - 1) > 1e-6:
    out.append("the walls' heat %g per sphere, energy_input %g" % (
        heat, d["energy_input"]))
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1] + "/profile_y.tsv")
        if not l.startswith(("#", "y\t"))]
n = len(rows)
# u_x about its mean over the bins: the gas as a whole drifts along x
# (the walls take up momentum), slower than the batches resolve
u0 = sum(float(r[5]) for r in rows) / n
for b in range(n // 2):
    a, z = rows[b], rows[n - 1 - b]
    for col, sign, off in ((1, 1, 0.0), (11, 1, 0.0), (5, -1, u0)):  # n, T, u_x
        x, ex = float(a[col]) - off, float(a[col + 1])
        y, ey = float(z[col]) - off, float(z[col + 1])
        if abs(x - sign * y) > 4 * (ex * ex + ey * ey) ** 0.5:
            out.append("bin %d column %d: %g vs %g" % (b, col, x, sign * y))
print("; ".join(out))
EOF2
)
    [ $? -eq 0 ] || why="${why}the check's script failed (its message is above)"
    report "rough spheres between moving $kind walls: work = dissipation, profiles symmetric" "$why"
else
    fail "rough spheres between moving $kind walls: work = dissipation, profiles symmetric" \
        "exit status $rc or no python: $(errtext)"
fi
done

# gravity along x between thermal walls (Poiseuille flow) of inelastic
# rough spheres: the walls' x forces carry the weight, N m g / L^2; P_xy
# falls from the floor's force by g times the mass below (dP_xy/dy =
# -rho g; in the bins off the walls, where half a bin's centres lie below
# its middle); u_x is even about the mid-plane; the fall puts in what the
# collisions and the walls take out
rg run --N 400 --phi 0.05 --shear 0 --e 0.9 --beta 0 --walls thermal \
    --gravity 0.1 --gravity-axis x --profile-bins 10 --warmup 20 \
    --collisions 1500 --seed 3 --quiet --out "$T/poiseuille"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
if [ -z "$why" ] && [ -n "$PY" ]; then
    why=$("$PY" - "$T/poiseuille" <<'EOF'
import json, math, sys
d = json.load(open(sys.argv[1] + "/summary.json"))
w = d["walls"]
N, g, phi, H = d["N"], w["gravity"], d["phi"], w["height"]
L = math.sqrt(N * math.pi / 6 / (phi * H))
out = []
if w["gravity_axis"] != "x":
    out.append("gravity_axis %r" % w["gravity_axis"])
fb, ft = (w[k]["force_per_area"]["x"] for k in ("bottom", "top"))
eb, et = (w[k]["force_per_area_err"]["x"] for k in ("bottom", "top"))
want = N * g / L ** 2
if not abs(fb + ft - want) < 4 * math.hypot(eb, et) + 2e-3 * want:
    out.append("walls' x force %g, weight per area %g" % (fb + ft, want))
lines = open(sys.argv[1] + "/profile_y.tsv").read().split("\n")
head = lines[0].split("\t")
rows = [dict(zip(head, map(float, l.split("\t")))) for l in lines[1:]
        if l and not l.startswith("#")]
nb = len(rows)
dy = H / nb
below = 0.0  # the mass per area of the centres below each bin's centre
for b, r in enumerate(rows):
    at = below + 0.5 * r["n"] * dy
    p = fb - g * at
    if 0 < b < nb - 1 and not abs(r["P_xy"] - p) < 4 * r["P_xy_err"] + 0.01 * want:
        out.append("bin %d: P_xy %g +- %g, floor's force less the weight "
                   "below %g" % (b, r["P_xy"], r["P_xy_err"], p))
    below += r["n"] * dy
    s = rows[nb - 1 - b]
    if not abs(r["u_x"] - s["u_x"]) < 4 * math.hypot(r["u_x_err"], s["u_x_err"]) + 0.02:
        out.append("u_x not even: bin %d %g, bin %d %g" % (b, r["u_x"], nb - 1 - b, s["u_x"]))
if not rows[nb // 2]["u_x"] < rows[0]["u_x"] < 0.0:
    out.append("u_x %g at the wall, %g in the middle: no downward flow"
               % (rows[0]["u_x"], rows[nb // 2]["u_x"]))
ein, diss = d["energy_input"], d["dissipation_rate"]
if not abs(ein / diss - 1.0) < 0.02:
    out.append("energy input %g against dissipation %g" % (ein, diss))
print("; ".join(out))
EOF
)
    [ $? -eq 0 ] || why="${why}the check's script failed (its message is above)"
fi
if [ -n "$PY" ]; then
    report "Poiseuille flow: the walls carry the weight, P_xy falls by rho g, u_x even, input = dissipation" "$why"
else
    skip "Poiseuille flow: the walls carry the weight" "no /usr/bin/python3"
fi

# white noise drives a binary mixture (m 1 and 8) between thermal walls:
# what the kicks and the walls put in, the collisions take out
rg run --N 400 --phi 0.05 --shear 0 --e 0.8 --beta 0 --walls thermal \
    --drive-white 1 --drive-spin 1 --species small:0.5:1:1,big:0.5:2:8 \
    --warmup 20 --collisions 300 --seed 4 --quiet --out "$T/drivemix"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
if [ -z "$why" ] && [ -n "$PY" ]; then
    why=$("$PY" - "$T/drivemix/summary.json" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
ein, drv, diss = d["energy_input"], d["energy_input_drive"], d["dissipation_rate"]
if not (drv > 0 and abs(ein / diss - 1.0) < 0.05):
    print("drive %g, energy input %g against dissipation %g" % (drv, ein, diss))
EOF
)
    [ $? -eq 0 ] || why="${why}the check's script failed (its message is above)"
fi
report "white noise drives a mixture between walls: input = dissipation" "$why"

# ------------------------------------------------------------------
# impossible combinations: one line, status 2

refuse "walls with Lees-Edwards shear are refused" 'shear' -- \
    run $SMALL --walls flat --out "$T/bad1"
refuse "gravity without walls is refused" 'gravity needs walls' -- \
    run $SMALL --shear 0 --gravity 1 --out "$T/bad2"
refuse "an unknown kind of wall is refused with the kinds" 'none,flat,thermal,bumpy' -- \
    run $SMALL --shear 0 --walls sticky --out "$T/bad3"
refuse "a thermal wall at T 0 is refused" 'wall-T' -- \
    run $SMALL --shear 0 --walls thermal --wall-T 0 --out "$T/bad4"
refuse "a vibration that leaves the box is refused" 'leaves the box' -- \
    run $SMALL --shear 0 --walls flat --gravity 1 --vibrate-A 40 --vibrate-F 1 --out "$T/bad5"
refuse "a vibration without a frequency is refused" 'vibrate-F' -- \
    run $SMALL --shear 0 --walls flat --vibrate-A 0.5 --out "$T/bad6"
refuse "a walled box too dense to fill is refused" 'phi' -- \
    run $SMALL --shear 0 --walls flat --phi 0.72 --out "$T/bad7"
refuse "white noise under shear is refused" 'shear' -- \
    run $SMALL --drive-white 1 --out "$T/bad8"
refuse "a negative chi^2 is refused with its range" 'drive-white' -- \
    run $SMALL --shear 0 --drive-white -1 --out "$T/bad9"
refuse "gravity along x without walls is refused" 'gravity needs walls' -- \
    run $SMALL --shear 0 --gravity 1 --gravity-axis x --out "$T/bad11"
refuse "a vibrated floor with gravity along z is refused" 'gravity along y' -- \
    run $SMALL --shear 0 --walls flat --gravity 1 --gravity-axis z --vibrate-A 0.5 --vibrate-F 1 --out "$T/bad12"
refuse "gravity along x between smooth flat walls is refused" 'friction' -- \
    run $SMALL --shear 0 --walls flat --gravity 1 --gravity-axis x --wall-beta -1 --out "$T/bad13"
refuse "an unknown gravity axis is refused with the axes" 'x,y,z' -- \
    run $SMALL --shear 0 --walls flat --gravity 1 --gravity-axis w --out "$T/bad14"
refuse "bumps of diameter 0 are refused" 'wall-bump-d = 0 is out of range' -- \
    run $SMALL --shear 0 --walls bumpy --wall-bump-d 0 --out "$T/bad15"
refuse "bumps too large for the box's side are refused" 'wall-bump-d = 20 does not fit' -- \
    run $SMALL --shear 0 --walls bumpy --wall-bump-d 20 --out "$T/bad16"
refuse "an unknown lattice of bumps is refused with the lattices" 'square,hex' -- \
    run $SMALL --shear 0 --walls bumpy --wall-bump-lattice tri --out "$T/bad17"
refuse "bumpy walls under gravity without the TC model are refused" 'bumpy walls under gravity need the TC model' -- \
    run $SMALL --shear 0 --walls bumpy --gravity 1 --out "$T/bad18"

# an inelastic gas on a still flat floor comes to rest: the run stops with
# one line that says so and what would put energy in
rg run --walls flat --gravity 0.5 --e 0.7 --shear 0 --N 200 --phi 0.05 \
    --warmup 50 --collisions 5000 --quiet --out "$T/rest"
why=
[ "$rc" -eq 1 ] || why="exit status $rc, want 1; "
grep -q "come to rest on the floor.*--vibrate-A" "$T/err" || why="${why}stderr: $(errtext)"
report "a gas at rest on a still floor stops with one line naming the inputs" "$why"

# ------------------------------------------------------------------
# a walled run under gravity with thermal walls, a moving ceiling and a
# vibrated floor, killed after a checkpoint and resumed: the same bits

kill_resume walled "" --N 600 --phi 0.02 --shear 0 --e 0.9 --beta 0.3 --walls thermal \
    --wall-T 1 --wall-T-top 2 --wall-speed 0.5 --gravity 0.2 --vibrate-A 0.4 \
    --vibrate-F 1 --seed 5 --warmup 10 --collisions 1500 --quiet
# the same with gravity along z between flat rough walls and a moving
# ceiling
kill_resume "gravity-along-z" z --N 400 --phi 0.03 --shear 0 --e 0.9 --beta 0.3 \
    --walls flat --wall-speed 0.5 --gravity 0.2 --gravity-axis z --seed 6 \
    --warmup 10 --collisions 4000 --quiet

# ------------------------------------------------------------------
# --from a walled run's final.xyz: the walls come with the file

rg run --from "$T/column/final.xyz" --warmup 0 --collisions 5 --quiet --out "$T/from"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
grep -q '"walls": {"kind": "flat"' "$T/from/summary.json" 2>/dev/null || why="${why}no flat walls in summary.json; "
grep -q '"gravity": 0.05' "$T/from/summary.json" 2>/dev/null || why="${why}not the file's gravity; "
report "a run --from a walled final.xyz keeps its walls, gravity and box" "$why"
rg run --from "$T/refz/final.xyz" --warmup 0 --collisions 5 --quiet --out "$T/fromz"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
grep -q '"gravity_axis": "z"' "$T/fromz/summary.json" 2>/dev/null || why="${why}not the file's gravity axis; "
report "a run --from a final.xyz keeps its gravity axis" "$why"

# --from a moving bumpy run's final.xyz: the bumps' kind, size, lattice
# and offset come with the file (where they were, so no sphere overlaps
# one)
rg run --from "$T/rough-bumpy/final.xyz" --warmup 0 --collisions 5 --quiet --out "$T/from-bumpy"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
grep -q '"walls": {"kind": "bumpy"' "$T/from-bumpy/summary.json" 2>/dev/null || why="${why}no bumpy walls in summary.json; "
grep -q 'wall_bump_shift=' "$T/rough-bumpy/final.xyz" || why="${why}final.xyz has no wall_bump_shift; "
report "a run --from a moving bumpy final.xyz keeps its bumps where they were" "$why"
rg check "$T/rough-bumpy"
why=
[ "$rc" -eq 0 ] || why="exit status $rc; $(grep FAIL "$T/out" | head -n 2)"
report "roughgas check passes a moving bumpy run (the bumps where final.xyz has them)" "$why"

# a driven bed on a bumpy floor under gravity (the TC model): it runs,
# roughgas check passes it, and in the steady state what the driving and
# the walls put in is the dissipation
rg run --N 600 --phi 0.1 --shear 0 --walls bumpy --drive-white 0.5 --gravity 0.5 \
    --e 0.9 --beta 0.3 --tc 1e-4 --seed 8 --warmup 300 --collisions 600 \
    --quiet --out "$T/bumpy-bed"
why=
if [ "$rc" -ne 0 ]; then
    why="exit status $rc; stderr: $(errtext)"
else
    rg check "$T/bumpy-bed"
    [ "$rc" -eq 0 ] || why="check: exit status $rc; $(grep FAIL "$T/out" | head -n 2); "
    in=$(sed -n 's/.*"energy_input": \([-+0-9.eE]*\).*/\1/p' "$T/bumpy-bed/summary.json" | head -n 1)
    out=$(sed -n 's/.*"dissipation_rate": \([-+0-9.eE]*\).*/\1/p' "$T/bumpy-bed/summary.json" | head -n 1)
    awk -v a="$in" -v b="$out" 'BEGIN { exit !(a > 0 && b > 0 && (a - b) / b < 0.05 && (b - a) / b < 0.05) }' ||
        why="${why}energy input $in against dissipation $out"
fi
report "a driven bed on a bumpy floor under gravity: input = dissipation" "$why"

# ------------------------------------------------------------------
# roughgas plot

if command -v gnuplot >/dev/null 2>&1; then
    rg plot "$T/couette"
    why=
    [ "$rc" -eq 0 ] || why="exit status $rc; stderr: $(errtext); "
    for f in profile_y.png profile_y.svg; do
        [ -s "$T/couette/figures/$f" ] || why="${why}no figures/$f; "
    done
    report "roughgas plot draws the profiles" "$why"
else
    skip "roughgas plot draws the profiles" "no gnuplot"
fi
refuse "roughgas plot on a directory without profiles says so" 'profile_y.tsv' -- \
    plot "$T/driven"

finish
