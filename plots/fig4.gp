# fig4.gp -- Fig. 4 of Gayen & Alam (2008): exponent alpha of the stretched-exponential fit
# P(x) ~ exp(-gamma |x|^alpha) to the high-velocity tails (|x| >= 2, pooled components,
# cell-wise velocities; table columns alpha_C, alpha_Omega and their block errors *_err)
# against beta, one curve per e, N = N.
#   main panel  alpha_C      (translational velocity C)
#   inset       alpha_Omega  (rotational velocity Omega)
#   dotted line alpha = 2: a Gaussian tail.
#   Open symbols: runs without a steady state (e = 1, beta = +-1: T grows without bound).
# Reads: table only.
figw = 1100; figh = 760
load plots.'/common.gp'

bx(ev)  = isrow(N, ev) ? column("beta") : NaN
bxs(ev) = (isrow(N, ev) && steady(0))  ? column("beta") : NaN
bxu(ev) = (isrow(N, ev) && !steady(0)) ? column("beta") : NaN

# y ranges: from the data and 2, with some room (the inset sits in the lower part)
eval table_begin
cn = N; eval count_steady
amin = 2; amax = 2
do for [i=1:ne] {
    stats table using (isrow(N, word(elist,i)) ? column("alpha_C") - cerr("alpha_C_err") : NaN) nooutput
    amin = (STATS_min < amin) ? STATS_min : amin
    stats table using (isrow(N, word(elist,i)) ? column("alpha_C") + cerr("alpha_C_err") : NaN) nooutput
    amax = (STATS_max > amax) ? STATS_max : amax
}

set multiplot
# ---------------------------------------------------------------- main: alpha_C
eval panel(0.09, 0.11, 0.71, 0.97)
eval main_fonts
set xlabel "tangential restitution β"
set ylabel "α_C"
set xrange [-1.05:1.05]; set xtics 0.5
# the data in the upper ~55%, the inset below them
set yrange [amin - 1.0 * (amax - amin) : amax + 0.08 * (amax - amin)]
set key at screen 0.73, graph 1.0 top left Left reverse vertical samplen 2 title sprintf("N = %d", N)
set grid xtics lc rgb "#e8e8e8"
# the steady and the unsteady subsets only where they have points (an empty
# `plot for` still reads its element once, and an empty subset makes gnuplot warn)
ps_s = (ns > 0) ? 'for [j=1:ns] table using (bxs(word(elist,sidx[j]))):(column("alpha_C")):(cerr("alpha_C_err")) with yerrorbars ls sidx[j] dt 1 notitle, ' : ''
ps_u = (nu > 0) ? 'for [j=1:nu] table using (bxu(word(elist,uidx[j]))):(column("alpha_C")):(cerr("alpha_C_err")) with yerrorbars ls uidx[j] dt 1 pt eptopen(uidx[j]) notitle, ' : ''
ps_k = (nu > 0) ? ', keyentry with points lc "black" pt 6 ps 1.3 title "open: no steady state"' : ''
eval 'plot for [i=1:ne] table using (bx(word(elist,i))):(column("alpha_C")) smooth unique ls i title etitle(word(elist,i)), ' . ps_s . ps_u . '2 ls 104 title "α = 2 (Gaussian)"' . ps_k
unset grid

# ---------------------------------------------------------------- inset: alpha_Omega
eval inset(0.31, 0.205, 0.695, 0.47)
eval inset_fonts
unset key
set xlabel "β"
set ylabel "α_Ω"
set yrange [*:*]
set xtics 0.5
pi_s = (ns > 0) ? 'for [j=1:ns] table using (bxs(word(elist,sidx[j]))):(column("alpha_Omega")):(cerr("alpha_Omega_err")) with yerrorbars ls sidx[j] dt 1 ps 0.9, ' : ''
pi_u = (nu > 0) ? 'for [j=1:nu] table using (bxu(word(elist,uidx[j]))):(column("alpha_Omega")):(cerr("alpha_Omega_err")) with yerrorbars ls uidx[j] dt 1 ps 0.9 pt eptopen(uidx[j]), ' : ''
eval 'plot for [i=1:ne] table using (bx(word(elist,i))):(column("alpha_Omega")) smooth unique ls i lw 1.2 notitle, ' . pi_s . pi_u . '2 ls 104
unset object 99
unset multiplot
eval table_end
