# hcs_lambda.gp -- the cooling-state study, figure 1: <cos^2 Psi> (global C and Omega,
# mean over the second half of each run) against beta, one colour per e; cooling filled
# with lines, white-noise driven open; the 2N cooling run at beta = 0 as a large circle;
# 1/3 (no correlation) dot-dashed. Reads: figures/hcs_points.tsv.
figw = 1050; figh = 700
load plots.'/common.gp'
load plots.'/hcs.gp'
eval pts_begin
set ylabel "<cos^2 Ψ>"
i7 = eidx(0.7); if (i7 == 0) i7 = 1   # the 2N run is at e = 0.7
set key outside right top vertical width -2
plot \
  for [i=1:ne] pts using (px(0, word(elist,i))):(column("Lambda")):(column("Lambda_err")) with yerrorlines ls i title etitle(word(elist,i))." cooling", \
  for [i=1:ne] pts using (px(1, word(elist,i))):(column("Lambda")):(column("Lambda_err")) with yerrorbars ls i pt eptopen(i) title etitle(word(elist,i))." driven", \
  pts using (isp2(0.7) ? column("beta") : NaN):(column("Lambda")):(column("Lambda_err")) with yerrorbars ls i7 pt pt_Nhi ps ps_Nhi notitle, \
  1.0/3 ls 101 title "1/3", \
  keyentry with points lc "black" pt pt_Nhi ps ps_Nhi*0.7 title sprintf("N = %d", Nhi)
eval pts_end
