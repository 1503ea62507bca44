#!/bin/sh
# cli_hcs.sh - end to end: roughgas paper --study hcs --quick (N 1000, the
# whole grid of 79 runs: 39 cooling, one at 2N, 39 driven) must produce
# every point with its hcs_series.tsv, the five figures as PNG and SVG with
# gnuplot silent, and the report of the six claims with computed verdicts;
# `roughgas report` writes it again byte for byte; running it again redoes
# nothing; the verdicts follow the data (a table.tsv made up so that
# <cos^2 Psi> is below 1/3 everywhere, then above, and the driven a20 at
# beta = -0.999 on the smooth value, then far from it); a friction study
# directory and an hcs one refuse each other in one line.
#   usage: sh tests/cli_hcs.sh build/roughgas   (from the repo root)
# The last line is "N passed, N failed". About 20-40 s.
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
"$BIN" paper --help 2>&1 | grep -q -- "--study hcs" || setup_fail "$BIN has no paper --study hcs"
command -v gnuplot >/dev/null 2>&1 || setup_fail "gnuplot is not installed (tools/deps.sh installs gnuplot-nox)"

make_tmp hcs
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

Q="--study hcs --quick --jobs 2 --quiet"
P="$T/h"

# --- the plan ------------------------------------------------------------
rg paper --study hcs --quick --dry-run
report "--study hcs --quick --dry-run: 79 runs at N 1000, the expected time" \
    "$([ "$rc" -eq 0 ] && grep -q '(quick): 79 runs' "$T/err" && grep -q 'N 1000 from theta/T = 1' "$T/err" && grep -q 'expect about' "$T/err" || echo "exit $rc: $(errtext)")"
rg paper --study hcs --dry-run
report "... the default preset is N 8000 (standard)" \
    "$([ "$rc" -eq 0 ] && grep -q '(standard): 79 runs' "$T/err" && grep -q 'N 8000' "$T/err" || echo "exit $rc: $(errtext)")"

# --- the whole study ---------------------------------------------------------
rg paper $Q --out "$P"
report "paper --study hcs --quick exits 0" "$([ "$rc" -eq 0 ] || echo "exit $rc")" ": $(tail -c 600 "$T/err")"
n=$(ls "$P"/runs/*/summary.json 2>/dev/null | wc -l)
report "79 complete runs" "$([ "$n" -eq 79 ] || echo "$n")"
why=""
for e in 0.9 0.7 0.5; do
    for b in -0.999 -0.99 -0.95 -0.9 -0.75 -0.5 -0.25 0 0.25 0.5 0.75 0.9 1; do
        f="$P/runs/N1000_e${e}_beta${b}_drive-white0/hcs_series.tsv"
        [ -s "$f" ] || why="$why $f"
        [ "$(ls -d "$P"/runs/N1000_e${e}_beta${b}_drive-white0.* 2>/dev/null | wc -l)" -eq 1 ] || why="$why driven e$e b$b"
    done
done
[ -s "$P/runs/N2000_e0.7_beta0_drive-white0/hcs_series.tsv" ] || why="$why the 2N run"
report "every cooling and driven point, named N_e_beta_drive-white, with its series" "$why"
R="$P/runs/N1000_e0.7_beta0_drive-white0"
report "a cooling run: no warm-up, no shear, theta/T = 1 at the start, 121 configurations" \
    "$(grep -q '"warmup": 0,' "$R/summary.json" && grep -q '"shear": 0,' "$R/summary.json" &&
        awk '!/^#/ && $1 == 0 { ok = ($5 == 1) } END { exit !ok }' "$R/hcs_series.tsv" &&
        [ "$(grep -Evc '^(#|k	)' "$R/hcs_series.tsv")" -eq 121 ] || echo "$(head -c 300 "$R/hcs_series.tsv")")"
d=$(ls -d "$P"/runs/N1000_e0.9_beta0_drive-white0.*)
T_d=$(sed -n 's/^  "T": \(.*\),$/\1/p' "$d/summary.json")
report "a driven run is steady with T near 1 (the drive's choice)" \
    "$(grep -q '"steady": true' "$d/summary.json" && awk -v t="$T_d" 'BEGIN { exit !(t > 0.8 && t < 1.25) }' || echo "T $T_d")"
for f in hcs_lambda hcs_ratio hcs_cumulants hcs_settle hcs_pcos; do
    why=""
    if [ ! -s "$P/figures/$f.png" ]; then
        why="no $f.png"
    elif [ "$(head -c 4 "$P/figures/$f.png" | od -An -c | tr -d ' ')" != "211PNG" ]; then
        why="$f.png is not a PNG"
    elif ! grep -q "<svg" "$P/figures/$f.svg" 2>/dev/null; then
        why="no or bad $f.svg"
    elif ! grep -q "figures/$f.png" "$P/report.md"; then
        why="$f not in the report"
    fi
    report "figure $f (PNG, SVG, in the report)" "$why"
done
report "gnuplot said nothing (no gnuplot.log left)" \
    "$([ ! -e "$P/figures/gnuplot.log" ] || head -c 300 "$P/figures/gnuplot.log")"
report "no figure of the 2008 paper" "$(ls "$P/figures" | grep -E '^fig' | head -3)"
rows=$(grep -cE '^\| [1-6] \| .*\| (confirmed|not confirmed|not judged)' "$P/report.md")
report "report: six claims, each with a verdict" "$([ "$rows" -eq 6 ] || echo "$rows rows")"
rows=$(grep -cE '^\| (cooling|driven) N [0-9]+ \| ' "$P/report.md")
report "report: a row for every point" "$([ "$rows" -eq 79 ] || echo "$rows rows")"
report "report: no nan" "$(grep -inE '\bnan\b' "$P/report.md" | head -3)"
cp "$P/report.md" "$T/report.first"
rg report "$P"
report "roughgas report writes the same report byte for byte" \
    "$([ "$rc" -eq 0 ] && cmp -s "$P/report.md" "$T/report.first" || echo "exit $rc: $(diff "$P/report.md" "$T/report.first" | head -4)")"

# --- again: nothing is redone ---------------------------------------------
stamp=$(stat -c %Y "$R/summary.json" 2>/dev/null)
sleep 1
rg paper $Q --out "$P"
report "the same command again exits 0 and redoes no run" \
    "$([ "$rc" -eq 0 ] && [ "$(stat -c %Y "$R/summary.json")" = "$stamp" ] || echo "exit $rc: $(errtext)")"

# --- the verdicts follow the data --------------------------------------------
# claim 2: hcs_Lambda of every cooling point 0.30 +- 0.001 (below 1/3), then
# 0.36 (above); claim 5: the driven a20 at beta -0.999 the smooth
# white-noise value of its e +- 0.002, then 0.05 more
fake() { # LAMBDA A20SHIFT
    awk -F'\t' -v OFS='\t' -v lam="$1" -v sh="$2" '
    NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print; next }
    {
        e = $c["e"] + 0
        if ($1 ~ /_drive-white0$/) { $c["hcs_Lambda"] = lam; $c["hcs_Lambda_err"] = 0.001 }
        else if ($c["beta"] + 0 < -0.998) {
            a2 = 16 * (1 - e) * (1 - 2 * e * e) / (241 - 177 * e + 30 * e * e * (1 - e))
            $c["hcs_a20"] = a2 + sh; $c["hcs_a20_err"] = 0.002
        }
        print
    }' "$T/table.real" >"$P/table.tsv"
}
cp "$P/table.tsv" "$T/table.real"
fake 0.30 0
rg report "$P"
report "claim 2 confirmed when <cos^2 Psi> is below 1/3 everywhere" \
    "$(grep -E '^\| 2 \| ' "$P/report.md" | grep -q '| confirmed' || grep -E '^\| 2 \| ' "$P/report.md" | head -c 400)"
report "claim 5 confirmed when the driven a20 is the smooth value" \
    "$(grep -E '^\| 5 \| ' "$P/report.md" | grep -q '| confirmed' || grep -E '^\| 5 \| ' "$P/report.md" | head -c 400)"
fake 0.36 0.05
rg report "$P"
report "claim 2 not confirmed when it is above 1/3 everywhere" \
    "$(grep -E '^\| 2 \| ' "$P/report.md" | grep -q '| not confirmed' || grep -E '^\| 2 \| ' "$P/report.md" | head -c 400)"
report "claim 5 not confirmed when the driven a20 is 0.05 off" \
    "$(grep -E '^\| 5 \| ' "$P/report.md" | grep -q '| not confirmed' || grep -E '^\| 5 \| ' "$P/report.md" | head -c 400)"
cp "$T/table.real" "$P/table.tsv"

# --- refusals -----------------------------------------------------------------
rg paper --study friction --N 250 --warmup 10 --collisions 40 --quiet --out "$P"
one_line "the friction study in an hcs directory is refused"
grep -q 'cooling-state study' "$T/err" && ok "... naming what the directory holds" ||
    fail "... naming what the directory holds" "$(errtext)"
rg paper $Q --out "$P" --collisions 61
one_line "other settings in the same hcs directory are refused"
rg paper --study hcs --tails
one_line "--tails with --study hcs"

finish
