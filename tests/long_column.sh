#!/bin/sh
# long_column.sh - a dense column of elastic smooth spheres under gravity
# between flat elastic walls (make check-long), against mechanics and the
# hard-sphere equation of state:
# - hydrostatic balance: P_yy at height y (the plane method's kinetic plus
#   collisional momentum flux) carries the weight of the spheres whose
#   centres lie above, P_yy(y) = P_top + m g int_y^LY n dy', with P_top
#   the ceiling's force per unit area (exact in the steady state);
# - Carnahan-Starling: away from the walls' layering, P_yy = n T Z(phi),
#   Z = (1 + phi + phi^2 - phi^3) / (1 - phi)^3, at each bin's own n, T and
#   phi (the local-density approximation: the density's scale height,
#   T / (m g), is some 4 d).
# The column: N 3000, phi 0.2 over the box, g 0.3, T about 1.2; phi falls
# from 0.26 near the floor to 0.07 under the ceiling. The checks take the
# bins 1 .. nb-2 (hydrostatics) and 3 .. nb-3 (the equation of state),
# each within 4 of its error bars plus 2 %.
#   usage: sh tests/long_column.sh build/roughgas   (from the repo root)
set -u

. "$(dirname "$0")/lib.sh"
make_tmp column
trap 'rm -rf "$T"' EXIT
PY=
[ -x /usr/bin/python3 ] && PY=/usr/bin/python3
[ -n "$PY" ] || PY=$(command -v python3)
[ -n "$PY" ] || setup_fail "no python3 to read the profile"

rg run --walls flat --e 1 --beta -1 --gravity 0.3 --shear 0 --N 3000 \
    --phi 0.2 --seed 3 --warmup 100 --collisions 300 --profile-bins 20 \
    --quiet --out "$T/col"
report "the dense column runs" "$([ "$rc" -eq 0 ] || echo "exit status $rc: $(errtext)")"
if [ "$rc" -eq 0 ]; then
    out=$("$PY" - "$T/col" <<'EOF2'
import json, sys
d = json.load(open(sys.argv[1] + "/summary.json"))
w = d["walls"]
g, H = w["gravity"], w["height"]
lines = [l.rstrip("\n").split("\t") for l in open(sys.argv[1] + "/profile_y.tsv")
         if not l.startswith("#")]
head = next(l for l in open(sys.argv[1] + "/profile_y.tsv")
            if l.startswith("#")).lstrip("# ").rstrip("\n").split("\t")
rows = []
for l in lines:
    try:
        rows.append(dict(zip(head, map(float, l))))
    except ValueError:  # a line of column names
        pass
nb = len(rows)
h = H / nb
top = -w["top"]["force_per_area"]["y"]
hydro, cs = [], []
worst_h = worst_c = 0.0
for b, r in enumerate(rows):
    n, phi, T, P, Pe = r["n"], r["phi"], r["T"], r["P_yy"], r["P_yy_err"]
    want = top + g * (sum(rows[k]["n"] for k in range(b + 1, nb)) * h + 0.5 * n * h)
    Z = (1 + phi + phi * phi - phi ** 3) / (1 - phi) ** 3
    eos = n * T * Z
    if 1 <= b <= nb - 2:
        worst_h = max(worst_h, abs(P / want - 1))
        if abs(P - want) > 4 * Pe + 0.02 * want:
            hydro.append("bin %d: P_yy %.4g +- %.2g, weight above %.4g" % (b, P, Pe, want))
    if 3 <= b <= nb - 3:
        worst_c = max(worst_c, abs(P / eos - 1))
        if abs(P - eos) > 4 * Pe + 0.02 * eos:
            cs.append("bin %d (phi %.3f): P_yy %.4g +- %.2g, n T Z %.4g" % (b, phi, P, Pe, eos))
print("%d|%.4f|%.4f|%.3f|%s|%s" % (nb, worst_h, worst_c, rows[1]["phi"],
                                  "; ".join(hydro), "; ".join(cs)))
EOF2
)
    IFS='|' read -r nb wh wc phi1 eh ec <<EOF2
$out
EOF2
    echo "  $nb bins; largest |P_yy / weight - 1| $wh, |P_yy / (n T Z) - 1| $wc; phi $phi1 next to the floor"
    report "hydrostatic balance: P_yy carries the weight above (bins 1 .. nb-2)" "$eh"
    report "Carnahan-Starling: P_yy = n T Z(phi) away from the walls (bins 3 .. nb-3)" "$ec"
fi
finish
