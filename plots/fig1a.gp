# fig1a.gp -- Fig. 1(a) of Gayen & Alam (2008), at beta = 0 and N = N:
#   main panel   Lambda(t) = (1/N) sum_i cos^2 Psi_i, Psi_i = angle between the cell-wise
#                peculiar velocities C_i and Omega_i, against time in collisions per
#                particle (cell_series.tsv column Lambda; the k-th sample is at
#                warmup + k * sample_every collisions per particle, from table.tsv);
#                dot-dash line: 1/3, the value without orientational correlation.
#   left inset   P(cos^2 Psi), the distribution over particles and samples (hist_cos2psi.tsv),
#                log y (it diverges like u^(-1/2) at u = cos^2 Psi -> 0).
#   right inset  P(cos Psi) (hist_cospsi.tsv); flat at 1/2 without correlation.
# The two e are e1a (default: the first and the last of elist, e = 1 and 0.5 in the paper);
# override with  -e "e1a='0.99 0.5'".
# Reads: table, runs/N<N>_e<e>_beta0/{cell_series,hist_cos2psi,hist_cospsi}.tsv
load plots.'/common.gp'
if (!exists("e1a")) e1a = word(elist, 1).' '.word(elist, ne)

file(i, name) = rundir(N, word(e1a, i), b0).'/'.name
ls1a(i) = eidx(word(e1a, i))        # line style = colour of that e

# warmup and sample spacing (collisions per particle) of each run, from table.tsv
eval table_begin
array cpp0[words(e1a)]; array dcpp[words(e1a)]
do for [i=1:words(e1a)] {
    name = sprintf("N%d_e%s_beta%s", N, word(e1a, i), b0)
    stats table using (strcol("point") eq name ? column("warmup") : NaN) nooutput
    cpp0[i] = STATS_max
    stats table using (strcol("point") eq name ? column("sample_every") : NaN) nooutput
    dcpp[i] = STATS_max
}
eval table_end

# y range of the main panel: the data in the lower half, the insets above
lmin = 1; lmax = 0
do for [i=1:words(e1a)] {
    stats file(i, 'cell_series.tsv') using 2 nooutput
    lmin = (STATS_min < lmin) ? STATS_min : lmin
    lmax = (STATS_max > lmax) ? STATS_max : lmax
}
lmax = (lmax < 1.0/3) ? 1.0/3 : lmax
ylo = lmin - 0.1 * (lmax - lmin)
yhi = ylo + 2.4 * (lmax - ylo)

set multiplot
# ---------------------------------------------------------------- main: Lambda(t)
eval panel(0.12, 0.11, 0.97, 0.97)
eval main_fonts
set xlabel "t (collisions per particle)"
set ylabel "Λ(t) = cos^2 Ψ"
set yrange [ylo:yhi]
set key at graph 0.98, graph 0.485 top right horizontal samplen 2 width 1
set label 1 sprintf("β = %s, N = %d", b0, N) at graph 0.02, graph 0.465 left
set autoscale xfix
# the line of column names after the '#' lines is the header: $0 counts
# the samples from 0
set datafile columnheaders
plot for [i=1:words(e1a)] file(i, 'cell_series.tsv') using (cpp0[i] + $0 * dcpp[i]):2 \
        ls ls1a(i) dt 1 lw 1.2 title etitle(word(e1a, i)), \
     1.0/3 ls 101 title "1/3"
set datafile nocolumnheaders

unset label 1
# ---------------------------------------------------------------- left inset: P(cos^2 Psi)
eval inset(0.24, 0.62, 0.50, 0.93)
eval inset_fonts
unset key
set xlabel "cos^2 Ψ"
set ylabel "P(cos^2 Ψ)"
set xrange [0:1]; set xtics 0.5
set logscale y; set yrange [*:*]; set format y "10^{%T}"
plot for [i=1:words(e1a)] file(i, 'hist_cos2psi.tsv') using 1:($2 > 0 ? $2 : NaN) ls ls1a(i) dt 1
unset logscale y; set format y "%g"

# ---------------------------------------------------------------- right inset: P(cos Psi)
eval inset(0.68, 0.62, 0.95, 0.93)
set xlabel "cos Ψ"
set ylabel "P(cos Ψ)"
set xrange [-1:1]; set xtics 1
set yrange [0:*]; set ytics autofreq
plot for [i=1:words(e1a)] file(i, 'hist_cospsi.tsv') using 1:2 ls ls1a(i) dt 1, \
     0.5 ls 101
unset object 99
unset multiplot
