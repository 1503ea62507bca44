#!/bin/sh
# cli_paper.sh - end to end: roughgas paper at a tiny size (N 250, 10 + 40
# collisions per particle, the paper's whole grid of 55 runs) must produce
# every figure as PNG and SVG with gnuplot silent, and the report with every
# claim; running it again redoes nothing; bad input is refused in one line.
#   usage: sh tests/cli_paper.sh build/roughgas   (from the repo root)
# The last line is "N passed, N failed". About 30-60 s.
# shellcheck disable=SC2086
set -u

. "$(dirname "$0")/lib.sh"
"$BIN" paper --help >/dev/null 2>&1 || setup_fail "$BIN has no paper command"
command -v gnuplot >/dev/null 2>&1 || setup_fail "gnuplot is not installed (tools/deps.sh installs gnuplot-nox)"

make_tmp paper
trap 'rm -rf "$T"' EXIT
trap 'exit 1' HUP INT TERM

TINY="--N 250 --warmup 10 --collisions 40 --jobs 2 --quiet"
P="$T/p"

# --- the whole job -----------------------------------------------------
rg paper $TINY --out "$P"
report "paper exits 0" "$([ "$rc" -eq 0 ] || echo "exit $rc")" ": $(tail -c 600 "$T/err")"
grep -q "expect about" "$T/err" &&
    ok "paper states the expected time up front" ||
    fail "paper states the expected time up front" "$(head -c 300 "$T/err")"
n=$(ls -d "$P"/runs/*/ | wc -l)
report "55 run directories" "$([ "$n" -eq 55 ] || echo "$n")"
n=$(ls "$P"/runs/*/summary.json 2>/dev/null | wc -l)
report "55 complete runs" "$([ "$n" -eq 55 ] || echo "$n")"
n=$(awk 'END { print NR }' "$P/table.tsv" 2>/dev/null)
report "table.tsv: a header and 55 rows" "$([ "${n:-0}" -eq 56 ] || echo "${n:-no file}")"
for f in fig1a fig1b fig2 fig3a fig3b fig4 fig4local fig5; do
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
report "gnuplot said nothing (no gnuplot.log left)" \
    "$([ ! -e "$P/figures/gnuplot.log" ] || head -c 300 "$P/figures/gnuplot.log")"
report "no temporary files left" \
    "$(ls -a "$P" "$P/figures" | grep -E '\.tmp' | head -3)"
for claim in "at e = 0.5, β = 0" "at e = 1, β = 0 differs from 1/3" \
    "θ/(θ+T)" "Gaussian VDFs at e = 1, β = -0.999" "Gaussian VDFs at e = 1, β = 1" \
    "for C at β = −0.999" "for Ω at β = 1" "G_CC^xx grows" "about 90 %"; do
    grep -F "$claim" "$P/report.md" | grep -q '^|' &&
        ok "report: claim row '$claim'" ||
        fail "report: claim row '$claim'" "missing"
done
rows=$(grep -c '^| [01]\.*[0-9]* | [-0-9.]*' "$P/report.md")
report "report: a row for every point" "$([ "$rows" -ge 55 ] || echo "$rows rows")"
report "report.html is a complete page" \
    "$(tail -n 1 "$P/report.html" | grep -q '</html>' || echo 'no </html>')"
# the verdicts are computed: the claims table has no undefined numbers
report "report: no nan or inf" "$(grep -inE '\bnan\b|\binf\b' "$P/report.md" | head -3)"

# --- again: nothing is redone --------------------------------------------
stamp=$(stat -c %Y "$P/runs/N250_e0.9_beta0/summary.json")
sleep 1
rg paper $TINY --out "$P"
report "the same command again exits 0" "$([ "$rc" -eq 0 ] || echo "exit $rc: $(head -c 300 "$T/err")")"
report "... and redoes no run" \
    "$([ "$(stat -c %Y "$P/runs/N250_e0.9_beta0/summary.json")" = "$stamp" ] || echo 'summary rewritten')"
# a killed run is carried on: remove one result, run again
rm "$P/runs/N250_e0.5_beta1/summary.json"
rg paper $TINY --out "$P"
report "a missing run is redone" \
    "$([ "$rc" -eq 0 ] && [ -s "$P/runs/N250_e0.5_beta1/summary.json" ] || echo "exit $rc")"

# --- report again -------------------------------------------------------
cp "$P/report.md" "$T/report.before"
cp "$P/report.html" "$T/report.html.before"
rg report "$P"
report "roughgas report DIR" \
    "$([ "$rc" -eq 0 ] && grep -q 'Claims of the paper' "$P/report.md" || echo "exit $rc")"
report "roughgas report writes the same bytes again (report.md, report.html)" \
    "$(cmp "$T/report.before" "$P/report.md" 2>&1; cmp "$T/report.html.before" "$P/report.html" 2>&1)"

# --- gnuplot missing: refused up front, earlier figures kept ---------------
cp "$P/figures/fig4.png" "$T/fig4.before"
mkdir "$T/bin"
PATH="$T/bin" "$BIN" paper $TINY --out "$P" >"$T/out" 2>"$T/err"
rc=$?
one_line "without gnuplot: refused in one line"
grep -q gnuplot-nox "$T/err" && ok "... naming the package" || fail "... naming the package" "$(head -c 200 "$T/err")"
report "... and the earlier figures are kept" \
    "$(cmp -s "$P/figures/fig4.png" "$T/fig4.before" || echo 'fig4.png changed or removed')"

# --- shards: 1/2 runs its half and draws nothing; 2/2 completes and draws -
rg paper $TINY --out "$T/sh" --shard 1/2
n=$(ls "$T"/sh/runs/*/summary.json 2>/dev/null | wc -l)
report "paper --shard 1/2 runs its half, draws nothing yet" \
    "$([ "$rc" -eq 0 ] && [ "$n" -ge 27 ] && [ "$n" -le 28 ] && [ ! -e "$T/sh/report.md" ] && grep -q 'still to come' "$T/err" || echo "exit $rc, $n runs")"
rg paper $TINY --out "$T/sh" --shard 2/2
n=$(ls "$T"/sh/runs/*/summary.json 2>/dev/null | wc -l)
report "paper --shard 2/2 completes the grid and draws every figure" \
    "$([ "$rc" -eq 0 ] && [ "$n" -eq 55 ] && [ -s "$T/sh/report.md" ] && [ -s "$T/sh/figures/fig5.svg" ] || echo "exit $rc, $n runs")"
rg paper --shard 3/2 --dry-run
one_line "--shard 3/2 is refused"

# --- the tails preset and the Fig. 4 section ------------------------------
PT="$T/tails"
rg paper --tails --N 250 --warmup 10 --collisions 200 --jobs 2 --quiet --out "$PT"
n=$(ls "$PT"/runs/*/summary.json 2>/dev/null | wc -l)
report "--tails: 8 runs, exit 0" "$([ "$rc" -eq 0 ] && [ "$n" -eq 8 ] || echo "exit $rc, $n runs: $(tail -c 300 "$T/err")")"
report "--tails: paper.cfg says study tails" "$(grep -qx 'study tails' "$PT/paper.cfg" || echo 'no study line')"
report "--tails: fig4 and fig4local only, gnuplot silent" \
    "$([ -s "$PT/figures/fig4.png" ] && [ -s "$PT/figures/fig4local.svg" ] &&
        [ ! -e "$PT/figures/fig1a.png" ] && [ ! -e "$PT/figures/gnuplot.log" ] || ls "$PT/figures")"
report "--tails: T0 and theta0 in points.tsv" \
    "$(awk -F'\t' '$2 == "0.5" && $3 == "-0.999" { if ($5 > 50 && $6 / $5 > 1e-4 && $6 / $5 < 2e-4) ok = 1 } END { if (!ok) print "no near-steady start" }' "$PT/points.tsv")"
report "--tails: the report's Fig. 4 section" \
    "$(grep -q 'Fig. 4: what the tail exponents depend on' "$PT/report.md" &&
        grep -q 'What the measurements support' "$PT/report.md" || echo 'missing')"
w=$(grep -c . "$PT/runs/N250_e0.5_beta1/tailfit.tsv")
report "tailfit.tsv: a row per window, component and block" \
    "$([ "$w" -gt 200 ] && grep -q "$(printf 'C\tpooled\t2\t20\tall\t')" "$PT/runs/N250_e0.5_beta1/tailfit.tsv" &&
        grep -q "$(printf 'Omega\tz\t1.5\t100\t3\t')" "$PT/runs/N250_e0.5_beta1/tailfit.tsv" || echo "$w lines")"
rg paper --quick --N 250 --warmup 10 --collisions 200 --out "$PT"
one_line "the tails directory refuses the 2008 grid"
rg paper --tails --study friction --dry-run
one_line "--tails with --study"

# --- run --theta0 ---------------------------------------------------------
rg run --N 250 --warmup 0 --collisions 2 --T0 3 --theta0 0.01 --quiet --out "$T/th"
report "run --theta0: the first sample has theta = theta0, T = T0" \
    "$(awk -F'\t' '!/^#/ && $1 != "t" { if ($4 + 0 != 3 || $5 + 0 != 0.01) print "T " $4 ", theta " $5; exit }' "$T/th/timeseries.tsv")"
rg run --from "$T/th/final.xyz" --theta0 1 --quiet --out "$T/th2"
one_line "--theta0 with --from is refused"
rg run --N 250 --theta0 -1 --quiet --out "$T/th3"
one_line "--theta0 < 0 is refused"

# --- bad input ----------------------------------------------------------
rg paper $TINY --out "$P" --collisions 41
one_line "other settings in the same directory are refused"
rg paper --quick --full --dry-run
one_line "--quick with --full"
rg paper --N 10 --dry-run
one_line "--N out of range"
rg paper --collisions 2.5 --dry-run
one_line "fractional --collisions"
rg paper --frobnicate
one_line "an unknown option"
rg paper --out "$T/it's" --dry-run
one_line "a quote in --out"
rg paper --plots "$T" --dry-run
one_line "--plots without the scripts"
mkdir -p "$T/notpaper/runs"
rg paper $TINY --out "$T/notpaper"
one_line "a directory with runs/ but no paper.cfg"
rg report "$T"
one_line "report of a directory that is not a paper directory"
printf 'mode quick\nN x\n' >"$P/paper.cfg"
rg report "$P"
one_line "report with a malformed paper.cfg"
rg paper --dry-run --out "$T/dry"
report "--dry-run runs nothing" \
    "$([ "$rc" -eq 0 ] && [ ! -e "$T/dry" ] || echo "exit $rc")"

finish
