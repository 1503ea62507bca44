#!/bin/sh
# cli_poly.sh - continuous polydispersity on the command line:
# --poly, the [species] keys distribution/width/min/max/mass_law,
# summary.json's distribution, moments and size classes, final.xyz with each
# particle's radius and mass, --from such a file, refusals (one line, exit
# status 2), a SIGTERM'd polydisperse run resumed bit for bit.
#   usage: sh tests/cli_poly.sh build/roughgas   (from the repo root)
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
make_tmp poly
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

# refuse NAME PATTERN ARGS...: exit status 2 and ONE line matching PATTERN
refuse() {
    r_name=$1 r_pat=$2
    shift 2
    rg "$@"
    why=
    [ "$rc" -eq 2 ] || why="exit status $rc (want 2); "
    grep -Eq "$r_pat" "$T/err" || why="${why}stderr lacks /$r_pat/: $(errtext)"
    [ "$(nlines "$T/err")" -eq 1 ] || why="${why}$(nlines "$T/err") lines on stderr; "
    report "$r_name" "$why"
}

S="--N 800 --phi 0.3 --warmup 5 --collisions 20 --quiet"

# ------------------------------------------------------------------
# --poly lognormal: the distribution, the moments, the classes, the file

rg run $S --poly lognormal:0.2 --out "$T/ln"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
J="$T/ln/summary.json"
[ "$(key "$J" species.poly.distribution)" = lognormal ] || why="${why}distribution '$(key "$J" species.poly.distribution)'; "
[ "$(key "$J" species.poly.width)" = 0.2 ] || why="${why}width '$(key "$J" species.poly.width)'; "
chk=$(python3 -c 'import json,sys
d = json.load(open(sys.argv[1])); s = d["species"]["poly"]; c = d["size_classes"]
bad = []
if abs(s["d_mean"] - 1) > 0.03: bad.append("d_mean %g" % s["d_mean"])
if abs(s["d_width"] - 0.2) > 0.03: bad.append("d_width %g" % s["d_width"])
if not s["d2_mean"] > s["d_mean"] ** 2: bad.append("d2_mean")
if sum(c[q]["N"] for q in c) != 800 or len(c) != 4: bad.append("class counts")
for a, b in zip("123", "234"):
    if not c["q" + a]["d_max"] <= c["q" + b]["d_min"]: bad.append("class order")
for q in c.values():
    if not (q["T"] > 0 and q["T_err"] > 0 and q["theta"] > 0): bad.append("class T")
print(" ".join(bad))' "$J" 2>&1)
[ -z "$chk" ] || why="${why}$chk; "
report "--poly lognormal:0.2: distribution, moments and size classes in summary.json" "$why"

# final.xyz: every particle its own radius and a mass column with m = d^3
xyz=$(awk 'NR > 2 { n++; r[$11] = 1; d = 2 * $11; m = d * d * d
                     e = $12 / m - 1; if (e < 0) e = -e; if (e > w) w = e }
           END { k = 0; for (x in r) k++; printf "%d %d %s", n, k, (w < 1e-12 ? "ok" : w) }' "$T/ln/final.xyz")
set -- $xyz
why=
[ "$1" = 800 ] && [ "$2" -gt 700 ] && [ "$3" = ok ] || why="particles $1, radii $2, mass d^3: $3"
report "final.xyz holds each particle's radius and mass d^3" "$why"

rg check "$T/ln"
report "roughgas check passes a polydisperse run" "$([ "$rc" -eq 0 ] || tail -3 "$T/out")"

# ------------------------------------------------------------------
# --from that file: each particle keeps its own radius and mass

rg run --from "$T/ln/final.xyz" --warmup 0 --collisions 2 --quiet --out "$T/from"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
for col in 11 12; do
    awk -v c=$col 'NR > 2 { print $c }' "$T/ln/final.xyz" | sort >"$T/a"
    awk -v c=$col 'NR > 2 { print $c }' "$T/from/final.xyz" | sort >"$T/b"
    cmp -s "$T/a" "$T/b" || why="${why}column $col differs; "
done
[ "$(key "$T/from/summary.json" phi)" = 0.3 ] || why="${why}phi $(key "$T/from/summary.json" phi); "
[ "$(key "$T/from/summary.json" species.poly.distribution)" = given ] || why="${why}distribution '$(key "$T/from/summary.json" species.poly.distribution)'; "
report "--from a polydisperse final.xyz keeps each particle's radius and mass" "$why"

# a file with radii of its own and a mass column not d^3 (two species)
awk -v CONVFMT=%.17g -v OFMT=%.17g 'NR <= 2 { print; next }
     { $1 = (NR % 2 ? "a" : "b"); $12 = 2 * $12; print }' "$T/ln/final.xyz" >"$T/m2.xyz"
rg run --from "$T/m2.xyz" --warmup 0 --collisions 2 --quiet --out "$T/m2"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
awk 'NR > 2 { print $1, $11, $12 }' "$T/m2.xyz" | sort >"$T/a"
awk 'NR > 2 { print $1, $11, $12 }' "$T/m2/final.xyz" | sort >"$T/b"
cmp -s "$T/a" "$T/b" || why="${why}species, radius or mass changed; "
[ "$(key "$T/m2/summary.json" species.b.N)" = 400 ] || why="${why}species b N '$(key "$T/m2/summary.json" species.b.N)'; "
report "--from two species of own radii and masses (mass column)" "$why"

# ------------------------------------------------------------------
# the configuration file: a uniform species by its range beside a discrete one

cat >"$T/mix.ini" <<'EOF'
N = 600
[species small]
fraction = 0.7
distribution = uniform
min = 0.8
max = 1.2
[species big]
fraction = 0.3
diameter = 1.6
EOF
rg run "$T/mix.ini" --phi 0.25 --warmup 5 --collisions 10 --quiet --out "$T/ini"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
J="$T/ini/summary.json"
w=$(key "$J" species.small.width)
python3 -c 'import sys, math; sys.exit(abs(float(sys.argv[1]) - 0.4 / (2 * math.sqrt(3))) > 1e-12)' "$w" 2>/dev/null ||
    why="${why}width '$w' (want 0.4 / (2 sqrt 3)); "
[ "$(key "$J" species.small.distribution)" = uniform ] || why="${why}small: '$(key "$J" species.small.distribution)'; "
[ "$(key "$J" species.big.distribution)" = given ] || why="${why}big: '$(key "$J" species.big.distribution)'; "
[ "$(key "$J" species.big.d_min)" = 1.6 ] && [ "$(key "$J" species.big.d_max)" = 1.6 ] || why="${why}big's diameters; "
lo=$(key "$J" species.small.d_min) hi=$(key "$J" species.small.d_max)
python3 -c 'import sys; sys.exit(not (0.8 <= float(sys.argv[1]) < 0.82 and 1.18 < float(sys.argv[2]) <= 1.2))' "$lo" "$hi" 2>/dev/null ||
    why="${why}small's range $lo .. $hi; "
report "[species] distribution = uniform, min, max beside a discrete species" "$why"

# ------------------------------------------------------------------
# refusals: one line, exit status 2

refuse "--poly with an unknown distribution" "is not lognormal:WIDTH" run $S --poly gauss:0.1
refuse "--poly lognormal without a width" "is not lognormal:WIDTH" run $S --poly lognormal
refuse "--poly lognormal with one cut" "is not lognormal:WIDTH" run $S --poly lognormal:0.2:0.5
refuse "--poly with a word for a width" "is not a number" run $S --poly lognormal:wide
refuse "--poly with a negative width" "is not a number > 0" run $S --poly lognormal:-0.1
refuse "--poly uniform too wide" "width 0.7 is out of range" run $S --poly uniform:0.7
refuse "--poly lognormal too wide" "width 2 is out of range" run $S --poly lognormal:2
refuse "--poly uniform with min > max" "0 < min < max" run $S --poly uniform:1.2:0.8
refuse "--poly uniform not about 1" "length unit" run $S --poly uniform:0.5:1.7
refuse "--poly with a cut not about the mean" "cut" run $S --poly lognormal:0.2:1.1:2
refuse "--poly with --species" "one species" run $S --poly lognormal:0.2 --species a:0.5,b:0.5:2
refuse "--poly with --from" "cannot be given" run --from "$T/ln/final.xyz" --poly lognormal:0.2 --out "$T/x1"
printf '[species a]\nfraction = 1\ndistribution = normal\nwidth = 0.1\n' >"$T/bad1.ini"
refuse "[species] distribution = normal" "need uniform, lognormal or none" run "$T/bad1.ini" $S
printf '[species a]\nfraction = 1\nwidth = 0.1\n' >"$T/bad2.ini"
refuse "[species] width without a distribution" "need a distribution" run "$T/bad2.ini" $S
printf '[species a]\nfraction = 1\ndistribution = lognormal\nwidth = 0.1\nmass_law = area\n' >"$T/bad3.ini"
refuse "[species] mass_law = area" "mass_law" run "$T/bad3.ini" $S
refuse "--poly on --resume" "cannot be given" run --resume "$T/ln" --poly lognormal:0.1

# ------------------------------------------------------------------
# SIGTERM and --resume: the same bits as an uninterrupted run

P="--N 1000 --phi 0.3 --warmup 50 --collisions 800 --poly lognormal:0.2 --beta 0.3 --quiet"
term_resume "a SIGTERM'd polydisperse run resumes bit for bit" $P

finish
