# hcs.gp -- shared by the hcs_*.gp scripts (roughgas paper --study hcs): the table of
# points OUT/figures/hcs_points.tsv (one row per run: driven 0/1, N, e, beta, the means
# and errors, settling times, theory; written by the study, docs/hcs.md) and the theory.
pts = runs.'/../figures/hcs_points.tsv'
pts_begin = 'set datafile separator tab; set datafile columnheaders'
pts_end   = 'set datafile separator whitespace; unset datafile columnheaders'
# a row of the grid at N: cooling (drv 0) or driven (drv 1), at e = ev
isp(drv, ev) = (column("driven") == drv && column("N") == N && abs(column("e") - ev) < 1e-6)
px(drv, ev) = isp(drv, ev) ? column("beta") : NaN
# the 2N cooling run
isp2(ev) = (column("driven") == 0 && column("N") == Nhi && abs(column("e") - ev) < 1e-6)
# Huthmann-Zippelius (Maxwellian closure) in collisions per particle, kappa from the study
hz_eta(b) = kappa * (1 + b) / (2 * (1 + kappa))
hz_A(e, b) = (1 - e**2) / 4 + hz_eta(b) * (1 - hz_eta(b))
hz_B(b) = hz_eta(b)**2 / kappa
hz_C(b) = (hz_eta(b) / kappa) * (1 - hz_eta(b) / kappa)
hz_r(e, b) = (hz_A(e, b) - hz_C(b) + sqrt((hz_A(e, b) - hz_C(b))**2 + 4 * hz_B(b)**2)) / (2 * hz_B(b))
white_r(b) = hz_eta(b) * kappa / (kappa - hz_eta(b))
# smooth spheres' first Sonine a2 (van Noije & Ernst 1998), cooling and white noise
a2c(e) = 16 * (1 - e) * (1 - 2 * e**2) / (81 - 17 * e + 30 * e**2 * (1 - e))
a2w(e) = 16 * (1 - e) * (1 - 2 * e**2) / (241 - 177 * e + 30 * e**2 * (1 - e))
set xrange [-1.05:1.05]
set xtics 0.5
set grid xtics ytics lc rgb "#e0e0e0" lw 1
set xlabel "tangential restitution β"
