# fric3.gp -- friction study, figure 3: what the contacts do, against mu, one curve per e,
# one column of panels per beta0.
#   top     the fraction of sliding collisions (sliding_fraction: 1 at mu = 0, 0 at inf)
#   middle  T in units of (shear rate x d)^2 (table column T +- T_err), log scale
#   bottom  the tangential share of the dissipation, dissipation_tangential /
#           dissipation_rate
# Reads: table only.
figw = 1250; figh = 1200
load plots.'/common.gp'
nrow = 3
load plots.'/friction.gp'

eval table_begin
set multiplot
set grid xtics ytics lc rgb "#e0e0e0" lw 1
k = 1
set yrange [-0.05:1.05]
yv(d) = column("sliding_fraction"); ye(d) = 0; ylab = "sliding fraction"
eval mu_row
k = 2
set yrange [*:*]
set logscale y
yv(d) = column("T"); ye(d) = cerr("T_err"); ylab = "T / (γ̇d)^2"
eval mu_row
unset logscale y
k = 3
yv(d) = (column("dissipation_rate") > 0) ? column("dissipation_tangential") / column("dissipation_rate") : NaN
ye(d) = 0; ylab = "D_t / D"
eval mu_row
unset multiplot
eval table_end
