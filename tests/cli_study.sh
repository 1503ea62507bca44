#!/bin/sh
# cli_study.sh - end to end: roughgas paper --study friction at a tiny size
# (N 250, 10 + 40 collisions per particle, the study's whole grid of 36
# runs) must produce every point, the figures fric1-fric4 as PNG and SVG
# with gnuplot silent, and the report of trends; running it again redoes
# nothing; shards split the grid; the report's trend sentences follow the
# data (a table.tsv made up so that theta/(theta+T) rises with mu and
# <cos^2 Psi> falls, written as a report again: the sentences must say so);
# a paper directory and a study directory refuse each other in one line.
#   usage: sh tests/cli_study.sh build/roughgas   (from the repo root)
# The last line is "N passed, N failed". About 10-20 s.
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
"$BIN" paper --help 2>&1 | grep -q -- "--study" || setup_fail "$BIN has no paper --study"
command -v gnuplot >/dev/null 2>&1 || setup_fail "gnuplot is not installed (tools/deps.sh installs gnuplot-nox)"

make_tmp study
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

TINY="--study friction --N 250 --warmup 10 --collisions 40 --jobs 2 --quiet"
P="$T/s"

# --- the plan ------------------------------------------------------------
rg paper --study friction --dry-run
report "--study friction --dry-run: 36 runs, the expected time" \
    "$([ "$rc" -eq 0 ] && grep -q '36 runs' "$T/err" && grep -q 'expect about' "$T/err" || echo "exit $rc: $(errtext)")"
rg paper --dry-run
report "... the default is still the 2008 paper (55 runs)" \
    "$([ "$rc" -eq 0 ] && grep -q '^roughgas paper --quick: 55 runs' "$T/err" || echo "exit $rc: $(errtext)")"

# --- the whole study -------------------------------------------------------
rg paper $TINY --out "$P"
report "paper --study friction exits 0" "$([ "$rc" -eq 0 ] || echo "exit $rc")" ": $(tail -c 600 "$T/err")"
n=$(ls "$P"/runs/*/summary.json 2>/dev/null | wc -l)
report "36 complete runs" "$([ "$n" -eq 36 ] || echo "$n")"
why=""
for e in 0.9 0.7 0.5; do
    for b in 0.4 1; do
        for m in 0 0.05 0.1 0.2 0.5 inf; do
            [ -s "$P/runs/N250_e${e}_beta${b}_mu$m/summary.json" ] || why="$why N250_e${e}_beta${b}_mu$m"
        done
    done
done
report "every point of the grid, named N_e_beta_mu" "$why"
grep -q '"mu": "inf"' "$P/runs/N250_e0.5_beta1_muinf/summary.json" &&
    grep -q '"mu": 0.0500' "$P/runs/N250_e0.5_beta1_mu0.05/summary.json" &&
    grep -q '"beta": 0.4000' "$P/runs/N250_e0.9_beta0.4_mu0.1/summary.json" &&
    ok "the runs have their e, beta0 and mu" ||
    fail "the runs have their e, beta0 and mu" "$(grep -E '"(mu|beta)"' "$P/runs/N250_e0.5_beta1_mu0.05/summary.json" | tr '\n' ' ')"
n=$(awk 'END { print NR }' "$P/table.tsv" 2>/dev/null)
report "table.tsv: a header and 36 rows" "$([ "${n:-0}" -eq 37 ] || echo "${n:-no file}")"
report "paper.cfg names the study and its mu" \
    "$(grep -q '^study friction$' "$P/paper.cfg" && grep -q '^mu 0 0.05 0.1 0.2 0.5 inf$' "$P/paper.cfg" || echo "$(tr '\n' '|' <"$P/paper.cfg")")"
for f in fric1 fric2 fric3 fric4; do
    why=""
    if [ ! -s "$P/figures/$f.png" ]; then
        why="no $f.png"
    elif [ "$(head -c 4 "$P/figures/$f.png" | od -An -c | tr -d ' ')" != "211PNG" ]; then
        why="$f.png is not a PNG"
    elif ! grep -q "<svg" "$P/figures/$f.svg" 2>/dev/null; then
        why="no or bad $f.svg"
    elif ! grep -q "figures/$f.png" "$P/report.md" ||
        ! grep -q "figures/$f.png" "$P/report.html"; then
        why="$f not in the report"
    fi
    report "figure $f (PNG, SVG, in the report)" "$why"
done
report "no figure of the 2008 paper drawn" "$(ls "$P/figures" | grep -E '^fig[1-5]' | head -3)"
report "gnuplot said nothing (no gnuplot.log left)" \
    "$([ ! -e "$P/figures/gnuplot.log" ] || head -c 300 "$P/figures/gnuplot.log")"
grep -q '∞' "$P/figures/fric1.svg" && ok "fric1: mu = inf at a tic labelled ∞" ||
    fail "fric1: mu = inf at a tic labelled ∞" "no ∞ in fric1.svg"
for s in "## What friction changes" "## Trends against μ" "## Every point" "no verdicts"; do
    grep -qF "$s" "$P/report.md" && ok "report: '$s'" || fail "report: '$s'" "missing"
done
rows=$(grep -cE '^\| 0\.[579] \| (0\.4|1) \| (0|0\.05|0\.1|0\.2|0\.5|∞) \| ' "$P/report.md")
report "report: a row for every point" "$([ "$rows" -eq 36 ] || echo "$rows rows")"
rows=$(grep -c '^| θ/(θ+T) (cell-wise) | ' "$P/report.md")
report "report: a θ/(θ+T) trend for every (e, β0)" "$([ "$rows" -eq 6 ] || echo "$rows rows")"
report "report: no verdict words" "$(grep -inE 'confirmed|disagree|verdict:' "$P/report.md" | head -3)"
report "report: no nan" "$(grep -inE '\bnan\b' "$P/report.md" | head -3)"
report "report.html is a complete page" \
    "$(tail -n 1 "$P/report.html" | grep -q '</html>' || echo 'no </html>')"

# --- again: nothing is redone ---------------------------------------------
stamp=$(stat -c %Y "$P/runs/N250_e0.9_beta0.4_mu0.1/summary.json")
sleep 1
rg paper $TINY --out "$P"
report "the same command again exits 0 and redoes no run" \
    "$([ "$rc" -eq 0 ] && [ "$(stat -c %Y "$P/runs/N250_e0.9_beta0.4_mu0.1/summary.json")" = "$stamp" ] || echo "exit $rc: $(errtext)")"
rm "$P/runs/N250_e0.7_beta1_mu0.2/summary.json"
rg paper $TINY --out "$P"
report "a missing run is redone" \
    "$([ "$rc" -eq 0 ] && [ -s "$P/runs/N250_e0.7_beta1_mu0.2/summary.json" ] || echo "exit $rc")"

# --- the trend sentences follow the data ------------------------------------
# theta_over_T_cell made to rise with mu (r = 0.02 + 0.1 k at the k-th mu,
# error 0.001), Lambda_cell to fall (0.33 - 0.01 k, error 0.001), T flat
# within its error (100 +- 5, 100.5 at odd k), every point steady
awk -F'\t' -v OFS='\t' '
NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print; next }
{
    m = $1; sub(/.*_mu/, "", m)
    k = (m == "0") ? 0 : (m == "0.05") ? 1 : (m == "0.1") ? 2 : (m == "0.2") ? 3 : (m == "0.5") ? 4 : 5
    $c["theta_over_T_cell"] = 0.02 + 0.1 * k; $c["theta_over_T_cell_err"] = 0.001
    $c["Lambda_cell"] = 0.33 - 0.01 * k; $c["Lambda_cell_err"] = 0.001
    $c["T"] = 100 + 0.5 * (k % 2); $c["T_err"] = 5
    $c["steady"] = "true"
    print
}' "$P/table.tsv" >"$T/table.fake" && cp "$T/table.fake" "$P/table.tsv"
rg report "$P"
report "roughgas report of the study directory" "$([ "$rc" -eq 0 ] || echo "exit $rc: $(errtext)")"
n=$(grep '^| θ/(θ+T) (cell-wise) | ' "$P/report.md" | grep -c '| rises with μ: ')
report "a rising θ/(θ+T): 'rises with μ' at every (e, β0)" "$([ "$n" -eq 6 ] || echo "$n of 6: $(grep '^| θ/(θ+T)' "$P/report.md" | head -2)")"
n=$(grep '^| ⟨cos²Ψ⟩ (cell-wise) | ' "$P/report.md" | grep -c '| falls with μ: ')
report "a falling ⟨cos²Ψ⟩: 'falls with μ' at every (e, β0)" "$([ "$n" -eq 6 ] || echo "$n of 6")"
n=$(grep '^| T / (γ̇d)² | ' "$P/report.md" | grep -c '| no change beyond the error bars')
report "a flat T: 'no change beyond the error bars'" "$([ "$n" -eq 6 ] || echo "$n of 6")"
grep -qF -- '- θ/(θ+T) (cell-wise): rises with μ at 6 (' "$P/report.md" &&
    ok "summary: θ/(θ+T) rises with μ at 6 (e, β0)" ||
    fail "summary: θ/(θ+T) rises with μ at 6 (e, β0)" "$(grep -F -- '- θ/(θ+T)' "$P/report.md")"
# every point steady now: the figures must still draw without a word from
# gnuplot (no open symbols to draw)
PL=$(cd "$(dirname "$0")/../plots" && pwd)
why=""
for f in fric1 fric2 fric3; do
    gnuplot -e "plots='$PL'; runs='$P/runs'; table='$P/table.tsv'; outbase='$T/$f'; fmt='png'; N=250; Nlo=250; Nhi=250; kappa=0.4; elist='0.9 0.7 0.5'; blist='0.4 1'; mulist='0 0.05 0.1 0.2 0.5 inf'" "$PL/$f.gp" >"$T/gp.out" 2>&1 || why="$why $f failed"
    [ -s "$T/gp.out" ] && why="$why $f: $(head -c 200 "$T/gp.out")"
done
report "every point steady: fric1-fric3 draw, gnuplot silent" "$why"
# the same table turned round: theta/(theta+T) falls
awk -F'\t' -v OFS='\t' '
NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print; next }
{ $c["theta_over_T_cell"] = 0.6 - $c["theta_over_T_cell"]; print }' "$T/table.fake" >"$P/table.tsv"
rg report "$P"
n=$(grep '^| θ/(θ+T) (cell-wise) | ' "$P/report.md" | grep -c '| falls with μ: ')
report "... and turned round: 'falls with μ'" "$([ "$n" -eq 6 ] || echo "$n of 6")"

# --- shards -----------------------------------------------------------------
rg paper $TINY --out "$T/sh" --shard 1/2
n=$(ls "$T"/sh/runs/*/summary.json 2>/dev/null | wc -l)
report "--shard 1/2 runs its half, draws nothing yet" \
    "$([ "$rc" -eq 0 ] && [ "$n" -eq 18 ] && [ ! -e "$T/sh/report.md" ] && grep -q 'still to come' "$T/err" || echo "exit $rc, $n runs")"
rg paper $TINY --out "$T/sh" --shard 2/2
n=$(ls "$T"/sh/runs/*/summary.json 2>/dev/null | wc -l)
report "--shard 2/2 completes the grid and draws" \
    "$([ "$rc" -eq 0 ] && [ "$n" -eq 36 ] && [ -s "$T/sh/report.md" ] && [ -s "$T/sh/figures/fric4.svg" ] || echo "exit $rc, $n runs")"

# --- refusals -----------------------------------------------------------------
rg paper --N 250 --warmup 10 --collisions 40 --quiet --out "$P"
one_line "the 2008 paper in a study directory is refused"
grep -q 'friction study' "$T/err" && ok "... naming what the directory holds" ||
    fail "... naming what the directory holds" "$(errtext)"
rg paper $TINY --out "$P" --collisions 41
one_line "other settings in the same study directory are refused"
rg paper --study frobnicate --dry-run
one_line "an unknown study"
rg paper --study
one_line "--study without a name"

finish
