# hcs_settle.gp -- the cooling-state study, figure 4: the collisions per particle until
# theta/T (top) and <cos^2 Psi> (bottom) stay within their errors of the final values
# (the settling rule of docs/hcs.md), from theta/T = 1, against beta, one colour per e.
# Runs that did not settle within the run ("inf") are not drawn.
# Reads: figures/hcs_points.tsv.
figw = 1050; figh = 900
load plots.'/common.gp'
load plots.'/hcs.gp'
eval pts_begin
fin(c) = (strcol(c) eq "inf" ? NaN : column(c))
set multiplot
set key top right
eval panel(0.1, 0.55, 0.95, 0.95)
set xlabel ""; set format x ""
set ylabel "settling of θ/T (collisions per particle)"
plot for [i=1:ne] pts using (px(0, word(elist,i))):(fin("settle_r")) with linespoints ls i title etitle(word(elist,i))
eval panel(0.1, 0.1, 0.95, 0.5)
set xlabel "tangential restitution β"; set format x "%g"
set ylabel "settling of <cos^2 Ψ>"
unset key
plot for [i=1:ne] pts using (px(0, word(elist,i))):(fin("settle_L")) with linespoints ls i notitle
unset multiplot
eval pts_end
