# hcs_ratio.gp -- the cooling-state study, figure 2: theta/T against beta (log scale),
# cooling (filled, one colour per e) with the Huthmann-Zippelius closure of each e (solid
# lines: B r^2 - (A - C) r - B = 0, docs/hcs.md), white-noise driven (open) with the
# spins' balance eta kappa / (kappa - eta) (dashed, the same for every e).
# Reads: figures/hcs_points.tsv.
figw = 1050; figh = 700
load plots.'/common.gp'
load plots.'/hcs.gp'
eval pts_begin
set ylabel "θ / T"
set logscale y
set format y "10^{%L}"
set samples 400
set xrange [-1:1.05]
set key outside right top vertical width -2
plot \
  for [i=1:ne] pts using (px(0, word(elist,i))):(column("r")):(column("r_err")) with yerrorbars ls i title etitle(word(elist,i))." cooling", \
  for [i=1:ne] hz_r(word(elist,i) + 0, x) ls i dt 1 lw 1.5 notitle, \
  for [i=1:ne] pts using (px(1, word(elist,i))):(column("r")):(column("r_err")) with yerrorbars ls i pt eptopen(i) title etitle(word(elist,i))." driven", \
  white_r(x) ls 100 title "driven: spins' balance", \
  keyentry with lines ls 102 lw 1.5 title "cooling: closure"
eval pts_end
