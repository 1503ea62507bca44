#!/bin/sh
# cli_species.sh - mixtures on the command line: [species NAME] and
# [pair A B] sections, --species, refusals, summary.json's species and
# pairs, a SIGTERM'd mixture resumed bit for bit, roughgas check with radii.
#   usage: sh tests/cli_species.sh build/roughgas   (from the repo root)
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
make_tmp species
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

# refuse NAME PATTERN ARGS...: exit status 2 and a message matching PATTERN
refuse() {
    r_name=$1 r_pat=$2
    shift 2
    rg "$@"
    why=
    [ "$rc" -eq 2 ] || why="exit status $rc (want 2); "
    grep -Eq "$r_pat" "$T/err" || why="${why}stderr lacks /$r_pat/: $(errtext)"
    report "$r_name" "$why"
}

S="--phi 0.2 --warmup 10 --collisions 20 --quiet"

# ------------------------------------------------------------------
# the configuration file's form

cat >"$T/mix.ini" <<'EOF'
N = 600
[species small]
count = 400
diameter = 1
mass = 1
[species big]
count = 200
diameter = 2
mass = 8
kappa = 0.5
[pair small big]
e = 0.8
EOF
rg run "$T/mix.ini" $S --e 0.95 --out "$T/ini"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
[ "$(key "$T/ini/summary.json" species.small.N)" = 400 ] || why="${why}small N; "
[ "$(key "$T/ini/summary.json" species.big.N)" = 200 ] || why="${why}big N; "
[ "$(key "$T/ini/summary.json" species.big.kappa)" = 0.5 ] || why="${why}big kappa; "
[ "$(key "$T/ini/summary.json" species.small.kappa)" = 0.4 ] || why="${why}small kappa (--kappa); "
[ "$(key "$T/ini/summary.json" pairs.small-big.e)" = 0.8 ] || why="${why}pair e; "
[ "$(key "$T/ini/summary.json" pairs.big-big.e)" = 0.95 ] || why="${why}big-big e (--e); "
report "[species] counts, kappa and [pair] e reach summary.json; the rest the flags" "$why"

# ------------------------------------------------------------------
# --species

rg run --N 500 $S --species small:0.5:1:1,big:0.5:2 --out "$T/flag"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
[ "$(key "$T/flag/summary.json" species.big.mass)" = 8 ] || why="${why}big's mass is not 2^3; "
[ "$(key "$T/flag/summary.json" species.big.N)" = 250 ] || why="${why}big N; "
report "--species NAME:FRACTION:DIAMETER, mass diameter^3" "$why"
rg check "$T/flag"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(grep FAIL "$T/out" | tr '\n' '|')"
grep -q 'closer than (d_i + d_j) / 2' "$T/out" || why="${why}no overlap check with radii; "
report "roughgas check passes a mixture run, overlaps by the sum of radii" "$why"

# the big spheres overlapping in final.xyz: check must see it (only
# the radii tell it: the distance is above 1)
python3 - "$T/flag/final.xyz" <<'EOF'
import sys
p = sys.argv[1]
lines = open(p).read().split("\n")
# the last particle (a big one) moved next to the one before it
a = lines[2 + 498].split()
b = lines[2 + 499].split()
b[1] = repr(float(a[1]) + 1.5)
b[2], b[3] = a[2], a[3]
lines[2 + 499] = " ".join(b)
open(p, "w").write("\n".join(lines))
EOF
rg check "$T/flag"
why=
grep -q 'FAIL no overlaps' "$T/out" || why="no overlap found: $(grep overlaps "$T/out")"
report "roughgas check finds two big spheres 1.5 apart" "$why"

refuse "fractions must add up to 1" "add up to 0.9" run --species a:0.5,b:0.4
refuse "the first species' diameter is 1" "length unit" run --species a:0.5:2,b:0.5
refuse "a non-number in --species" "not a number" run --species a:x
refuse "a species named twice" "twice" run --species a:0.5,a:0.5
refuse "a bad species name" "letters, digits" run --species 'a b:0.5,c:0.5' --out "$T/x"
printf '[pair a b]\ne = 0.5\n[species a]\nfraction = 1\n' >"$T/p.ini"
refuse "a pair of an unknown species" "no species 'b'" run "$T/p.ini"
printf '[species a]\nfraction = 1\nweight = 2\n' >"$T/w.ini"
refuse "an unknown species key" "unknown key 'weight'" run "$T/w.ini"
printf '[species a]\ncount = 10\n' >"$T/c.ini"
refuse "counts against --N" "add up to 10, --N says 20" run "$T/c.ini" --N 20
refuse "--species on --resume" "cannot be given" run --resume "$T/flag" --species a:1

# ------------------------------------------------------------------
# XYZ: species names, radii and masses written, and read back by --from

why=
X="$T/ini/final.xyz"
sed -n 2p "$X" | grep -q 'Properties=type:S:1:pos:R:3:velo:R:3:omega:R:3:radius:R:1:masses:R:1:momenta:R:3 ' ||
    why="no mass column in Properties; "
[ "$(awk 'NR > 2 && $1 == "small" && $11 == 0.5 && $12 == 1' "$X" | wc -l)" -eq 400 ] ||
    why="${why}not 400 lines 'small ... 0.5 1'; "
[ "$(awk 'NR > 2 && $1 == "big" && $11 == 1 && $12 == 8' "$X" | wc -l)" -eq 200 ] ||
    why="${why}not 200 lines 'big ... 1 8'; "
report "final.xyz: species names, radius and mass columns" "$why"

# the big ones first in the file: still small (radius 0.5) is species 0
{ sed -n 1,2p "$X"; awk 'NR > 2 && $1 == "big"' "$X"; awk 'NR > 2 && $1 == "small"' "$X"; } >"$T/swap.xyz"
rg run --from "$T/swap.xyz" --warmup 2 --collisions 4 --quiet --out "$T/from"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
[ "$(key "$T/from/summary.json" species.small.index)" = 0 ] || why="${why}small is not species 0; "
[ "$(key "$T/from/summary.json" species.big.N)" = 200 ] || why="${why}big N; "
[ "$(key "$T/from/summary.json" species.big.mass)" = 8 ] || why="${why}big mass; "
[ "$(key "$T/from/summary.json" phi)" = 0.2 ] || why="${why}phi $(key "$T/from/summary.json" phi) (the total, 0.2); "
report "--from reads species back from names, radii and masses" "$why"
rg check "$T/from"
report "roughgas check passes the run from a mixture's XYZ" \
    "$([ "$rc" -eq 0 ] || grep FAIL "$T/out" | tr '\n' '|')"

# unit masses of unequal diameters: the mass column is written (without
# it --from would take d^3), and they come back with mass 1
rg run --N 300 --species a:0.5:1:1,b:0.5:2:1 $S --out "$T/um"
rg run --from "$T/um/final.xyz" --warmup 0 --collisions 2 --quiet --out "$T/um2"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
sed -n 2p "$T/um/final.xyz" | grep -q ':radius:R:1:masses:R:1:momenta:R:3 ' || why="${why}no mass column; "
[ "$(key "$T/um2/summary.json" species.b.mass)" = 1 ] || why="${why}b's mass $(key "$T/um2/summary.json" species.b.mass), not 1; "
report "unit masses of diameter 2 keep mass 1 through final.xyz" "$why"

# no mass column: mass d^3; an unnamed second radius: its own species
rg run --N 200 --phi 0.01 --warmup 0 --collisions 2 --quiet --out "$T/mono"
awk 'NR <= 2 { print; next }
     NR % 4 == 0 { $11 = 0.45 } { print }' "$T/mono/final.xyz" >"$T/r6.xyz"
rg run --from "$T/r6.xyz" --warmup 0 --collisions 2 --quiet --out "$T/r6"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(errtext); "
[ "$(key "$T/r6/summary.json" species.S_1.diameter)" = 0.9 ] || why="${why}no species S_1 of diameter 0.9; "
m=$(key "$T/r6/summary.json" species.S_1.mass)
python3 -c "import sys; sys.exit(abs($m - 0.729) > 1e-12)" 2>/dev/null || why="${why}mass $m, not 0.9^3; "
report "--from: a second radius is a second species, mass d^3 without a mass column" "$why"
rg run --from "$T/r6.xyz" --species a:1 --out "$T/x2"
why=
[ "$rc" -eq 2 ] && grep -q 'cannot be given' "$T/err" || why="exit status $rc: $(errtext)"
report "--from with species columns refuses --species" "$why"

# ------------------------------------------------------------------
# a species' parameter as a sweep axis: '/' between species in a list

rg sweep --N 400 --phi 0.2 --warmup 2 --collisions 4 --quiet --out "$T/sw" \
    --species small:0.5:1:1/big:0.5:2:2,small:0.5:1:1/big:0.5:2:8
why=
[ "$rc" -eq 0 ] || why="sweep: exit status $rc: $(errtext); "
"$BIN" collect "$T/sw" >"$T/sw.tsv" 2>"$T/err" || why="${why}collect failed: $(errtext); "
masses=$(python3 -c 'import csv,sys
r = list(csv.reader(open(sys.argv[1]), delimiter="\t"))
k = r[0].index("species.big.mass")
print(" ".join(sorted(x[k] for x in r[1:])))' "$T/sw.tsv" 2>/dev/null)
[ "$masses" = "2 8" ] || why="${why}collect's species.big.mass column: '$masses'; "
report "a sweep over the mass ratio (--species list with '/'), collected" "$why"

# ------------------------------------------------------------------
# SIGTERM and --resume: the same bits as an uninterrupted run

P="--N 1000 --phi 0.2 --warmup 50 --collisions 800 --species small:0.6:1:1,big:0.4:2:8 --beta 0.3 --quiet"
term_resume "a SIGTERM'd mixture resumes bit for bit" $P

finish
