#!/bin/sh
# long_transport.sh - transport of elastic smooth spheres between thermal
# walls (make check-long) against kinetic theory: Fourier flow (walls at
# T = 1 and 2) for the thermal conductivity, Couette flow (walls at T = 1
# moving at -+U/2 along x) for the viscosity, each at phi 0.02 and 0.1.
#   usage: sh tests/long_transport.sh build/roughgas   (from the repo root)
#
# Theory (docs/physics.md, "Walls, gravity and driving"), d = m = k_B = 1:
# Chapman-Enskog with the higher Sonine corrections, lambda_0 = 1.025 (75/64)
# sqrt(T/pi), eta_0 = 1.016 (5/16) sqrt(T/pi), times Enskog's dense factors
# with the Carnahan-Starling chi = (1 - phi/2)/(1 - phi)^3:
#   lambda/lambda_0 = 1/chi + 4.8 phi + 12.12 phi^2 chi,
#   eta/eta_0 = 1/chi + 3.2 phi + 12.18 phi^2 chi,
# each at the local phi and T of the bin (they vary across the channel).
#
# Measured in the bulk: the bins at least two mean free paths
# 1/(sqrt(2) pi n chi) (from the density next to each wall) from the walls,
# where the Knudsen layers, the temperature jump and the slip have died out.
# The fluxes are uniform there, so the profiles are fitted in integrated
# form, which needs no derivative of noisy data:
# - Couette: P_xy = -eta(phi, T) du/dy, so u is linear in
#   G(y) = int dy / (f_eta(phi) sqrt(T)) with slope -P_xy / (1.016 (5/16) /
#   sqrt(pi)) when the theory holds; the ratio r = measured / theory.
# - Fourier: the thermal walls draw the spins too, so the smooth spheres'
#   spins carry energy from wall to wall as a passive label (their
#   collisions never touch it), and q_y (translation and spin) holds a spin
#   part, about a third of it: q_rot = -(3/2) n D dtheta/dy with the
#   self-diffusion n D = 1.019 (3/8) sqrt(T/pi) / chi (Chapman-Enskog with its
#   Sonine correction, Enskog's 1/chi). The translational part
#   q_y - q_rot = -lambda(phi, T) dT/dy makes Psi(y) = int f_lambda(phi)
#   sqrt(T) dT linear in y with slope -(q_y - q_rot) / (1.025 (75/64) /
#   sqrt(pi)).
# The error bars are the scatter of the ratio over independent runs (seeds):
# the profile's own error bars treat the bins as independent, but the slow
# hydrodynamic modes move whole stretches of the profile together, so a fit
# through them would understate its error two- to threefold. A check passes
# within 4 of those sigma plus 0.01 for what the hydrodynamic theory leaves
# out at these Knudsen numbers Kn = mfp/LY ~ 0.05: Knudsen-layer tails and
# Burnett terms (the reduced shear rate is ~0.09, the temperature drop per
# mean free path ~0.05 T).
# Uniformity (P_yy, P_xy, q_y in every bin within 4.5 sigma of their mean,
# each bin's error from its batches, pooled over the runs) and the balance
# with the walls (force_per_area and heat_per_area of each wall against the
# bulk mean, within 4 sigma) are exact consequences of momentum and energy
# conservation, measured by the plane method. P_xy has a check of its own
# in the two bins at the walls: they hold the walls' contact transfer (from
# the contact point to the centre), whose x momentum crosses planes normal
# to y and so belongs to P_xy in full.
# Five or six seeds per case; about 260 CPU-seconds in all (2 loaded cores).
#
# Each check prints "ok   name: measured values" or "FAIL name: why"; the
# last line is "N passed, N failed, N skipped".
set -u

. "$(dirname "$0")/lib.sh"
make_tmp transport
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

PY=
if [ -x /usr/bin/python3 ]; then
    PY=/usr/bin/python3
elif command -v python3 >/dev/null 2>&1; then
    PY=python3
fi
[ -n "$PY" ] || setup_fail "no python3 to fit the profiles"

# the fits, in plain Python (no numpy)
cat >"$T/fit.py" <<'EOF'
import json, math, sys

def chi(p): return (1 - p / 2) / (1 - p) ** 3
def f_lam(p): return 1 / chi(p) + 4.8 * p + 12.12 * p * p * chi(p)
def f_eta(p): return 1 / chi(p) + 3.2 * p + 12.18 * p * p * chi(p)
def f_D(p): return 1 / chi(p)
C_LAM = 1.025 * 75 / 64 / math.sqrt(math.pi)   # lambda_0 / sqrt(T)
C_ETA = 1.016 * 5 / 16 / math.sqrt(math.pi)    # eta_0 / sqrt(T)
C_ROT = 1.5 * 1.019 * 3 / 8 / math.sqrt(math.pi)  # (3/2) n D_0 / sqrt(T)
NSIG, NSIG_BIN = 4.0, 4.5
SYS = 0.01  # Knudsen-layer tails and Burnett terms, of order Kn = mfp/LY

def read(d):
    with open(d + "/profile_y.tsv") as f:
        head = f.readline().lstrip("#").split()
        rows = [dict(zip(head, map(float, l.split()))) for l in f]
    with open(d + "/summary.json") as f:
        j = json.load(f)
    j["walls"]["cpu"] = j["cpu_seconds"]
    return rows, j["walls"]

def mfp(n):
    return 1 / (math.sqrt(2) * math.pi * n * chi(n * math.pi / 6))

def bulk(rows, drop=2.0):
    """the bins wholly beyond drop mean free paths from either wall"""
    h = rows[1]["y"] - rows[0]["y"]
    LY = rows[-1]["y"] + rows[0]["y"]
    lo, hi = drop * mfp(rows[1]["n"]), LY - drop * mfp(rows[-2]["n"])
    return [r for r in rows if r["y"] - h / 2 >= lo and r["y"] + h / 2 <= hi]

def cumul(b, key, fn):
    """trapezoid sum of fn(the mean of two bins) d(key) along the bins"""
    out = [0.0]
    for a, c in zip(b, b[1:]):
        m = {k: 0.5 * (a[k] + c[k]) for k in a}
        out.append(out[-1] + fn(m) * (c[key] - a[key]))
    return out

def slope(x, y, e):
    w = [1 / (v * v) for v in e]
    W = sum(w)
    xm = sum(a * b for a, b in zip(w, x)) / W
    ym = sum(a * b for a, b in zip(w, y)) / W
    sxx = sum(a * (b - xm) ** 2 for a, b in zip(w, x))
    return sum(a * (b - xm) * (c - ym) for a, b, c in zip(w, x, y)) / sxx

def wmean(v, e):
    w = [1 / (x * x) for x in e]
    return sum(a * b for a, b in zip(w, v)) / sum(w), 1 / math.sqrt(sum(w))

def mean_sd(v):
    m = sum(v) / len(v)
    return m, math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1) / len(v))

def fourier_ratio(rows):
    b = bulk(rows)
    y = [r["y"] for r in b]
    Psi = cumul(b, "T", lambda m: f_lam(m["phi"]) * math.sqrt(m["T"]))
    Om = cumul(b, "theta", lambda m: f_D(m["phi"]) * math.sqrt(m["T"]))
    sP = slope(y, Psi, [f_lam(r["phi"]) * math.sqrt(r["T"]) * r["T_err"] for r in b])
    sO = slope(y, Om, [f_D(r["phi"]) * math.sqrt(r["T"]) * r["theta_err"] for r in b])
    q, _ = wmean([r["q_y"] for r in b], [r["q_y_err"] for r in b])
    qrot = -C_ROT * sO
    return (qrot - q) / (C_LAM * sP), q, qrot

def couette_ratio(rows):
    b = bulk(rows)
    G = cumul(b, "y", lambda m: 1 / (f_eta(m["phi"]) * math.sqrt(m["T"])))
    su = slope(G, [r["u_x"] for r in b], [r["u_x_err"] for r in b])
    p, _ = wmean([r["P_xy"] for r in b], [r["P_xy_err"] for r in b])
    return -p / (C_ETA * su), p

def pooled(runs, col, bins):
    """each bin's mean over the runs and its error from the runs' batches"""
    out = []
    for k in bins:
        v = [rows[k][col] for rows, _ in runs]
        e = [rows[k][col + "_err"] for rows, _ in runs]
        out.append((sum(v) / len(v), math.sqrt(sum(x * x for x in e)) / len(v)))
    return out

def wall_mean(runs, side, key, comp=None):
    # a vector is an object of x, y, z in summary.json
    c = None if comp is None else "xyz"[comp]
    v = [w[side][key] if c is None else w[side][key][c] for _, w in runs]
    e = [w[side][key + "_err"] if c is None else w[side][key + "_err"][c]
         for _, w in runs]
    return sum(v) / len(v), math.sqrt(sum(x * x for x in e)) / len(v)

def say(name, why, info):
    print(("FAIL\t%s\t%s: %s" % (name, why, info)) if why else ("ok\t%s\t%s" % (name, info)))

def uniform(name, runs, col, bins):
    """col in the bins within NSIG_BIN of their mean; returns (mean, err)"""
    pb = pooled(runs, col, bins)
    m, e = wmean([v for v, _ in pb], [x for _, x in pb])
    z = [(v - m) / x for v, x in pb]
    bad = ["bin %d (y %.3g): %.5g +- %.2g, %.1f sigma" % (k, runs[0][0][k]["y"], v, x, zk)
           for k, (v, x), zk in zip(bins, pb, z) if abs(zk) > NSIG_BIN]
    chi2 = sum(x * x for x in z) / (len(z) - 1)
    info = "mean %.5g +- %.2g over %d bins, largest %.1f sigma, chi2/dof %.2f" % (
        m, e, len(bins), max(abs(x) for x in z), chi2)
    say(name, "; ".join(bad), info)
    return m, e

def balance(name, m, e, walls):
    """the bulk mean m +- e against the walls' values [(label, sign, v, err)]"""
    why, info = [], ["bulk %.5g +- %.2g" % (m, e)]
    for label, sign, v, x in walls:
        z = (sign * v - m) / math.hypot(x, e)
        info.append("%s %.5g +- %.2g (%.1f sigma)" % (label, sign * v, x, z))
        if abs(z) > NSIG:
            why.append("%s differs by %.1f sigma" % (label, z))
    say(name, "; ".join(why), ", ".join(info))

def theory(name, rs, extra):
    """the ratios rs of the runs within NSIG sigma + SYS of 1"""
    m, e = mean_sd(rs)
    z = (m - 1) / e
    info = "measured/theory %.4f +- %.4f (%+.1f sigma; runs %s)%s; %.0f CPU-s" % (
        m, e, z, " ".join("%.4f" % r for r in rs), extra,
        sum(w["cpu"] for _, w in runs))
    bad = abs(m - 1) > NSIG * e + SYS
    say(name, "off by %+.4f, more than %g sigma + %g" % (m - 1, NSIG, SYS) if bad else "",
        info)

kind, label, dirs = sys.argv[1], sys.argv[2], sys.argv[3:]
runs = [read(d) for d in dirs]
nb = len(runs[0][0])
allb = list(range(nb))
inner = list(range(1, nb - 1))
if kind == "fourier":
    m, e = uniform("Fourier %s: P_yy uniform" % label, runs, "P_yy", allb)
    balance("Fourier %s: P_yy = the walls' normal force" % label, m, e,
            [("floor", 1, *wall_mean(runs, "bottom", "force_per_area", 1)),
             ("ceiling", -1, *wall_mean(runs, "top", "force_per_area", 1))])
    m, e = uniform("Fourier %s: q_y uniform" % label, runs, "q_y", allb)
    balance("Fourier %s: q_y = the walls' heat" % label, m, e,
            [("floor", 1, *wall_mean(runs, "bottom", "heat_per_area")),
             ("ceiling", -1, *wall_mean(runs, "top", "heat_per_area"))])
    fr = [fourier_ratio(rows) for rows, _ in runs]
    b = bulk(runs[0][0])
    q = sum(x[1] for x in fr) / len(fr)
    qr = sum(x[2] for x in fr) / len(fr)
    theory("Fourier %s: conductivity against Chapman-Enskog-Enskog" % label,
           [x[0] for x in fr],
           "; q_y %.4g of which spin %.2f; bulk y %.3g..%.3g, T %.3g..%.3g, phi %.3g..%.3g"
           % (q, qr / q, b[0]["y"], b[-1]["y"], b[0]["T"], b[-1]["T"],
              b[0]["phi"], b[-1]["phi"]))
else:
    m, e = uniform("Couette %s: P_yy uniform" % label, runs, "P_yy", allb)
    balance("Couette %s: P_yy = the walls' normal force" % label, m, e,
            [("floor", 1, *wall_mean(runs, "bottom", "force_per_area", 1)),
             ("ceiling", -1, *wall_mean(runs, "top", "force_per_area", 1))])
    m, e = uniform("Couette %s: P_xy uniform away from the walls' bins" % label,
                   runs, "P_xy", inner)
    balance("Couette %s: P_xy = the walls' shear force" % label, m, e,
            [("floor", 1, *wall_mean(runs, "bottom", "force_per_area", 0)),
             ("ceiling", -1, *wall_mean(runs, "top", "force_per_area", 0))])
    pb = pooled(runs, "P_xy", [0, nb - 1])
    z = [(v - m) / math.hypot(x, e) for v, x in pb]
    say("Couette %s: P_xy in the bins at the walls" % label,
        "; ".join("%s bin %.5g +- %.2g, %.1f sigma from the rest" % (s, v, x, zk)
                  for s, (v, x), zk in zip(("floor", "ceiling"), pb, z) if abs(zk) > NSIG_BIN),
        "floor bin %.1f sigma, ceiling bin %.1f sigma from the rest" % tuple(z))
    cr = [couette_ratio(rows) for rows, _ in runs]
    b = bulk(runs[0][0])
    theory("Couette %s: viscosity against Chapman-Enskog-Enskog" % label,
           [x[0] for x in cr],
           "; P_xy %.4g; bulk y %.3g..%.3g, T %.3g..%.3g, phi %.3g..%.3g"
           % (sum(x[1] for x in cr) / len(cr), b[0]["y"], b[-1]["y"],
              b[0]["T"], b[len(b) // 2]["T"], b[0]["phi"], b[len(b) // 2]["phi"]))
EOF

# runs NAME SEEDS ARGS...: one run per seed into $T/NAME-SEED; the seeds'
# directories in $dirs; a failed run is reported and leaves $dirs empty
runs() {
    r_name=$1 r_seeds=$2
    shift 2
    dirs=
    for s in $r_seeds; do
        rg run "$@" --seed "$s" --quiet 1 --out "$T/$r_name-$s"
        if [ "$rc" -ne 0 ]; then
            fail "$r_name runs" "seed $s: exit status $rc: $(errtext)"
            dirs=
            return
        fi
        dirs="$dirs $T/$r_name-$s"
    done
}

# fit KIND LABEL: the fit's lines as checks
fit() {
    # shellcheck disable=SC2086 # $dirs is a list of directories
    if ! "$PY" "$T/fit.py" "$1" "$2" $dirs >"$T/fit.out" 2>"$T/fit.err"; then
        fail "$2 $1 fit" "$(errtext "$T/fit.err")"
        return
    fi
    tab=$(printf '\t')
    while IFS=$tab read -r f_ok f_name f_info; do
        if [ "$f_ok" = ok ]; then ok "$f_name: $f_info"; else fail "$f_name" "$f_info"; fi
    done <"$T/fit.out"
}

SMOOTH="--e 1 --beta -1 --shear 0 --walls thermal --profile-bins 20"
FOURIER="$SMOOTH --wall-T 1 --wall-T-top 2 --T0 1.5"
COUETTE="$SMOOTH --wall-T 1 --T0 1.05"

# shellcheck disable=SC2086 # the option lists are split into words
{
    # dilute: L = 101.5, LY = 18 mean free paths (5.6 d)
    runs fourier-dilute "1 2 3 4 5" $FOURIER --N 40000 --phi 0.02 \
        --warmup 120 --collisions 150
    [ -n "$dirs" ] && fit fourier "phi 0.02"
    runs couette-dilute "1 2 3 4 5" $COUETTE --N 40000 --phi 0.02 \
        --wall-speed 2 --warmup 100 --collisions 150
    [ -n "$dirs" ] && fit couette "phi 0.02"
    # dense: L = 22.2, LY = 23 mean free paths (0.9 d)
    runs fourier-dense "1 2 3 4 5 6" $FOURIER --N 2000 --phi 0.1 \
        --warmup 300 --collisions 1500
    [ -n "$dirs" ] && fit fourier "phi 0.1"
    runs couette-dense "1 2 3 4 5 6" $COUETTE --N 2000 --phi 0.1 \
        --wall-speed 2.5 --warmup 200 --collisions 1000
    [ -n "$dirs" ] && fit couette "phi 0.1"
}

finish
