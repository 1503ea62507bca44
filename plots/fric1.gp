# fric1.gp -- friction study, figure 1: the orientational correlation <cos^2 Psi>
# (table column Lambda_cell +- Lambda_cell_err, cell-wise as in the paper's Fig. 1b) and
# theta/(theta+T) (from theta_over_T_cell = r -> r/(1+r), errors propagated) against the
# Coulomb friction coefficient mu, one curve per e, one column of panels per beta0.
#   top row     <cos^2 Psi>, with 1/3 (no correlation) dot-dashed
#   bottom row  theta/(theta+T); at mu = 0 spins never change (theta is the initial one)
# mu = inf (right, "∞") is the constant-beta model; open symbols: no steady state.
# Reads: table only.
figw = 1250; figh = 900
load plots.'/common.gp'
nrow = 2
load plots.'/friction.gp'

eval table_begin
set multiplot
set grid xtics ytics lc rgb "#e0e0e0" lw 1
k = 1
yv(d) = column("Lambda_cell"); ye(d) = cerr("Lambda_cell_err"); ylab = "<cos^2 Ψ>"
set arrow 80 from graph 0, first 1.0/3 to graph 1, first 1.0/3 nohead ls 101 front
eval mu_row
unset arrow 80
k = 2
ratio(r) = r / (1 + r)
rerr(r, dr) = dr / (1 + r)**2
yv(d) = ratio(column("theta_over_T_cell")); ye(d) = rerr(column("theta_over_T_cell"), cerr("theta_over_T_cell_err")); ylab = "θ / (θ + T)"
eval mu_row
unset multiplot
eval table_end
