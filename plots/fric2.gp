# fric2.gp -- friction study, figure 2: tail exponents of P(x) ~ exp(-gamma |x|^alpha)
# (|x| >= 2, pooled components, cell-wise velocities; table columns alpha_C, alpha_Omega
# and their block errors) against mu, one curve per e, one column of panels per beta0,
# as the paper's Fig. 4 draws them against beta.
#   top row     alpha_C       bottom row  alpha_Omega       dotted: alpha = 2 (Gaussian)
# Reads: table only.
figw = 1250; figh = 900
load plots.'/common.gp'
nrow = 2
load plots.'/friction.gp'

eval table_begin
set multiplot
set grid xtics ytics lc rgb "#e0e0e0" lw 1
set arrow 80 from graph 0, first 2 to graph 1, first 2 nohead ls 104 front
k = 1
yv(d) = column("alpha_C"); ye(d) = cerr("alpha_C_err"); ylab = "α_C"
eval mu_row
k = 2
yv(d) = column("alpha_Omega"); ye(d) = cerr("alpha_Omega_err"); ylab = "α_Ω"
eval mu_row
unset arrow 80
unset multiplot
eval table_end
