#!/bin/sh
# cli_mixsweep.sh - one parameter of a species or pair as a sweep axis
# (--species.NAME.KEY, --pair.A-B.KEY): stable point names, the
# parameter reaching each run, collect's columns, reuse of complete points
# and conflicts when the table differs; and the cell-wise analysis of a
# mixture (summary.json's per-species *_cell keys, roughgas analyse on the
# snapshots giving the same numbers).
#   usage: sh tests/cli_mixsweep.sh build/roughgas   (from the repo root)
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
make_tmp mixsweep
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

# column TSV NAME: the values of a column of a table, sorted, on one line
column() {
    python3 -c 'import csv,sys
r = list(csv.reader(open(sys.argv[1]), delimiter="\t"))
k = r[0].index(sys.argv[2])
print(" ".join(sorted(x[k] for x in r[1:])))' "$1" "$2" 2>/dev/null
}

cat >"$T/mix.ini" <<'EOF'
N = 300
phi = 0.1
[species small]
fraction = 0.5
diameter = 1
mass = 1
[species big]
fraction = 0.5
diameter = 2
mass = 8
[pair small big]
e = 0.85
EOF
L="--warmup 2 --collisions 20 --quiet"

# ------------------------------------------------------------------
# three points of the mass ratio over the config file's table

rg sweep "$T/mix.ini" $L --species.big.mass 2,4,8 --out "$T/sw"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(cat "$T/err"); "
for m in 2 4 8; do
    p="$T/sw/N300_species.big.mass$m"
    [ -f "$p/summary.json" ] || { why="${why}no point $p; "; continue; }
    [ "$(key "$p/summary.json" species.big.mass)" = "$m" ] || why="${why}$p: mass $(key "$p/summary.json" species.big.mass); "
    [ "$(key "$p/summary.json" species.big.diameter)" = 2 ] || why="${why}$p: the diameter lost; "
    [ "$(key "$p/summary.json" species.small.mass)" = 1 ] || why="${why}$p: small's mass changed; "
    [ "$(key "$p/summary.json" pairs.small-big.e)" = 0.85 ] || why="${why}$p: the [pair] e lost; "
done
report "--species.big.mass 2,4,8: three points, named by the mass, each with its mass" "$why"

"$BIN" collect "$T/sw" >"$T/sw.tsv" 2>"$T/err"
why=
[ "$(column "$T/sw.tsv" species.big.mass)" = "2 4 8" ] || why="species.big.mass column: '$(column "$T/sw.tsv" species.big.mass)'; "
for c in species.big.T_over_T0 species.big.T_over_T0_err species.big.T_cell species.big.Lambda_cell species.small.theta_cell species.big.flatness_C; do
    v=$(column "$T/sw.tsv" "$c")
    python3 -c 'import math,sys
sys.exit(not all(math.isfinite(float(x)) for x in sys.argv[1].split()) or len(sys.argv[1].split()) != 3)' "$v" 2>/dev/null ||
        why="${why}column $c: '$v'; "
done
report "collect: the axis column and the per-species (cell-wise) columns" "$why"

# the same command again: every point complete; the options in another order
rg sweep --species.big.mass 2,4,8 "$T/mix.ini" --quiet --collisions 20 --warmup 2 --out "$T/sw" --dry-run
why=
[ "$rc" -eq 0 ] || why="exit status $rc; "
[ "$(grep -c 'complete$' "$T/out")" -eq 3 ] || why="${why}not three complete points: $(cat "$T/out"); "
report "the same sweep again (options reordered): the same names, all complete" "$why"

# roughgas report on the sweep: the points and the species' table
rg report "$T/sw"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(cat "$T/err"); "
md="$T/sw/report.md"
[ -f "$md" ] && [ -f "$T/sw/report.html" ] || why="${why}no report.md/report.html; "
grep -q '^| point | species.big.mass | T |' "$md" || why="${why}no points table with the axis; "
grep -q '^| point | species | N | d | m | T_k/T | θ_k/θ | Λ_k | P_k/P | T_k/T_0 |' "$md" || why="${why}no species table; "
[ "$(grep -c '^| N300_species.big.mass[248] | big | 150 | 2 | [248] |' "$md")" -eq 3 ] || why="${why}not three rows of big; "
# the shares of T over the mixture's (N-weighted), and of P, add up to 1
python3 - "$md" <<'PY' || why="${why}T_k/T or P_k/P do not add up; "
import sys
rows = [l.split("|")[1:-1] for l in open(sys.argv[1]) if l.startswith("| N300")]
rows = [[c.strip() for c in r] for r in rows if len(r) == 11]
by = {}
for r in rows:
    by.setdefault(r[0], []).append(r)
ok = len(by) == 3
for p, rs in by.items():
    n = sum(float(r[2]) for r in rs)
    t = sum(float(r[2]) * float(r[5]) for r in rs) / n
    s = sum(float(r[8]) for r in rs)
    ok = ok and abs(t - 1) < 2e-4 and abs(s - 1) < 2e-4
sys.exit(not ok)
PY
grep -Eq '^- N300_species.big.mass8: T_big/T_small = [0-9.]+ ± [0-9.]+\.$' "$md" || why="${why}no temperature ratio line; "
report "roughgas report of a mixture sweep: points, species, T ratios" "$why"

# another base table under the same names: a conflict, not reused
sed 's/^diameter = 2$/diameter = 1.5/' "$T/mix.ini" >"$T/mix15.ini"
rg sweep "$T/mix15.ini" $L --species.big.mass 2,4,8 --out "$T/sw"
why=
[ "$rc" -eq 1 ] || why="exit status $rc (want 1); "
[ "$(grep -c 'conflict' "$T/err")" -ge 3 ] || why="${why}not three conflicts: $(cat "$T/err"); "
grep -q 'species.big.diameter = 2, the point 1.5' "$T/err" || why="${why}the difference not named; "
report "a point run with another diameter is a conflict" "$why"

# a point run with another mass under this point's name: a conflict
mv "$T/sw/N300_species.big.mass4" "$T/sw/N300_species.big.mass5"
rg sweep "$T/mix.ini" $L --species.big.mass 2,5,8 --out "$T/sw"
why=
[ "$rc" -eq 1 ] || why="exit status $rc (want 1); "
grep -q 'N300_species.big.mass5 (conflict): its summary.json has species.big.mass = 4, the point 5' "$T/err" ||
    why="${why}no mass conflict: $(cat "$T/err"); "
[ "$(grep -c conflict "$T/err")" -eq 1 ] || why="${why}other points in conflict: $(cat "$T/err"); "
report "a point run with another mass is a conflict, the others reused" "$why"

# ------------------------------------------------------------------
# a pair's parameter, over --species ('/' inside a sweep), and a table

rg sweep --N 200 --phi 0.1 --species small:0.5:1:1/big:0.5:2:8 $L \
    --pair.small-big.e 0.7,0.95 --out "$T/pe"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(cat "$T/err"); "
for e in 0.7 0.95; do
    s="$T/pe/N200_pair.small-big.e$e/summary.json"
    [ "$(key "$s" pairs.small-big.e)" = "$e" ] || why="${why}pair e at $e: $(key "$s" pairs.small-big.e); "
    [ "$(key "$s" pairs.big-big.e)" = 0.9 ] || why="${why}big-big e changed; "
done
report "--pair.small-big.e 0.7,0.95 over --species" "$why"

printf 'species.big.kappa\te\n0.5\t0.9\n0.3\t0.8\n' >"$T/points.tsv"
rg sweep "$T/mix.ini" --table "$T/points.tsv" --out "$T/tb" --dry-run
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(cat "$T/err"); "
grep -q 'N300_e0.9_species.big.kappa0.5' "$T/out" && grep -q 'N300_e0.8_species.big.kappa0.3' "$T/out" ||
    why="${why}names: $(cat "$T/out"); "
report "a table column species.big.kappa" "$why"

# refusals
refuse() {
    r_name=$1 r_pat=$2
    shift 2
    rg "$@"
    why=
    [ "$rc" -eq 2 ] || why="exit status $rc (want 2); "
    grep -Eq "$r_pat" "$T/err" || why="${why}stderr lacks /$r_pat/: $(cat "$T/err")"
    report "$r_name" "$why"
}
refuse "an unknown species is refused" "no species 'huge'" \
    sweep "$T/mix.ini" --species.huge.mass 2,3 --out "$T/r1" --dry-run
refuse "an unknown key is refused" "unknown key 'colour'" \
    run "$T/mix.ini" --species.big.colour 2 --out "$T/r2"
refuse "no species table: refused" "no species" \
    run --N 100 --species.big.mass 2 --out "$T/r3"
refuse "a pair that is none: refused" "not a pair" \
    run "$T/mix.ini" --pair.small-huge.e 0.5 --out "$T/r4"
refuse "--resume refuses it" "new-run option" \
    run --resume "$T/sw/N300_species.big.mass2" --species.big.mass 3
refuse "a fraction out of range is refused" "not in \[0, 1\]" \
    run "$T/mix.ini" --species.big.fraction 1.5 --out "$T/r5"
rg run "$T/mix.ini" --species.big.fraction 0.2 --warmup 0 --collisions 1 --quiet --out "$T/fr"
why=
[ "$rc" -eq 0 ] || why="exit status $rc: $(cat "$T/err"); "
[ "$(key "$T/fr/summary.json" species.big.N)" = 60 ] && [ "$(key "$T/fr/summary.json" species.small.N)" = 240 ] ||
    why="${why}counts $(key "$T/fr/summary.json" species.small.N) $(key "$T/fr/summary.json" species.big.N); "
report "--species.big.fraction 0.2: the other species take the rest" "$why"

# ------------------------------------------------------------------
# the cell-wise analysis of a mixture: analyse on the snapshots gives the
# run's own per-species cell-wise values

rg run "$T/mix.ini" --warmup 2 --collisions 12 --snapshot-every 1 --quiet --out "$T/an"
why=
[ "$rc" -eq 0 ] || why="run: exit status $rc: $(cat "$T/err"); "
rg analyse "$T/an"
[ "$rc" -eq 0 ] || why="${why}analyse: exit status $rc: $(cat "$T/err"); "
for s in small big; do
    for k in T_cell theta_cell Lambda_cell T_over_T0_cell alpha_C flatness_C flatness_Omega; do
        a=$(key "$T/an/analysis/analysis.json" "species.$s.$k")
        b=$(key "$T/an/summary.json" "species.$s.$k")
        [ -n "$a" ] && [ "$a" = "$b" ] || why="${why}$s.$k: analyse '$a', run '$b'; "
    done
done
[ "$(key "$T/an/analysis/analysis.json" species.big.mass)" = 8 ] || why="${why}analysis.json's mass of big; "
grep -q 'species big (N 150, d 2, m 8)' "$T/out" || why="${why}no species line: $(cat "$T/out"); "
report "analyse on a mixture's snapshots: the run's per-species cell-wise values" "$why"

# the cell-wise T of a mixture weighs m C.C: with the masses of big
# scaled, T_cell of big (m <C.C>/3) is finite, and the ratio of partial
# cell-wise temperatures is reported with an error
b=$(key "$T/an/summary.json" species.big.T_over_T0_cell_err)
python3 -c 'import sys; x = float(sys.argv[1]); sys.exit(not (x > 0 and x < 1))' "$b" 2>/dev/null
report "T_over_T0_cell with an error bar" "$([ $? -eq 0 ] || echo "error '$b'")"

finish
