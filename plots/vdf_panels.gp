# vdf_panels.gp -- the body shared by fig3a.gp and fig3b.gp (velocity distributions).
# Not a figure by itself: fig3a/fig3b set the variables below, then load this file.
#   vb         beta of the panel, as typed in blist
#   e3         the two e values (default "0.99 0.5", as in the paper)
#   mainfile   'vdf_C.tsv' or 'vdf_Omega.tsv'   (main panel and the dP inset)
#   mainblk    data block of mainfile: 0 x, 1 y, 2 z, 3 pooled components
#   mainlab    the quantity, for the axis labels (enhanced text), e.g. "C_x"
#   insfile, insblk, inslab   the same for the lower inset
# The files hold, per block, columns  x P err dP count sigma flatness  with x = value/sigma
# (sigma: the standard deviation of that component), P normalised to P(0) = 1 and
# dP = P - exp(-x^2/2).
#
# Layout: main panel  P(x), log y, one curve per e, Gaussian exp(-x^2/2) black dashed;
#         lower inset P(x) of the other velocity, log y, same e;
#         upper-right inset dP(x) = P(x) - exp(-x^2/2) for |x| < dpmax (low velocities),
#         the band showing +- the statistical error of P, for the quantity of the main panel.

if (!exists("e3")) e3 = (eidx(0.99) > 0 ? "0.99" : word(elist, 2)).' '.word(elist, ne)
if (!exists("dpmax")) dpmax = 2.5

file(i, name) = rundir(N, word(e3, i), vb).'/'.name
ls3(i) = eidx(word(e3, i))
gauss(x) = exp(-x**2 / 2)
pos(y) = (y > 0) ? y : NaN            # log scale: drop P <= 0

# ranges from the data: x symmetric to the widest bin, y one decade under the smallest P
xm = 0; pmin = 1
do for [i=1:words(e3)] {
    stats file(i, mainfile) index mainblk using 1:2 nooutput
    xm = (abs(STATS_min_x) > xm) ? abs(STATS_min_x) : xm
    xm = (abs(STATS_max_x) > xm) ? abs(STATS_max_x) : xm
    pmin = (STATS_min_y > 0 && STATS_min_y < pmin) ? STATS_min_y : pmin
}
xm = ceil(xm + 0.25) + 1     # (+1: room for the key at the upper left)
# the same for the lower inset (before any log scale is set: stats obeys it)
xi = 0; pmini = 1
do for [i=1:words(e3)] {
    stats file(i, insfile) index insblk using 1:2 nooutput
    xi = (abs(STATS_min_x) > xi) ? abs(STATS_min_x) : xi
    xi = (abs(STATS_max_x) > xi) ? abs(STATS_max_x) : xi
    pmini = (STATS_min_y > 0 && STATS_min_y < pmini) ? STATS_min_y : pmini
}
xi = ceil(xi)
ylo = 10**floor(log10(pmin) - 0.5)

set multiplot
# ---------------------------------------------------------------- main panel
eval panel(0.09, 0.11, 0.62, 0.97)
eval main_fonts
set xlabel mainlab." / σ"
set ylabel "P(".mainlab." / σ)"
set xrange [-xm:xm]; set xtics 2
set logscale y; set yrange [ylo:3]; set format y "10^{%T}"; set mytics 10
set key at graph 0.02, graph 0.98 top left samplen 3 title sprintf("β = %s, N = %d", vb, N)
set samples 400
plot for [i=1:words(e3)] file(i, mainfile) index mainblk using 1:(pos($2)) \
        with points ls ls3(i) ps 0.8 title etitle(word(e3, i)), \
     gauss(x) ls 100 title "exp(-x^2/2)"

# The two insets are drawn beside the main panel (right column: upper = dP, lower = the
# other velocity), not over it, so that they hide none of its data.
# ---------------------------------------------------------------- lower inset: the other velocity
eval panel(0.74, 0.11, 0.975, 0.42)
eval inset_fonts
unset key
set xlabel inslab." / σ"
set ylabel "P(".inslab." / σ)"
set xrange [-xi:xi]; set xtics 2
set yrange [10**floor(log10(pmini) - 0.5):3]; set ytics 10**2; set mytics 10
set title "other velocity: ".inslab
plot for [i=1:words(e3)] file(i, insfile) index insblk using 1:(pos($2)) ls ls3(i) dt 1 lw 1.5, \
     gauss(x) ls 100
unset logscale y; set format y "%g"; set ytics autofreq; set mytics 2

# ---------------------------------------------------------------- upper-right inset: dP at low |x|
eval panel(0.74, 0.62, 0.975, 0.92)
set xlabel "x = ".mainlab." / σ"
set ylabel "ΔP(x)"
set title "low velocities: ΔP = P(x) - exp(-x^2/2)"
set xrange [-dpmax:dpmax]; set xtics 1
set yrange [*:*]; set ytics autofreq
dpsel(x, y) = (abs(x) <= dpmax) ? y : NaN
# shaded band: dP +- the statistical error of P; line: dP
set style fill transparent solid 0.25 noborder
plot 0 ls 103, \
     for [i=1:words(e3)] file(i, mainfile) index mainblk using 1:(dpsel($1, $4 - $3)):($4 + $3) \
        with filledcurves lc rgb ecol(word(e3, i)), \
     for [i=1:words(e3)] file(i, mainfile) index mainblk using 1:(dpsel($1, $4)) ls ls3(i) dt 1 lw 1.2
set style fill empty
unset title
unset multiplot
