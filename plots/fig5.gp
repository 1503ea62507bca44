# fig5.gp -- Fig. 5 of Gayen & Alam (2008): spatial correlation of the translational
# velocity, G_CC^xx(r/d) = <C_x(R) C_x(R+r)>, one curve per e, N = N, with C the
# peculiar velocity against the imposed profile, c - shear y x (corr.tsv columns Gp*):
# velocities relative to their own cell's mean sum to zero in each cell, so their
# correlation is negative out to a cell width and hides what the paper shows
# (gcol=7 draws that cell-wise Gn_xx).
#   main panel  beta = 0
#   inset       beta = -0.999
# Plotted normalised by <C_x^2> (corr.tsv column Gpn_xx, 13), so that curves of
# different e (whose temperatures differ by orders of magnitude) can be compared; set
# -e "gcol=10" for the raw Gp_xx, 7 / 4 for the cell-wise Gn_xx / G_xx. Only r >= d is drawn: hard spheres do not overlap (the
# bin just below r = d holds pairs exactly at contact, r = d minus round-off).
# Reads: runs/N<N>_e<e>_beta0/corr.tsv and runs/N<N>_e<e>_beta-0.999/corr.tsv
figw = 900; figh = 760
load plots.'/common.gp'
if (!exists("gcol")) gcol = 13           # 13 = Gpn_xx = Gp_xx/<C_x^2>; 10 = Gp_xx (raw)
if (!exists("rmax")) rmax = 0            # largest r/d shown; 0: all the file holds
gylab = (gcol == 7 || gcol == 13) ? "G_{CC}^{xx}(r) / <C_x^2>" : "G_{CC}^{xx}(r)  [(γ̇d)^2]"

file(i, b) = rundir(N, word(elist, i), b).'/corr.tsv'
rsel(r) = (r >= 1) ? r : NaN

# y range of the main panel: the data in the lower ~55%, the inset above them
gmin = 0; gmax = 0
do for [i=1:ne] {
    stats file(i, b0) using (rsel($1)):(column(gcol)) nooutput
    gmin = (STATS_min_y < gmin) ? STATS_min_y : gmin
    gmax = (STATS_max_y > gmax) ? STATS_max_y : gmax
}
gpad = 0.05 * (gmax - gmin)

set multiplot
# ---------------------------------------------------------------- main: beta = 0
eval panel(0.12, 0.11, 0.97, 0.97)
eval main_fonts
set xlabel "r / d"
set ylabel gylab
if (rmax > 0) { set xrange [1:rmax] } else { set xrange [1:*] }
set autoscale xfixmax
set yrange [gmin - gpad : gmax + 0.9 * (gmax - gmin)]
set key at graph 0.98, graph 0.98 top right title sprintf("β = %s, N = %d", b0, N)
plot 0 ls 103 notitle, \
     for [i=1:ne] file(i, b0) using (rsel($1)):(column(gcol)) with linespoints ls i dt 1 lw 1.5 ps 0.6 title etitle(word(elist, i))

# ---------------------------------------------------------------- inset: beta = -0.999
eval inset(0.30, 0.64, 0.70, 0.95)
eval inset_fonts
unset key
set label 2 sprintf("β = %s", bsm) at graph 0.95, graph 0.88 right font font_inset
set xlabel "r / d"
set yrange [*:*]
set ylabel (gcol == 7 || gcol == 13) ? "G^{xx}_{CC} / <C_x^2>" : "G^{xx}_{CC}"
plot 0 ls 103, \
     for [i=1:ne] file(i, bsm) using (rsel($1)):(column(gcol)) ls i dt 1 lw 1.2
unset label 2
unset object 99
unset multiplot
