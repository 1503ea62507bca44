# hcs_cumulants.gp -- the cooling-state study, figure 3: the fourth cumulants a20 (top),
# a02 (middle) and a11 (bottom) against beta, cooling (left) and white-noise driven
# (right), one colour per e, means over the second half of each run with blocking errors;
# crosses at beta = -1: smooth spheres' first-Sonine a2 of each e (van Noije & Ernst),
# cooling and white noise. Reads: figures/hcs_points.tsv.
figw = 1250; figh = 1100
load plots.'/common.gp'
load plots.'/hcs.gp'
eval pts_begin
set multiplot
set key top right font font_inset samplen 1.5
array nm[3] = ["a20", "a02", "a11"]
array lab[3] = ["a_{20}", "a_{02}", "a_{11}"]
do for [row=1:3] {
  do for [col=0:1] {
    eval panel(0.09 + 0.5 * col, 0.06 + 0.31 * (3 - row), 0.47 + 0.5 * col, 0.33 + 0.31 * (3 - row))
    set ylabel lab[row]
    if (row < 3) { set xlabel ""; set format x "" } else { set xlabel "tangential restitution β"; set format x "%g" }
    set title (row == 1 ? (col == 0 ? "free cooling" : "white-noise driven") : "")
    cn = nm[row]; ce = nm[row]."_err"
    if (row == 1) {
      plot for [i=1:ne] pts using (px(col, word(elist,i))):(column(cn)):(column(ce)) with yerrorlines ls i title etitle(word(elist,i)), \
           for [i=1:ne] '+' using (-1):(col == 0 ? a2c(word(elist,i) + 0) : a2w(word(elist,i) + 0)) every ::0::0 with points ls i pt 2 ps 2.5 lw 2 notitle, \
           0 ls 103 notitle
    } else {
      plot for [i=1:ne] pts using (px(col, word(elist,i))):(column(cn)):(column(ce)) with yerrorlines ls i title etitle(word(elist,i)), \
           0 ls 103 notitle
    }
  }
}
unset multiplot
eval pts_end
