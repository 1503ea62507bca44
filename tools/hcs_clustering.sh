#!/bin/sh
# hcs_clustering.sh - the shear (vortex) instability of a freely cooling gas
# of rough spheres at N 1e6, against the linear theory (docs/hcs.md, "The
# clustering instability"). Not part of make test: about 20 CPU minutes (15
# for the run, 5 for the picture's) and 5.4 GB of trajectory.
#
#   sh tools/hcs_clustering.sh [OUT]     (from the repo root; OUT default
#                                         roughgas-clustering)
#
# 1. roughgas run: N 1e6, phi 0.01, e 0.8, beta 0, kappa 0.4, no warm-up,
#    130 collisions per particle, the TC model off, the flow watch's stop
#    off (--flow-stop 0), an H5MD frame every 2 collisions per particle
#    (skipped when OUT/run/summary.json exists);
# 2. roughgas analyse --modes: the box's longest-wavelength modes of every
#    frame (tmode.h) and the theory line; each frame's collisions per
#    particle tau = 2 step / N from the trajectory's step (h5dump):
#    OUT/modes.tsv;
# 3. the growth rate of the transverse mode energies: least squares of
#    ln E over FIT_FROM <= tau <= FIT_TO, of their mean and of each of the
#    six modes (the error: the six slopes' standard error), against the
#    theory's 2 s_perp: OUT/fit.txt;
# 4. the slab at tau = SLAB_TAU (70): the same run stopped there (the same
#    command with --collisions SLAB_TAU and no trajectory: the same
#    trajectory up to there, its final.xyz the configuration; skipped when
#    OUT/slab/final.xyz exists), the spheres within SLAB_W / 2 of the
#    mid-plane normal to the axis whose two in-plane shear modes E_ab and
#    E_ba have the largest product (a vortex needs both), their in-plane
#    velocity averaged on a GRID x GRID grid:
#    OUT/slab.tsv; gnuplot plots/hcs_vortices.gp draws it with the growth
#    of the modes: OUT/hcs_vortices.png (docs/img/hcs_vortices.png).
# Environment: RG (build/roughgas), N, SEED, FIT_FROM (20), FIT_TO (44),
# SLAB_TAU (70), SLAB_W (20), GRID (24).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
cd "$here/.."
RG=${RG:-build/roughgas}
OUT=${1:-roughgas-clustering}
N=${N:-1000000}
SEED=${SEED:-26}
FIT_FROM=${FIT_FROM:-20}
FIT_TO=${FIT_TO:-44}
SLAB_TAU=${SLAB_TAU:-70}
SLAB_W=${SLAB_W:-20}
GRID=${GRID:-24}
mkdir -p "$OUT"

# 1. the run
# shellcheck disable=SC2086 # $3: more options, split on purpose
run() { # collisions per particle, directory, more options
    nice -n 10 "$RG" run --N "$N" --phi 0.01 --e 0.8 --beta 0 --kappa 0.4 \
        --shear 0 --seed "$SEED" --warmup 0 --collisions "$1" \
        --sample-every 1 --flow-stop 0 --progress-every 60 --out "$2" $3 \
        > "$2.log"
}
[ -s "$OUT/run/summary.json" ] || run 130 "$OUT/run" "--trajectory-every 2"
H5="$OUT/run/trajectory.h5"

# 2. the modes of every frame, with tau
"$RG" analyse "$OUT/run" --modes > "$OUT/modes.raw"
h5dump -d /particles/all/position/step -y -w 0 -o "$OUT/steps.txt" "$H5" \
    > /dev/null
awk -v N="$N" -F'[ ,]+' 'FNR == NR { for (i = 1; i <= NF; i++)
        if ($i != "") tau[n++] = 2 * $i / N; next }
    /^# k / { sub(/^# k/, "# tau k"); print; next }
    /^#/ { print; next }
    { print tau[$1], $0 }' "$OUT/steps.txt" "$OUT/modes.raw" > "$OUT/modes.tsv"
rm -f "$OUT/modes.raw" "$OUT/steps.txt"

# 3. the fit: columns tau 1, E_perp 7, E_xy .. E_zy 10-15
awk -v a="$FIT_FROM" -v b="$FIT_TO" '
    /^# theory/ { for (i = 1; i <= NF; i++) if ($i == "s_perp" && s == "") s = $(i + 1)
                  th = $0; next }
    /^#/ { next }
    $1 >= a && $1 <= b {
        n++; x = $1
        for (j = 0; j <= 6; j++) {
            y = log(j == 0 ? $7 : $(9 + j))
            sx[j] += x; sy[j] += y; sxx[j] += x * x; sxy[j] += x * y; syy[j] += y * y
        }
    }
    END {
        if (n < 3) { print "hcs_clustering: fewer than 3 frames in the fit window" > "/dev/stderr"; exit 2 }
        for (j = 0; j <= 6; j++) {
            d = n * sxx[j] - sx[j] * sx[j]
            k[j] = (n * sxy[j] - sx[j] * sy[j]) / d
            c[j] = (sy[j] - k[j] * sx[j]) / n
        }
        m = 0; for (j = 1; j <= 6; j++) m += k[j] / 6
        v = 0; for (j = 1; j <= 6; j++) v += (k[j] - m) ^ 2
        se = sqrt(v / 5 / 6)
        print th
        printf "fit window: %g <= tau <= %g collisions per particle, %d frames\n", a, b, n
        printf "E_perp (mean of the six): ln E = %.4f + %.5f tau\n", c[0], k[0]
        printf "the six modes: %.5f %.5f %.5f %.5f %.5f %.5f\n", k[1], k[2], k[3], k[4], k[5], k[6]
        printf "growth rate of E: %.5f +- %.5f (six modes), theory 2 s_perp = %.5f, measured / theory = %.3f +- %.3f\n", m, se, 2 * s, m / (2 * s), se / (s > 0 ? 2 * s : -2 * s)
        printf "fitline %.6g %.6g %.6g\n", c[0], k[0], 2 * s
    }' "$OUT/modes.tsv" > "$OUT/fit.txt"
# the measured cooling rate -d ln T / dtau over the window (the run's own
# T, timeseries.tsv), and the theory's rate at the measured zeta and theta/T
awk -v a="$FIT_FROM" -v b="$FIT_TO" -v k="$(awk '/^# theory/ { for (i = 1; i <= NF; i++) if ($i == "k") { print $(i + 1); exit } }' "$OUT/modes.tsv")" '
    FNR == NR { if ($0 ~ /^# theory/) for (i = 1; i <= NF; i++) {
                    if ($i == "kappa") kap = $(i + 1); if ($i == "e") e = $(i + 1)
                    if ($i == "beta") be = $(i + 1); if ($i == "phi") { phi = $(i + 1); sub(/:$/, "", phi) }
                    if ($i == "chi") chi = $(i + 1); if ($i == "F") F = $(i + 1) }
                if ($0 !~ /^#/ && $1 >= a && $1 <= b) { rs += $6; rn++ }
                next }
    /^#/ || $1 == "t" { next }
    $2 >= a && $2 <= b { n++; x = $2; y = log($4); sx += x; sy += y; sxx += x * x; sxy += x * y }
    END {
        z = -(n * sxy - sx * sy) / (n * sxx - sx * sx); r = rs / rn
        A = 0.5 * (1 + e); B = kap * (1 + be) / (2 * (1 + kap))
        h = 0.8 * (A + B) * (2 - A - B) + 2 / 15 * B * B * r / kap
        nn = 6 * phi / 3.141592653589793
        D = F / (16 * 3.141592653589793 * chi * chi * nn * nn * (h - z / 2))
        printf "measured over the window: zeta %.5f per collision, theta/T %.4f; the theory at these: h %.5f, 2 s_perp = %.5f, L_c = %.1f d\n", z, r, h, z - 2 * D * k * k, 2 * 3.141592653589793 / sqrt(z / (2 * D))
    }' "$OUT/modes.tsv" "$OUT/run/timeseries.tsv" >> "$OUT/fit.txt"
cat "$OUT/fit.txt"

# 4. the slab
[ -s "$OUT/slab/final.xyz" ] || run "$SLAB_TAU" "$OUT/slab" ""
row=$(awk -v t="$SLAB_TAU" '!/^#/ && $1 >= t { print; exit }' "$OUT/modes.tsv")
L=$(awk '/^# tau k/ { for (i = 1; i <= NF; i++) if ($i == "L") { v = $(i + 1); sub(/:$/, "", v); print v; exit } }' "$OUT/modes.tsv")
echo "$row" | awk -v L="$L" -v W="$SLAB_W" -v G="$GRID" -v xyz="$OUT/slab/final.xyz" '
    { tau = $1; xy = $10 * $12; xz = $11 * $14; yz = $13 * $15 }
    END {
        # the normal: the axis out of the plane with the largest shear modes
        nrm = 2; a = 0; b = 1
        if (xz > xy && xz >= yz) { nrm = 1; a = 0; b = 2 }
        if (yz > xy && yz > xz) { nrm = 0; a = 1; b = 2 }
        split("x y z", ax, " ")
        printf "# slab at tau %g: |%s| < %g, in-plane %s %s, %d x %d cells of %g d; columns: %s %s u_%s u_%s n (spheres per cell)\n", tau, ax[nrm + 1], W / 2, ax[a + 1], ax[b + 1], G, G, L / G, ax[a + 1], ax[b + 1], ax[a + 1], ax[b + 1]
        line = 0
        while ((getline lx < xyz) > 0) {
            if (++line <= 2) continue
            split(lx, p, " ")
            # type, pos:R:3, velo:R:3, ...
            r[0] = p[2]; r[1] = p[3]; r[2] = p[4]
            u[0] = p[5]; u[1] = p[6]; u[2] = p[7]
            for (c = 0; c < 3; c++) { r[c] -= L * int(r[c] / L + (r[c] < 0 ? -0.5 : 0.5)) }
            if (r[nrm] < -W / 2 || r[nrm] >= W / 2) continue
            i = int((r[a] / L + 0.5) * G); j = int((r[b] / L + 0.5) * G)
            if (i < 0) i = 0; if (i >= G) i = G - 1; if (j < 0) j = 0; if (j >= G) j = G - 1
            cnt[i, j]++; sa[i, j] += u[a]; sb[i, j] += u[b]
            ua += u[a] * u[a] + u[b] * u[b]; m++
        }
        printf "# spheres in the slab %d, their rms in-plane speed %.6g\n", m, sqrt(ua / m)
        for (i = 0; i < G; i++) {
            for (j = 0; j < G; j++) {
                n = cnt[i, j]
                printf "%.6g %.6g %.6g %.6g %d\n", (i + 0.5) * L / G - L / 2, (j + 0.5) * L / G - L / 2, n ? sa[i, j] / n : 0, n ? sb[i, j] / n : 0, n
            }
            print ""
        }
    }' > "$OUT/slab.tsv"
head -2 "$OUT/slab.tsv"

# the slab's axes and title from its first line (split on purpose)
# shellcheck disable=SC2046
set -- $(awk 'NR == 1 { t = $5; sub(/:$/, "", t); n = $6; gsub(/[|]/, "", n)
                        a = $10; b = $11; sub(/,$/, "", b); print t, n, a, b }' "$OUT/slab.tsv")
stitle="τ = $1: |$2| < $((SLAB_W / 2)) d, the $3-$4 plane"
axa=$3 axb=$4
# shellcheck disable=SC2046
set -- $(awk '/^fitline/ { print $2, $3, $4 }' "$OUT/fit.txt")
gnuplot -e "plots='plots'; slab='$OUT/slab.tsv'; modes='$OUT/modes.tsv'; outbase='$OUT/hcs_vortices'; fmt='png'; fit0=$1; fitk=$2; rate_th=$3; fita=$FIT_FROM; fitb=$FIT_TO; slabtau=$SLAB_TAU; L=$L; axa='$axa'; axb='$axb'; stitle='$stitle'" plots/hcs_vortices.gp
echo "hcs_clustering: $OUT/hcs_vortices.png (copy it to docs/img/)"
for d in run slab; do
    awk -v d="$d" -F'[:,]' '/"cpu_seconds"/ { gsub(/ /, "", $2); printf "CPU time of %s: %.0f s\n", d, $2 }' "$OUT/$d/summary.json"
done
