# fric4.gp -- friction study, figure 4: the spatial velocity correlation
# G_CC^xx(r/d) / <C_x^2> (corr.tsv column Gpn_xx, 13: C against the imposed profile, as in
# the paper's Fig. 5) at the most inelastic e of elist (e4, the last by default), one
# curve per mu, one panel per beta0. Only r >= d is drawn.
# Reads: runs/N<N>_e<e4>_beta<beta0>_mu<mu>/corr.tsv
figw = 1250; figh = 620
load plots.'/common.gp'
nrow = 1
load plots.'/friction.gp'
if (!exists("e4")) e4 = word(elist, ne)
if (!exists("gcol")) gcol = 13
fy0 = 0.13; fy1 = 0.90
ph = (fy1 - fy0)
file(b, m) = sprintf("%s/N%d_e%s_beta%s_mu%s/corr.tsv", runs, int(N), e4, b, m)
rsel(r) = (r >= 1) ? r : NaN
mucol(i) = ecolor[(i - 1) % 8 + 1]
set multiplot
do for [j=1:nb] {
    eval cell(j, 1)
    set xlabel "r / d"
    set ylabel "G_{CC}^{xx}(r) / <C_x^2>"
    set title sprintf("e = %s, β0 = %s", e4, word(blist, j)) offset 0,-0.5
    set xrange [1:*]
    set autoscale xfixmax
    if (j == 1) { set key at screen 0.805, screen 0.90 top left Left reverse vertical samplen 2 title sprintf("N = %d", N) } else { unset key }
    plot 0 ls 103 notitle, \
         for [i=1:nmu] file(word(blist, j), word(mulist, i)) using (rsel($1)):(column(gcol)) \
             with linespoints lc rgb mucol(i) pt ept[(i-1) % 8 + 1] ps 0.6 lw 1.5 dt 1 \
             title (word(mulist, i) eq "inf" ? "μ = ∞" : "μ = ".word(mulist, i))
}
unset multiplot
