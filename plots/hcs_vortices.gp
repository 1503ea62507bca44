# hcs_vortices.gp -- the shear instability of a cooling gas of rough spheres (docs/hcs.md,
# "The clustering instability"; tools/hcs_clustering.sh). Left: a slab of the gas at one
# frame, the in-plane mean velocity of each cell as an arrow (the longest arrow one cell
# long) over the cell's number of spheres relative to the mean (colour). Right: the energies
# of the six transverse modes at k = 2 pi / L over T (thin), their mean (thick) and the
# density modes' mean N |rho_k|^2 (dashed) against collisions per particle, log y, with the
# least-squares line over the fit window and the linear theory's slope 2 s_perp through the
# window's middle; the slab's time dashed. Reads: slab (x y u_a u_b n, blank lines between rows), modes (tau k t T
# theta theta_over_T E_perp E_long S E_xy E_xz E_yx E_yz E_zx E_zy S_x S_y S_z flow2 flow4).
# Variables: plots, slab, modes, outbase, fmt, fit0, fitk (ln E = fit0 + fitk tau), rate_th,
# fita, fitb (the window), slabtau (the slab's tau), L (the box side), axa, axb (the slab's axes), stitle (its title).
figw = 1500; figh = 700
load plots.'/common.gp'
set multiplot
set tmargin at screen 0.9; set bmargin at screen 0.12
set lmargin at screen 0.065; set rmargin at screen 0.42

# ---------------------------------------------------------------- the slab
stats slab using (sqrt($3**2 + $4**2)) nooutput
umax = STATS_max
stats slab using 5 nooutput
nmean = STATS_mean
h = L / sqrt(STATS_records)         # the cell side
sc = h / umax
set size ratio -1
set xrange [-L/2 : L/2]; set yrange [-L/2 : L/2]
set xlabel axa.' / d'
set ylabel axb.' / d'
set title stitle font font_main
set cblabel "spheres per cell / mean"
set palette defined (0 "#ffffff", 1 "#c6dbef", 2 "#2171b5", 3 "#08306b")
set cbrange [0 : 3]
unset key
plot slab using 1:2:($5 / nmean) with image, \
     slab using ($1 - 0.5 * sc * $3):($2 - 0.5 * sc * $4):(sc * $3):(sc * $4) \
         with vectors head filled size h/4, 20 lc rgb "#b2182b" lw 1.5

# ---------------------------------------------------------------- the growth
set size noratio
unset colorbox
set lmargin at screen 0.6; set rmargin at screen 0.98
set autoscale
set logscale y
set format y "10^{%L}"
set xlabel "collisions per particle τ"
set ylabel "mode energy / T"
set title "the box's longest wavelength" font font_main
set key bottom right
set arrow 1 from fita, graph 0 to fita, graph 1 nohead dt 3 lc "gray40"
set arrow 2 from fitb, graph 0 to fitb, graph 1 nohead dt 3 lc "gray40"
set arrow 3 from slabtau, graph 0 to slabtau, graph 1 nohead dt 2 lc "#b2182b"
set label 1 "slab" at slabtau, graph 0.96 offset 0.5, 0 tc "#b2182b"
tm = 0.5 * (fita + fitb)
fit_line(t) = (t >= fita - 10 && t <= fitb + 10) ? exp(fit0 + fitk * t) : NaN
th_line(t) = (t >= fita - 10 && t <= fitb + 10) ? exp(fit0 + fitk * tm + rate_th * (t - tm)) : NaN
set samples 400
plot for [c=10:15] modes using 1:c with lines lc "gray70" lw 1 notitle, \
     modes using 1:7 with linespoints lc "#2166ac" lw 2.5 pt 7 ps 0.8 title "transverse, mean of six", \
     modes using 1:9 with lines lc "#1b7837" lw 2 dt 2 title "density N |ρ_k|^2", \
     fit_line(x) lc "black" lw 1.5 title sprintf("fit: %.4f per collision", fitk), \
     th_line(x) lc "#b2182b" lw 1.5 dt 4 title sprintf("theory 2 s_⊥ = %.4f", rate_th)
unset multiplot
