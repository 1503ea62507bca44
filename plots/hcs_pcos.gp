# hcs_pcos.gp -- the cooling-state study, figure 5: the distribution P(cos Psi) of the
# angle between C and Omega (global, over the second half of the run; hist_hcs_cospsi.tsv
# of each run) in free cooling at e = 0.7 (or the second e of elist) for a few beta;
# 1/2 is no correlation. The 100 bins of each file are drawn merged into 20 (the mean
# density of five neighbours). Reads: runs/<point>/hist_hcs_cospsi.tsv.
figw = 1000; figh = 700
load plots.'/common.gp'
load plots.'/hcs.gp'
es = findword(elist, 0.7); if (es eq "") es = word(elist, 1)
bl = '-0.9 -0.5 0 0.5 1'
array bcol[5] = ["#0072B2", "#D55E00", "#009E73", "#E69F00", "#9E3D8F"]
hist(b) = sprintf("%s/N%d_e%s_beta%s_drive-white0/hist_hcs_cospsi.tsv", runs, N, es, b)
set xrange [-1:1]
set xlabel "cos Ψ"
set ylabel "P(cos Ψ)"
set title sprintf("free cooling, e = %s, N = %d", es, N)
set key bottom center maxrows 3
cbin(x) = -0.95 + 0.1 * floor((x + 1) / 0.1)
plot for [k=1:words(bl)] hist(word(bl,k)) using (cbin($1)):2 smooth unique with linespoints lw 2 pt 7 ps 0.8 lc rgb bcol[k] title "β = ".word(bl,k), \
     0.5 ls 101 title "1/2"
